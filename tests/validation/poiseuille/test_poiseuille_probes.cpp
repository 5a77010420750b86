// Probes (scene "probes", HDF5 /probes/NAME) on plane Poiseuille start-up flow (Morris, Fox &
// Zhu 1997; validation.md): a point probe on the centre line against the analytic u(L/2, t)
// and a section across the gap against the analytic flow rate Q(t) = int_0^L u(y, t) dy, at
// the test resolution of the Poiseuille validation (40 particles across).
// Tolerance: 1% of the steady u_max and of the steady Q = F L^3 / (12 nu), what the particle
// profile itself meets at this resolution (validation.md: good SPH is within ~1%).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stop_token>

#include "mitralsph/io/result_series.hpp"
#include "validation/analytic.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kL = 1e-3, kNu = 1e-6, kRho = 1000, kF = 2e-4;
constexpr int kAcross = 40;
constexpr double kTolerance = 0.01;

// Q(t) by Simpson's rule on the analytic profile (2000 intervals: exact to ~1e-12 here).
double flowRate(double t) {
  const int m = 2000;
  double s = 0;
  for (int k = 0; k <= m; ++k) {
    const double w = k == 0 || k == m ? 1 : (k % 2 ? 4 : 2);
    s += w * analytic::poiseuille(kL * k / m, t, kF, kNu, kL);
  }
  return s * kL / (3 * m);
}

TEST(PoiseuilleProbes, PointVelocityAndSectionFlowRateMatchTheSeries) {
  namespace fs = std::filesystem;
  const double dx = kL / kAcross, x = 5 * dx;
  nlohmann::json scene =
      periodicChannel(kL, kAcross, kRho, kNu * kRho,
                      {{"amplitude", {kF, 0.0}}, {"waveform", "constant"}}, 0.1125, 0.0225);
  scene["probes"] = {
      {{"name", "centre"}, {"type", "point"}, {"at", {x, kL / 2}}},
      {{"name", "gap"}, {"type", "section"}, {"from", {x, 0.0}}, {"to", {x, kL}}},
      {{"name", "outside"}, {"type", "point"}, {"at", {x, -5 * dx}}},
  };
  const fs::path out =
      fs::temp_directory_path() / ("mitralsph_probes_" + std::to_string(::getpid()) + ".h5");
  RunOptions opt;
  opt.output = out;
  opt.threads = testThreads();
  {
    Simulation sim(loadScene(scene), opt);
    FrameCollector obs;
    const RunSummary sum = sim.run({}, std::stop_token{}, obs);
    ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished);
  }
  const auto t = readResultSeries(out, "probes/centre/time");
  const auto u = readResultSeries(out, "probes/centre/velocity");
  const auto p = readResultSeries(out, "probes/centre/pressure");
  const auto q = readResultSeries(out, "probes/gap/flow_rate");
  const auto tq = readResultSeries(out, "probes/gap/time");
  const auto wall = readResultSeries(out, "probes/outside/pressure");
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(xdmfPathFor(out), ec);
  ASSERT_TRUE(t && u && p && q && tq && wall);
  ASSERT_EQ(t->rows(), 6u);  // t = 0, 0.0225, ..., 0.1125
  ASSERT_EQ(u->rows(), t->rows());
  ASSERT_EQ(q->rows(), t->rows());
  EXPECT_EQ(tq->values, t->values);
  const double u_max = analytic::poiseuilleMax(kF, kNu, kL);
  const double q_steady = kF * kL * kL * kL / (12 * kNu);
  double worst_u = 0, worst_q = 0;
  for (std::size_t k = 1; k < t->rows(); ++k) {
    const double tk = t->values[k];
    const double u_exact = analytic::poiseuille(kL / 2, tk, kF, kNu, kL);
    const double q_exact = flowRate(tk);
    const double eu = (u->values[2 * k] - u_exact) / u_max;
    const double eq = (q->values[k] - q_exact) / q_steady;
    std::printf(
        "Poiseuille probes t = %.4f s: centre u = %.5e m/s (series %.5e, error %+.3f%% of u_max), "
        "v = %+.1e; flow rate %.5e m^2/s (series %.5e, error %+.3f%% of steady Q)\n",
        tk, u->values[2 * k], u_exact, 100 * eu, u->values[2 * k + 1], q->values[k], q_exact,
        100 * eq);
    worst_u = std::max(worst_u, std::abs(eu));
    worst_q = std::max(worst_q, std::abs(eq));
    EXPECT_LT(std::abs(u->values[2 * k + 1]), 0.01 * u_max);
    EXPECT_TRUE(std::isfinite(p->values[k]));
  }
  std::printf(
      "[poiseuille probes] worst centre-line velocity error %.3f%% of u_max, worst flow "
      "rate error %.3f%% of the steady Q (tolerance %.0f%%)\n",
      100 * worst_u, 100 * worst_q, 100 * kTolerance);
  EXPECT_LT(worst_u, kTolerance);
  EXPECT_LT(worst_q, kTolerance);
  // A point probe with no fluid within the kernel's reach (below the wall layers) reads NaN.
  for (double v : wall->values) EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace mitralsph::validation
