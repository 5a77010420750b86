#pragma once
// Where a job's files live under the data folder: jobs/ID/ID.h5 (the result, named as the
// result route names it), jobs/ID/ID.xmf (its XDMF sidecar), jobs/ID/checkpoint.h5.
#include <filesystem>
#include <string>

namespace mitralsph::server::storage {

class JobFiles {
 public:
  explicit JobFiles(std::filesystem::path data_dir) : root_(std::move(data_dir) / "jobs") {}
  std::filesystem::path folder(const std::string& id) const { return root_ / id; }
  std::filesystem::path result(const std::string& id) const { return folder(id) / (id + ".h5"); }
  std::filesystem::path xdmf(const std::string& id) const;
  std::filesystem::path checkpoint(const std::string& id) const {
    return folder(id) / "checkpoint.h5";
  }
  // Removes the job's folder; false when something could not be removed.
  bool remove(const std::string& id) const;

 private:
  std::filesystem::path root_;
};

}  // namespace mitralsph::server::storage
