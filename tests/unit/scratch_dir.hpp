#pragma once
// A fresh directory for one test, removed when the test ends.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace mitralsph::testing {

struct ScratchDir {
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("mitralsph_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path operator/(const std::string& file) const { return path / file; }
  std::filesystem::path path;
};

}  // namespace mitralsph::testing
