#pragma once
// Basic numeric types shared by the whole solver. SI units throughout.
#include <Eigen/Core>
#include <cstdint>

namespace mitralsph {

using Real = double;
using Vec2 = Eigen::Matrix<Real, 2, 1>;
using Index = std::int32_t;      // particle index inside one step's arrays
using ParticleId = std::int64_t;  // a particle's lifelong identity

}  // namespace mitralsph
