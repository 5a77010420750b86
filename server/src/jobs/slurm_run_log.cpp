#include "jobs/slurm_run_log.hpp"

#include <fstream>
#include <string>

namespace mitralsph::server::jobs {

std::vector<nlohmann::json> RunLogTail::readNew() {
  std::vector<nlohmann::json> out;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return out;
  in.seekg(static_cast<std::streamoff>(offset_));
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (std::size_t nl; (nl = chunk.find('\n', start)) != std::string::npos; start = nl + 1) {
    const std::string line = chunk.substr(start, nl - start);
    if (line.empty()) continue;
    try {
      auto j = nlohmann::json::parse(line);
      if (j.is_object()) out.push_back(std::move(j));
    } catch (const nlohmann::json::parse_error&) {
      // A torn line can only come from a writer that died mid-write; the next line is whole.
    }
  }
  offset_ += start;
  return out;
}

}  // namespace mitralsph::server::jobs
