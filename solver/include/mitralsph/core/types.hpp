#pragma once
// Basic numeric types shared by the whole solver. SI units throughout.
#include <Eigen/Core>
#include <cstdint>

namespace mitralsph {

using Real = double;
using Vec2 = Eigen::Matrix<Real, 2, 1>;
using Index = std::int32_t;      // particle index inside one step's arrays
using ParticleId = std::int64_t;  // a particle's lifelong identity

// Loops over fewer particles than this run on one thread: below it OpenMP's fork/join costs
// more than the loop (measured 10x slower with 2 threads on 460 particles of a loaded machine).
inline constexpr Index kParallelThreshold = 2048;

}  // namespace mitralsph
