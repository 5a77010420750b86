// Taylor-Green vortex at Re = 100 (../shared/reference/validation.md): a fully periodic box of
// side L = 1 m, U = 1 m/s, nu = 0.01 m^2/s, started from
//   u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x) cos(2 pi y)
// ("initial_velocity": "taylor_green"). The exact flow keeps its shape and decays as
// exp(-8 pi^2 nu t). We project each frame's fluid velocity onto the mode to get its amplitude
// A(t), fit the decay rate by least squares on log A over t in [0, 1] s, and report the rate's
// error and the L1 velocity error at t = 1 s.
// Target (issue 6): decay rate within 5% and L1 error below 5% at 50 x 50 particles (published
// SPH schemes with a background pressure or transport velocity reach this; Ramachandran & Puri,
// Comput. Fluids 179, 2019). The WCSPH test asserts it: with delta+-SPH's shifting (the same
// diffusion for every particle, Sun et al. 2017) the rate is within 0.1%; with Lind's form
// (D proportional to |u_a|, zero at the vortex's stagnation points) it was 48% too fast.
// ISPH still stops with a density drift at t = 0.2 s on this box (fully periodic, pinned
// pressure): not asserted here, measured by tests/bench/speed_accuracy.py.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kSide = 1, kU = 1, kNu = 0.01, kRho = 1000, kEnd = 1.0;
constexpr double kRateTolerance = 0.05, kL1Tolerance = 0.05;
const double kPi = std::numbers::pi;

nlohmann::json taylorGreenBox(int n, const std::string& scheme) {
  return {
      {"fluid",
       {{"density", kRho},
        {"viscosity", kNu * kRho},
        {"initial_velocity", {{"type", "taylor_green"}, {"amplitude", kU}}}}},
      {"domain",
       {{"length", kSide},
        {"height", kSide},
        {"left", {{"type", "periodic"}}},
        {"right", {{"type", "periodic"}}},
        {"bottom", {{"type", "periodic"}}},
        {"top", {{"type", "periodic"}}}}},
      {"bodies", nlohmann::json::array()},
      {"resolution", {{"dx", kSide / n}}},
      {"time", {{"end", kEnd}, {"output_interval", 0.1}}},
      {"method", {{"scheme", scheme}}},
  };
}

struct Decay {
  double rate = 0, rate_error = 0, l1 = 0;
};

Decay measure(const ChannelRun& run) {
  const double k = 2 * kPi / kSide, exact_rate = 2 * k * k * kNu;
  double st = 0, sl = 0, stt = 0, stl = 0;
  int nf = 0;
  Decay d;
  for (const FluidFrame& f : run.frames) {
    double num = 0, den = 0, err = 0, ref = 0;
    const double decay = std::exp(-exact_rate * f.time);
    for (std::size_t i = 0; i < f.u.size(); ++i) {
      const double mu = -std::cos(k * f.x[i]) * std::sin(k * f.y[i]);
      const double mv = std::sin(k * f.x[i]) * std::cos(k * f.y[i]);
      num += f.u[i] * mu + f.v[i] * mv;
      den += mu * mu + mv * mv;
      err += std::abs(f.u[i] - kU * decay * mu) + std::abs(f.v[i] - kU * decay * mv);
      ref += kU * decay * (std::abs(mu) + std::abs(mv));
    }
    const double A = num / den;
    std::printf("  t = %.2f s: amplitude %.5f (exact %.5f)\n", f.time, A, kU * decay);
    const double l = std::log(A);
    st += f.time, sl += l, stt += f.time * f.time, stl += f.time * l, ++nf;
    d.l1 = err / ref;  // at the last frame, t = kEnd
  }
  d.rate = -(nf * stl - st * sl) / (nf * stt - st * st);
  d.rate_error = (d.rate - exact_rate) / exact_rate;
  return d;
}

ChannelRun runCase(const std::string& scheme, int n, Decay& d) {
  ChannelRun run = runChannel(taylorGreenBox(n, scheme), "taylor_green_" + scheme);
  if (run.summary.outcome != RunSummary::Outcome::finished) return run;
  d = measure(run);
  std::printf(
      "[taylor-green %s %dx%d, Re 100] decay rate %.4f /s (exact %.4f), error %+.2f%% "
      "(target %.0f%%); L1 velocity error at t = %.1f s: %.2f%% (target %.0f%%)\n",
      scheme.c_str(), n, n, d.rate, 8 * kPi * kPi * kNu, 100 * d.rate_error, 100 * kRateTolerance,
      kEnd, 100 * d.l1, 100 * kL1Tolerance);
  return run;
}

TEST(TaylorGreen, WcsphDecayRateAndVelocityWithin5PercentAt50x50) {
  const int n = 50;
  Decay d;
  const ChannelRun run = runCase("wcsph", n, d);
  ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished)
      << (run.summary.diagnosis ? run.summary.diagnosis->message : "");
  ASSERT_EQ(run.frames.size(), 11u);
  ASSERT_EQ(run.frames.back().u.size(), static_cast<std::size_t>(n * n));
  const double k = 2 * kPi;
  double prev = 2 * kU;
  for (const FluidFrame& f : run.frames) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < f.u.size(); ++i) {
      const double mu = -std::cos(k * f.x[i]) * std::sin(k * f.y[i]);
      const double mv = std::sin(k * f.x[i]) * std::cos(k * f.y[i]);
      num += f.u[i] * mu + f.v[i] * mv;
      den += mu * mu + mv * mv;
    }
    EXPECT_LT(num / den, prev) << "t = " << f.time;
    EXPECT_GT(num / den, 0) << "t = " << f.time;
    prev = num / den;
  }
  EXPECT_LT(std::abs(d.rate_error), kRateTolerance);
  EXPECT_LT(d.l1, kL1Tolerance);
}

}  // namespace
}  // namespace mitralsph::validation
