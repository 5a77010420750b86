#pragma once
// A bound on the particles a scene's lattices can hold, from the domain, the bodies and their
// spacings alone. It is checked before the particles are built for the estimate, so a small
// request with a tiny dx cannot make the server allocate billions of particles only to learn
// that the job is too large.
#include <string>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph::server::jobs {

double latticeParticleBound(const Scene& scene);
// Throws ServiceError(over_memory_cap) when even a quarter of the bound's memory exceeds
// `max_mb`: generous, so every scene the exact estimate would admit is still estimated.
void refuseHugeLattice(const Scene& scene, double max_mb, const std::string& prefix);

}  // namespace mitralsph::server::jobs
