#pragma once
// Analytic references for the channel validation cases (../shared/reference/validation.md).
// Channel walls at y = 0 and y = L (L = 2a), no slip, flow along x driven by a body force.
#include <cmath>
#include <complex>
#include <numbers>

namespace mitralsph::analytic {

// Plane Poiseuille start-up (Morris, Fox & Zhu 1997), force F from rest at t = 0:
// u(y,t) = F/(2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L)
//          exp(-(2n+1)^2 pi^2 nu t / L^2).
inline double poiseuille(double y, double t, double F, double nu, double L, int terms = 200) {
  const double pi = std::numbers::pi;
  double u = F / (2 * nu) * y * (L - y);
  for (int n = 0; n < terms; ++n) {
    const double k = 2 * n + 1;
    u -= 4 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / L) *
         std::exp(-k * k * pi * pi * nu * t / (L * L));
  }
  return u;
}

// Steady centre-line velocity F L^2 / (8 nu).
inline double poiseuilleMax(double F, double nu, double L) {
  return F * L * L / (8 * nu);
}

// Womersley start-up: the exact solution from rest of u_t = nu u_yy + f0 sin(w t), u = 0 at
// y = 0 and y = L, as an eigenfunction series (so no start-up transient has to decay first).
// With Y = y - L/2 and a = L/2, the modes cos(k_m Y), k_m = (2m+1) pi / (2a), expand the
// uniform force as 1 = sum_m beta_m cos(k_m Y), beta_m = 4 (-1)^m / ((2m+1) pi). Each modal
// amplitude obeys c' = -sigma c + beta f0 sin(w t), c(0) = 0, sigma = nu k^2, so
// c(t) = beta f0 [sigma sin(w t) - w cos(w t) + w exp(-sigma t)] / (sigma^2 + w^2).
inline double womersleyStartup(double y, double t, double f0, double w, double nu, double L,
                               int terms = 4000) {
  const double pi = std::numbers::pi, a = L / 2, Y = y - a;
  const double s = std::sin(w * t), c = std::cos(w * t);
  double u = 0;
  for (int m = 0; m < terms; ++m) {
    const double k = (2 * m + 1) * pi / (2 * a);
    const double sigma = nu * k * k;
    const double beta = (m % 2 == 0 ? 4 : -4) / ((2 * m + 1) * pi);
    u += beta * f0 * (sigma * s - w * c + w * std::exp(-sigma * t)) / (sigma * sigma + w * w) *
         std::cos(k * Y);
  }
  return u;
}

// The periodic (late-time) Womersley solution for f(t) = f0 sin(w t) = Re{-i f0 e^{iwt}}
// (validation.md's Re{f0 e^{iwt}} with f0 -> -i f0), lambda = (1 + i) sqrt(w / (2 nu)):
// u = Re{ -f0 / w [1 - cosh(lambda Y) / cosh(lambda a)] e^{iwt} }.
inline double womersleyPeriodic(double y, double t, double f0, double w, double nu, double L) {
  using C = std::complex<double>;
  const double a = L / 2, Y = y - a;
  const C lambda = C(1, 1) * std::sqrt(w / (2 * nu));
  const C shape = 1.0 - std::cosh(lambda * Y) / std::cosh(lambda * a);
  return std::real(-f0 / w * shape * std::exp(C(0, w * t)));
}

// Amplitude of the periodic velocity at height y: |f0 / w [1 - cosh(lambda Y)/cosh(lambda a)]|.
inline double womersleyAmplitude(double y, double f0, double w, double nu, double L) {
  using C = std::complex<double>;
  const double a = L / 2, Y = y - a;
  const C lambda = C(1, 1) * std::sqrt(w / (2 * nu));
  return std::abs(f0 / w * (1.0 - std::cosh(lambda * Y) / std::cosh(lambda * a)));
}

}  // namespace mitralsph::analytic
