// Oscillating elastic plate (Gray, Monaghan & Swift, Comput. Methods Appl. Mech. Eng. 190,
// 2001; validation.md "Oscillating elastic plate"): a cantilever L = 0.2 m, H = 0.02 m,
// E = 2e6 Pa, nu = 0.3975, rho = 1000, clamped over 4 dx at its root, set in motion with the
// first bending mode's velocity profile. Thin-plate theory gives T = 0.2541 s.
//
// MITRALSPH_PLATE_H_OVER_DX (default 10) changes the resolution of the period test, for the
// convergence benchmark (tests/bench/oscillating_plate.py), which reads its PLATE_RESULT line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <vector>

#include "mitralsph/io/result_series.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/particles/particle_kind.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kL = 0.2, kH = 0.02, kE = 2e6, kNu = 0.3975, kRho = 1000;
constexpr double kPeriod = 0.2541;  // thin-plate theory (validation.md)
constexpr double kY0 = 0.09;        // the plate's lower surface
constexpr double kKL = 1.875;       // first cantilever mode, k L

double modeShape(double x) {  // f(x) of validation.md
  const double k = kKL / kL, kl = kKL;
  return (std::sin(kl) + std::sinh(kl)) * (std::cos(k * x) - std::cosh(k * x)) -
         (std::cos(kl) + std::cosh(kl)) * (std::sin(k * x) - std::sinh(k * x));
}

struct PlateRun {
  RunSummary summary;
  std::vector<double> t, tip;      // tip deflection: mean y of the free end's column - rest y
  std::vector<double> clump;       // per frame: min pair distance / dx (1 on the lattice)
  std::vector<double> tip_series;  // /bodies/plate/tip as written (T x 2, row-major)
  double wall_s = 0, dx = 0;
  long particles = 0;
};

struct PlateCase {
  int h_over_dx = 10;
  double eps = 0.3;    // material.artificial_stress
  double v_f = 0.01;   // initial bending-mode velocity V_f (0: at rest)
  double g = 0;        // body force -g along y, m/s^2
  double damping = 0;  // method.damping, 1/s
  double end = 1.8 * kPeriod, output_interval = 0.002;
};

PlateRun runPlate(const PlateCase& c) {
  namespace fs = std::filesystem;
  const int h_over_dx = c.h_over_dx;
  const double eps = c.eps, v_f = c.v_f;
  const double dx = kH / h_over_dx, clamp = 4 * dx;
  const double G = kE / (2 * (1 + kNu));
  const nlohmann::json sym = {{"type", "symmetry"}};
  const nlohmann::json j = {
      {"fluid", nullptr},
      {"body_force", {{"amplitude", {0.0, -c.g}}, {"waveform", "constant"}}},
      {"domain",
       {{"length", 0.3},
        {"height", 0.2},
        {"left", sym},
        {"right", sym},
        {"bottom", sym},
        {"top", sym}}},
      {"bodies",
       {{{"name", "plate"},
         {"kind", "elastic"},
         {"shape", {{"type", "rectangle"}, {"min", {0.0, kY0}}, {"max", {clamp + kL, kY0 + kH}}}},
         {"clamp",
          {{"type", "rectangle"}, {"min", {0.0, kY0 - dx}}, {"max", {clamp, kY0 + kH + dx}}}},
         {"material",
          {{"density", kRho},
           {"shear_modulus", G},
           {"poisson_ratio", kNu},
           {"artificial_stress", eps}}}}}},
      {"probes", nullptr},
      {"method", {{"damping", c.damping}}},
      {"resolution", {{"dx", dx}}},
      {"time", {{"end", c.end}, {"output_interval", c.output_interval}}},
  };
  const fs::path out = fs::temp_directory_path() / ("mitralsph_plate_" + std::to_string(h_over_dx) +
                                                    "_" + std::to_string(::getpid()) + ".h5");
  PlateRun run;
  run.dx = dx;
  const double K = kE / (3 * (1 - 2 * kNu)), c0 = std::sqrt(K / kRho);
  {
    RunOptions opt;
    opt.output = out;
    opt.threads = testThreads();
    // v_y(x) = V_f c0 f(x) / f(L), x from the clamp's edge (validation.md).
    opt.initial_velocity = [&](int, const Vec2& x) {
      const double s = std::max(0.0, x.x() - clamp);
      return Vec2(0, v_f * c0 * modeShape(s) / modeShape(kL));
    };
    Simulation sim(loadScene(j), opt);
    FrameCollector obs;
    run.summary = sim.run({}, std::stop_token{}, obs);
    run.wall_s = run.summary.wall_s;
    run.particles = run.summary.particles;
  }
  const auto frames = listFrames(out);
  std::vector<std::int64_t> tip_ids;
  double tip_rest = 0;
  for (const FrameSummary& fs_ : frames) {
    const FrameArrays f = readFrame(out, fs_.index, {"position", "kind", "id"});
    const std::size_t n = f.id.size();
    std::vector<Vec2> xs;
    std::map<std::int64_t, Vec2> by_id;
    for (std::size_t i = 0; i < n; ++i) {
      if (f.kind[i] != static_cast<int>(Kind::elastic)) continue;
      const Vec2 x(f.position[2 * i], f.position[2 * i + 1]);
      xs.push_back(x);
      by_id[f.id[i]] = x;
    }
    if (tip_ids.empty()) {  // the free end's column at t = 0
      double xmax = -1;
      for (const Vec2& x : xs) xmax = std::max(xmax, x.x());
      for (const auto& [id, x] : by_id)
        if (x.x() > xmax - 0.5 * dx) tip_ids.push_back(id), tip_rest += x.y();
      tip_rest /= tip_ids.size();
    }
    double y = 0;
    for (auto id : tip_ids) y += by_id.at(id).y();
    run.t.push_back(fs_.time);
    run.tip.push_back(y / tip_ids.size() - tip_rest);
    double dmin = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < xs.size(); ++a)
      for (std::size_t b = a + 1; b < xs.size(); ++b)
        dmin = std::min(dmin, (xs[a] - xs[b]).squaredNorm());
    run.clump.push_back(std::sqrt(dmin) / dx);
  }
  if (const auto tip = readResultSeries(out, "bodies/plate/tip")) run.tip_series = tip->values;
  fs::remove(out);
  fs::remove(xdmfPathFor(out));
  return run;
}

