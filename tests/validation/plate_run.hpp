#pragma once
// The elastic plate of Gray, Monaghan & Swift (2001) as a solid-only scene, run through the
// solver's public door and read back from its result file: the oscillating plate
// (tests/validation/oscillating_plate/) and the cantilever under a body force
// (tests/validation/cantilever/) share it. L = 0.2 m, H = 0.02 m, E = 2e6 Pa, nu = 0.3975,
// rho = 1000, clamped over 4 dx at its root (validation.md, "Oscillating elastic plate").
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <string>
#include <vector>

#include "mitralsph/io/result_series.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/particles/particle_kind.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation::plate {

constexpr double kL = 0.2, kH = 0.02, kE = 2e6, kNu = 0.3975, kRho = 1000;
constexpr double kPeriod = 0.2541;  // thin-plate theory (validation.md)
constexpr double kY0 = 0.09;        // the plate's lower surface
constexpr double kKL = 1.875;       // first cantilever mode, k L

inline double modeShape(double x) {  // f(x) of validation.md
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
  double eps = 0.3;                                // material.artificial_stress
  double v_f = 0.01;                               // initial bending-mode velocity V_f (0: at rest)
  double g = 0;                                    // body force -g along y, m/s^2
  double damping = 0;                              // method.damping, 1/s
  std::string formulation = "updated_lagrangian";  // material.formulation
  double end = 1.8 * kPeriod, output_interval = 0.002;
};

inline PlateRun runPlate(const PlateCase& c) {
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
           {"artificial_stress", eps},
           {"formulation", c.formulation}}}}}},
      {"probes", nullptr},
      {"method", {{"damping", c.damping}}},
      {"resolution", {{"dx", dx}}},
      {"time", {{"end", c.end}, {"output_interval", c.output_interval}}},
  };
  const fs::path out =
      fs::temp_directory_path() / ("mitralsph_plate_" + std::to_string(h_over_dx) + "_" +
                                   c.formulation + "_" + std::to_string(::getpid()) + ".h5");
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

}  // namespace mitralsph::validation::plate
