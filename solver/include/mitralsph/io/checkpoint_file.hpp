#pragma once
// A restart point: named arrays and a JSON header in one HDF5 file. Written under a temporary
// name, fsynced and renamed, so a crash never leaves a half-written checkpoint in place.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mitralsph {

struct CheckpointData {
  nlohmann::json meta;  // scalars: time, step, counters, format version
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
};

void writeCheckpointFile(const std::filesystem::path& path, const CheckpointData& data);
// Throws std::runtime_error when the file is missing or unreadable.
CheckpointData readCheckpointFile(const std::filesystem::path& path);

}  // namespace mitralsph