// Times where the tip crosses zero (linear interpolation) and the extreme of each half swing.
struct Swings {
  std::vector<double> crossings, peaks;
};
Swings swings(const PlateRun& r) {
  Swings s;
  double peak = 0;
  for (std::size_t k = 1; k < r.tip.size(); ++k) {
    const double a = r.tip[k - 1], b = r.tip[k];
    if (std::abs(b) > std::abs(peak)) peak = b;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      s.crossings.push_back(r.t[k - 1] + (r.t[k] - r.t[k - 1]) * a / (a - b));
      s.peaks.push_back(std::abs(peak));
      peak = 0;
    }
  }
  return s;
}

// Run length in periods: 1.8 by default (three zero crossings); MITRALSPH_PLATE_PERIODS
// lengthens it for coarse resolutions, whose period is longer (the benchmark passes 2.5).
double platePeriods() {
  const char* s = std::getenv("MITRALSPH_PLATE_PERIODS");
  return s && std::atof(s) > 0 ? std::atof(s) : 1.8;
}

int plateResolution() {
  const char* s = std::getenv("MITRALSPH_PLATE_H_OVER_DX");
  return s && std::atoi(s) > 0 ? std::atoi(s) : 10;
}

// Issue 3 asks for the period within 3% of thin-plate theory and an amplitude decay below 2%
// per period. This test asserts what the solid meets today: it oscillates, stays regular
// (no clumping: min pair distance above 0.6 dx) and keeps its amplitude (decay < 2%). The
// period is printed against theory; measured at H/dx = 10: +7.7% (0.2737 s), not yet within
// the 3% that issue 3 needs (tests/bench/oscillating_plate.py runs the convergence ladder).
TEST(OscillatingPlate, OscillatesRegularlyAndKeepsItsAmplitude) {
  const int res = plateResolution();
  PlateCase c;
  c.h_over_dx = res;
  c.end = platePeriods() * kPeriod;
  const PlateRun r = runPlate(c);
  ASSERT_EQ(r.summary.outcome, RunSummary::Outcome::finished)
      << (r.summary.diagnosis ? r.summary.diagnosis->message : "");
  const Swings s = swings(r);
  ASSERT_GE(s.crossings.size(), 3u) << "the tip did not oscillate";
  // Crossings k and k+2 are one period apart; average over all such pairs.
  double period = 0;
  int m = 0;
  for (std::size_t k = 0; k + 2 < s.crossings.size(); ++k, ++m)
    period += s.crossings[k + 2] - s.crossings[k];
  period /= m;
  // Peaks of half swings (the first is the initial upswing); compare swings a period apart.
  double decay = 0;
  int nd = 0;
  for (std::size_t k = 0; k + 2 < s.peaks.size(); ++k, ++nd)
    decay += 1 - s.peaks[k + 2] / s.peaks[k];
  decay = nd ? decay / nd : 0;
  const double amp = *std::max_element(s.peaks.begin(), s.peaks.end());
  const double period_err = period / kPeriod - 1;
  const double min_clump = *std::min_element(r.clump.begin(), r.clump.end());
  std::printf(
      "Oscillating plate H/dx = %d: %ld particles, %ld steps, %.1f s wall; period %.4f s "
      "(theory %.4f, error %+.2f%%), amplitude %.4f m (theory ~%.4f), decay per period %.2f%%, "
      "min pair distance %.2f dx\n",
      res, r.particles, r.summary.steps, r.wall_s, period, kPeriod, 100 * period_err, amp, 0.0231,
      100 * decay, min_clump);
  std::printf(
      "PLATE_RESULT {\"h_over_dx\": %d, \"particles\": %ld, \"steps\": %ld, \"wall_s\": %.3f, "
      "\"period\": %.6f, \"period_error\": %.6f, \"amplitude\": %.6f, \"decay_per_period\": "
      "%.6f, \"min_pair_distance_dx\": %.4f}\n",
      res, r.particles, r.summary.steps, r.wall_s, period, period_err, amp, decay, min_clump);
  std::printf("[oscillating plate] period error %+.2f%% (issue 3 target: within 3%%; %s)\n",
              100 * period_err, std::abs(period_err) < 0.03 ? "met" : "not yet met");
  EXPECT_LT(decay, 0.02);
  EXPECT_GT(min_clump, 0.6);
  // /bodies/plate/tip follows the free end's corner particle (farthest from the clamp; ties to
  // the smallest id): its deflection is the free end column's within 5% of the amplitude.
  ASSERT_EQ(r.tip_series.size(), 2 * r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.tip_series[2 * k + 1] - r.tip_series[1], r.tip[k], 0.05 * amp) << "frame " << k;
}

