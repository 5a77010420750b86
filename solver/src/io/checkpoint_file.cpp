// Restart points. The file is complete before it has its name: write `path.tmp`, flush, close,
// fsync, rename over `path`, fsync the directory. A crash leaves the old checkpoint or the new
// one, and at worst a stray .tmp that the next write replaces.
#include "mitralsph/io/checkpoint_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "hdf5_util.hpp"
#include "mitralsph/io/hdf5_lock.hpp"
#include "result_format.hpp"

namespace mitralsph {

namespace {

constexpr const char* kFormat = "mitralsph-checkpoint";
constexpr std::int32_t kCheckpointVersion = 1;

void fsyncPath(const std::filesystem::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0)
    throw std::runtime_error("cannot open '" + p.string() + "' to fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0)
    throw std::runtime_error("fsync failed for '" + p.string() + "': " + std::strerror(err));
}

void writeTo(const std::filesystem::path& tmp, const CheckpointData& data) {
  h5::Handle file = h5::createFile(tmp);
  h5::writeStringAttribute(file.get(), "format", kFormat, tmp);
  h5::writeScalar<std::int32_t>(file.get(), "format_version", kCheckpointVersion, tmp);
  h5::writeStringAttribute(file.get(), "meta", data.meta.dump(), tmp);
  {
    h5::Handle reals = h5::createGroup(file.get(), "reals", tmp);
    for (const auto& [name, v] : data.reals)
      h5::writeArray<double>(reals.get(), name.c_str(), std::span<const double>(v), 0, nullptr,
                             tmp);
    h5::Handle ints = h5::createGroup(file.get(), "ints", tmp);
    for (const auto& [name, v] : data.ints)
      h5::writeArray<std::int64_t>(ints.get(), name.c_str(), std::span<const std::int64_t>(v), 0,
                                   nullptr, tmp);
  }
  h5::checkOk(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush", tmp);
  if (!file.reset()) h5::fail("cannot close", tmp);
}

template <class T>
std::map<std::string, std::vector<T>> readGroup(hid_t file, const char* group,
                                                const std::filesystem::path& path) {
  std::map<std::string, std::vector<T>> out;
  h5::Handle g = h5::openGroup(file, group, path);
  for (const std::string& name : result_format::childNames(g.get(), path))
    out[name] = h5::readArray<T>(g.get(), name.c_str(), path);
  return out;
}

}  // namespace

void writeCheckpointFile(const std::filesystem::path& path, const CheckpointData& data) {
  for (const auto& [name, v] : data.reals)
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw std::invalid_argument("invalid checkpoint array name '" + name + "'");
  for (const auto& [name, v] : data.ints)
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw std::invalid_argument("invalid checkpoint array name '" + name + "'");
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  try {
    Hdf5Lock lock;
    writeTo(tmp, data);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  fsyncPath(tmp, false);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename checkpoint '" + tmp.string() + "' to '" +
                             path.string() + "': " + ec.message());
  fsyncPath(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path(), true);
}

CheckpointData readCheckpointFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("checkpoint file '" + path.string() + "' does not exist");
  Hdf5Lock lock;
  try {
    h5::Handle file = h5::openFile(path, false);
    if (!h5::hasAttribute(file.get(), "format") ||
        h5::readStringAttribute(file.get(), "format", path) != kFormat)
      throw std::runtime_error("not a MitralSPH checkpoint");
    const auto version = h5::readScalar<std::int32_t>(file.get(), "format_version", path);
    if (version != kCheckpointVersion)
      throw std::runtime_error("checkpoint format_version " + std::to_string(version) +
                               " is not supported (expected " + std::to_string(kCheckpointVersion) +
                               ")");
    CheckpointData data;
    data.meta = nlohmann::json::parse(h5::readStringAttribute(file.get(), "meta", path));
    data.reals = readGroup<double>(file.get(), "reals", path);
    data.ints = readGroup<std::int64_t>(file.get(), "ints", path);
    return data;
  } catch (const std::exception& e) {
    throw std::runtime_error("checkpoint file '" + path.string() +
                             "' is unreadable or corrupt: " + e.what());
  }
}

}  // namespace mitralsph
