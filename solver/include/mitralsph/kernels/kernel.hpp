#pragma once
// Smoothing kernels in 2D as small value types with precomputed constants.
// q = r / h; both kernels have support 2h. The choice is made once per phase (see
// visitKernel), never per pair.
#include <cmath>
#include <numbers>
#include <variant>

#include "mitralsph/core/types.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

// max(x, 0) as (x + |x|) / 2, exact in floating point, and compiled without a branch (GCC
// turns std::max of doubles into one here, mispredicted at random across a kernel's pieces).
inline Real positivePart(Real x) {
  return 0.5 * (x + std::abs(x));
}

// Paper Eq. 10 (Monaghan & Lattanzio 1985), sigma = 10 / (7 pi h^2).
class CubicSpline {
 public:
  explicit CubicSpline(Real h)
      : h_(h), inv_h_(1 / h), sigma_(10.0 / (7.0 * std::numbers::pi * h * h)) {}
  Real support() const { return 2 * h_; }
  Real h() const { return h_; }
  Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1) return sigma_ * (1 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2) {
      const Real a = 2 - q;
      return sigma_ * 0.25 * a * a * a;
    }
    return 0;
  }
  // dW/dr (negative inside the support).
  Real dWdr(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1) return sigma_ * inv_h_ * (-3 * q + 2.25 * q * q);
    if (q < 2) {
      const Real a = 2 - q;
      return -sigma_ * inv_h_ * 0.75 * a * a;
    }
    return 0;
  }
  // W(r) and F(r) = (dW/dr) / r of a pair (F = 0 at r = 0), without a branch: with
  // a = max(2 - q, 0) and b = max(1 - q, 0), W = sigma (a^3 / 4 - b^3) and
  // dW/dr = sigma / h (3 b^2 - 3 a^2 / 4), the two pieces of W and dWdr in one expression.
  // (Per pair the q < 1 test is unpredictable; its mispredictions cost the neighbour
  // loops more than the arithmetic.)
  void pairValues(Real r, Real& W, Real& F) const {
    const Real q = r * inv_h_;
    const Real a = positivePart(2 - q), b = positivePart(1 - q);
    W = sigma_ * (0.25 * a * a * a - b * b * b);
    // At r = 0 the bracket is 3 - 3 = 0: dividing by 1 there keeps F = 0 without a branch.
    F = sigma_ * inv_h_ * (3 * b * b - 0.75 * a * a) / (r + static_cast<Real>(r == 0));
  }

 private:
  Real h_, inv_h_, sigma_;
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), support 2h, sigma = 7 / (4 pi h^2):
// W = sigma (1 - q/2)^4 (1 + 2q).
class WendlandC2 {
 public:
  explicit WendlandC2(Real h)
      : h_(h), inv_h_(1 / h), sigma_(7.0 / (4.0 * std::numbers::pi * h * h)) {}
  Real support() const { return 2 * h_; }
  Real h() const { return h_; }
  Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2) return 0;
    const Real a = 1 - 0.5 * q;
    return sigma_ * a * a * a * a * (1 + 2 * q);
  }
  // d/dr [(1-q/2)^4 (1+2q)] = -5 q (1-q/2)^3 / h
  Real dWdr(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2) return 0;
    const Real a = 1 - 0.5 * q;
    return -5 * sigma_ * inv_h_ * q * a * a * a;
  }
  // W(r) and F(r) = (dW/dr) / r = -5 sigma / h^2 (1 - q/2)^3, without a branch or a division;
  // F = 0 at r = 0 as for the cubic spline (a coincident pair has no direction).
  void pairValues(Real r, Real& W, Real& F) const {
    const Real q = r * inv_h_;
    const Real a = positivePart(1 - 0.5 * q), a3 = a * a * a;
    W = sigma_ * a3 * a * (1 + 2 * q);
    F = -5 * sigma_ * inv_h_ * inv_h_ * a3 * static_cast<Real>(r > 0);
  }

 private:
  Real h_, inv_h_, sigma_;
};

using AnyKernel = std::variant<CubicSpline, WendlandC2>;

inline AnyKernel makeKernel(Method::Kernel k, Real h) {
  if (k == Method::Kernel::wendland_c2) return WendlandC2(h);
  return CubicSpline(h);
}

// Smoothing length as a multiple of the particle spacing (solver-notes: h = 1.3 dx).
inline constexpr Real kHOverDx = 1.3;

}  // namespace mitralsph
