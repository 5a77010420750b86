#include "mitralsph/io/frame_export.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "hdf5_util.hpp"
#include "mitralsph/io/hdf5_lock.hpp"
#include "result_format.hpp"

namespace mitralsph {

namespace fmt = result_format;

std::filesystem::path frameFilePath(const std::filesystem::path& dir, int index) {
  return dir / (fmt::frameName(index) + ".h5");
}

namespace {

// The rename is only durable once the directory entry is on disk too.
void syncDirectory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void exportFrame(const std::filesystem::path& result, int index,
                 const std::filesystem::path& dest) {
  const std::filesystem::path tmp = dest.string() + ".tmp";
  {
    Hdf5Lock lock;
    // In the writing process HDF5 shares the open file, so this sees the committed frame.
    h5::Handle src = h5::openFile(result, false);
    h5::Handle frame = fmt::openFrame(src.get(), index, result);
    h5::Handle out = h5::createFile(tmp);
    h5::Handle snapshots = h5::createGroup(out.get(), "snapshots", tmp);
    const std::string name = fmt::frameName(index);
    h5::checkOk(H5Ocopy(frame.get(), ".", snapshots.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                "cannot copy a frame into", tmp);
    h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kFramesComplete, index + 1, tmp);
    snapshots.reset();
    h5::checkOk(H5Fflush(out.get(), H5F_SCOPE_GLOBAL), "cannot flush", tmp);
    h5::syncFile(out.get(), tmp);
    if (!out.reset()) h5::fail("cannot close", tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, dest, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + dest.string() +
                             "': " + ec.message());
  syncDirectory(dest.parent_path());
}

}  // namespace mitralsph
