#include "storage/job_files.hpp"

#include <system_error>

#include "mitralsph/io/result_writer.hpp"

namespace mitralsph::server::storage {

std::filesystem::path JobFiles::xdmf(const std::string& id) const {
  return xdmfPathFor(result(id));
}

bool JobFiles::remove(const std::string& id) const {
  std::error_code ec;
  std::filesystem::remove_all(folder(id), ec);
  return !ec;
}

}  // namespace mitralsph::server::storage
