#pragma once
// Tails a run's event log (mitralsph/io/run_log.hpp) from the head node while the compute node
// appends to it: only whole lines (ending in '\n') are taken, the offset stays before a line
// still being written, and a line that does not parse is skipped rather than stopping the tail.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace mitralsph::server::jobs {

class RunLogTail {
 public:
  explicit RunLogTail(std::filesystem::path path) : path_(std::move(path)) {}
  // The records appended since the last call (none while the file does not exist).
  std::vector<nlohmann::json> readNew();

 private:
  std::filesystem::path path_;
  std::uint64_t offset_ = 0;
};

}  // namespace mitralsph::server::jobs
