#pragma once
// The summary numbers of a finished job, computed from its HDF5 result:
// per elastic body the largest tip displacement |tip(t) - tip(0)| and the largest opening
// angle (the turn of the clamp-to-tip chord from its direction at t = 0), per body the peak
// of |force|, and the peak pressure drop between the scene's first two point probes.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace mitralsph::server::jobs {

// `scene` is the job's full scene (defaults filled in). Numbers the file cannot give are null
// (see api/openapi.yaml, StudySummary). Throws std::runtime_error when the file is unreadable.
nlohmann::json summarizeResult(const std::filesystem::path& result, const nlohmann::json& scene);

}  // namespace mitralsph::server::jobs