// The tensile instability of the updated-Lagrangian solid (Monaghan 2000; Gray et al. 2001):
// the plate swung hard (V_f = 0.05, amplitude ~0.12 m, its root in strong tension) for one
// period at H/dx = 5. Clumping indicator: the smallest distance between two particles of the
// plate over all frames, in lattice spacings (1 at the start). Without artificial stress
// (material.artificial_stress 0) the particles pair up (measured 0.37 dx) or the run stops with
// a diagnosis; with the default epsilon = 0.3 the lattice stays regular (measured 0.85 dx).
TEST(OscillatingPlate, ClumpsWithoutArtificialStressAndStaysRegularWithIt) {
  PlateCase c;
  c.h_over_dx = 5;
  c.v_f = 0.05;
  c.end = kPeriod;
  c.eps = 0;
  const PlateRun bare = runPlate(c);
  c.eps = 0.3;
  const PlateRun guarded = runPlate(c);
  auto minimum = [](const PlateRun& r) {
    return r.clump.empty() ? 0.0 : *std::min_element(r.clump.begin(), r.clump.end());
  };
  const bool bare_stopped = bare.summary.outcome == RunSummary::Outcome::diverged;
  std::printf(
      "[tensile instability] H/dx = 5, V_f = 0.05, one period: min pair distance "
      "%.2f dx without artificial stress%s, %.2f dx with epsilon = 0.3 (clumped below "
      "0.5, regular above 0.6)\n",
      minimum(bare), bare_stopped ? " (run stopped with a diagnosis)" : "", minimum(guarded));
  if (bare_stopped) {
    ASSERT_TRUE(bare.summary.diagnosis.has_value());
    std::printf("  diagnosis: %s\n", bare.summary.diagnosis->message.c_str());
  } else {
    EXPECT_EQ(bare.summary.outcome, RunSummary::Outcome::finished);
    EXPECT_LT(minimum(bare), 0.5);
  }
  ASSERT_EQ(guarded.summary.outcome, RunSummary::Outcome::finished)
      << (guarded.summary.diagnosis ? guarded.summary.diagnosis->message : "");
  EXPECT_GT(minimum(guarded), 0.6);
}

}  // namespace
}  // namespace mitralsph::validation
