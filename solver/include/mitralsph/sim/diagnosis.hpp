#pragma once
// Why a run stopped unstable: which check, when, where, which particles.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mitralsph/core/types.hpp"

namespace mitralsph {

struct OffendingParticle {
  ParticleId id = 0;
  int kind = 0;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Real pressure = 0, density = 0;
  Real value = 0;  // the quantity that broke the limit
};

struct Diagnosis {
  std::string reason;   // machine-readable: nan, left_domain, density_drift, velocity_blowup,
                        // time_step_collapse, pressure_solver_failed
  std::string limit;    // the limit that was broken, in words with its number
  std::string message;  // one sentence for a person
  long step = 0;
  Real time = 0;
  std::vector<OffendingParticle> particles;  // the worst few
  nlohmann::json toJson() const;
};

}  // namespace mitralsph
