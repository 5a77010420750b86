#pragma once
// Solid-only per-particle state, beside ParticleSet (STYLE.md): the deviatoric stress of the
// elastic particles, their reference (t = 0) positions and whether the body's clamp holds
// them. Indexed like the real particles of ParticleSet (size n_real; zero stress, reference
// position and unclamped for particles that are not elastic) and permuted with them.
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/materials/elastic_solid.hpp"

namespace mitralsph {

struct SolidState {
  std::vector<Stress4> S;     // deviatoric stress (Pa)
  std::vector<Vec2> x0;       // reference position (m)
  std::vector<char> clamped;  // inside the body's clamp at t = 0: u = 0, never moves

  bool empty() const { return S.empty(); }
  // Reorders like ParticleSet::permute (entry k takes the old entry order[k]); no-op if empty.
  void permute(const std::vector<Index>& order);
};

}  // namespace mitralsph
