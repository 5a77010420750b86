#pragma once
// Time series of a result file read back by path: /bodies/NAME/force, /bodies/NAME/tip,
// /probes/NAME/pressure, ... (api/hdf5-layout.md). Generic on purpose: the series a run writes
// grow with the solver, and a reader that names each one would lag behind the writer.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mitralsph {

struct SeriesArray {
  std::vector<std::size_t> shape;  // {T} or {T, C}
  std::vector<double> values;      // row-major, converted to double
  std::size_t rows() const { return shape.empty() ? 0 : shape[0]; }
  std::size_t cols() const { return shape.size() < 2 ? 1 : shape[1]; }
};

// Names of the members of `group` (e.g. "bodies", "probes"), sorted; empty when the group
// does not exist.
std::vector<std::string> listResultGroup(const std::filesystem::path& path,
                                         const std::string& group);

// The numeric dataset at `dataset` (e.g. "bodies/leaflet/force"); nullopt when it does not
// exist. Throws std::runtime_error when the file or the dataset cannot be read.
std::optional<SeriesArray> readResultSeries(const std::filesystem::path& path,
                                            const std::string& dataset);

}  // namespace mitralsph
