#pragma once
// Where a job's files live under the data folder: jobs/ID/ID.h5 (the result, named as the
// result route names it), jobs/ID/ID.xmf (its XDMF sidecar), jobs/ID/checkpoint.h5, and for
// runs elsewhere jobs/ID/scene.json, jobs/ID/events.ndjson, jobs/ID/frames/NNNNNN.h5.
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
  // Written for runs in another process (a cluster node): the scene it reads, its event log
  // (mitralsph/io/run_log.hpp) and one file per frame (mitralsph/io/frame_export.hpp).
  std::filesystem::path scene(const std::string& id) const { return folder(id) / "scene.json"; }
  std::filesystem::path runLog(const std::string& id) const {
    return folder(id) / "events.ndjson";
  }
  std::filesystem::path frames(const std::string& id) const { return folder(id) / "frames"; }
  // Removes the job's folder; false when something could not be removed.
  bool remove(const std::string& id) const;

 private:
  std::filesystem::path root_;
};

}  // namespace mitralsph::server::storage
