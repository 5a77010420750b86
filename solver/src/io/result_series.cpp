#include "mitralsph/io/result_series.hpp"

#include <algorithm>
#include <sstream>

#include "hdf5_util.hpp"
#include "mitralsph/io/hdf5_lock.hpp"

namespace mitralsph {

namespace {

herr_t collectName(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

// H5Lexists on "a/b/c" fails when "a/b" is missing, so each link of the path is checked in turn.
bool pathExists(hid_t file, const std::string& path) {
  std::stringstream ss(path);
  std::string part, prefix;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    prefix += (prefix.empty() ? "" : "/") + part;
    if (!h5::exists(file, prefix)) return false;
  }
  return !prefix.empty();
}

}  // namespace

std::vector<std::string> listResultGroup(const std::filesystem::path& path,
                                         const std::string& group) {
  Hdf5Lock lock;
  h5::Handle file = h5::openFile(path, false);
  std::vector<std::string> names;
  if (!pathExists(file.get(), group)) return names;
  h5::Handle g = h5::openGroup(file.get(), group, path);
  hsize_t idx = 0;
  h5::checkOk(H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collectName, &names),
              "cannot list group in", path);
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<SeriesArray> readResultSeries(const std::filesystem::path& path,
                                            const std::string& dataset) {
  Hdf5Lock lock;
  h5::Handle file = h5::openFile(path, false);
  if (!pathExists(file.get(), dataset)) return std::nullopt;
  std::vector<hsize_t> dims;
  SeriesArray out;
  out.values = h5::readArray<double>(file.get(), dataset.c_str(), path, &dims);
  out.shape.assign(dims.begin(), dims.end());
  return out;
}

}  // namespace mitralsph
