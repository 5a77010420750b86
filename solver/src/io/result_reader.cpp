// Reading result files back: the server serves frames of runs that may still be writing, in
// this process (through HDF5's shared open file, under the global lock) or from a finished file.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "hdf5_util.hpp"
#include "mitralsph/io/hdf5_lock.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "result_format.hpp"

namespace mitralsph {

namespace result_format {

std::string frameName(int index) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", index);
  return name;
}

std::optional<int> parseFrameName(const std::string& name) {
  if (name.size() < 6 || name.size() > 9) return std::nullopt;
  int value = 0;
  for (char c : name) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

namespace {

herr_t collectName(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

bool wanted(const std::vector<std::string>& fields, std::string_view name) {
  return fields.empty() || std::find(fields.begin(), fields.end(), name) != fields.end();
}

constexpr std::array<std::string_view, 7> kFields = {"position", "velocity", "pressure", "density",
                                                     "kind",     "id",       "stress"};

}  // namespace

std::vector<std::string> childNames(hid_t group, const std::filesystem::path& path) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  h5::checkOk(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collectName, &names),
              "cannot list group in", path);
  return names;
}

std::int64_t framesComplete(hid_t snapshots, const std::filesystem::path& path) {
  if (!h5::hasAttribute(snapshots, kFramesComplete))
    return std::numeric_limits<std::int64_t>::max();
  return h5::readScalar<std::int64_t>(snapshots, kFramesComplete, path);
}

namespace {

bool linkExists(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  const htri_t r = H5Lexists(loc, name.c_str(), H5P_DEFAULT);
  if (r < 0) h5::fail("cannot look up " + name + " in", path);
  return r > 0;
}

}  // namespace

std::int64_t linkCount(hid_t group, const std::filesystem::path& path) {
  H5G_info_t info;
  h5::checkOk(H5Gget_info(group, &info), "cannot read the link count of a group in", path);
  return static_cast<std::int64_t>(info.nlinks);
}

namespace {

std::out_of_range noSuchFrame(int frame, const std::filesystem::path& path) {
  return std::out_of_range("frame " + std::to_string(frame) + " does not exist in '" +
                           path.string() + "'");
}

// A frame group found by address: the attributes every frame group carries, or nullopt.
struct ScannedFrame {
  int index = 0;
  std::int64_t generation = 0;
};
std::optional<ScannedFrame> frameAt(hid_t file, haddr_t addr, const std::filesystem::path& path) {
  const hid_t id = H5Oopen_by_addr(file, addr);
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  h5::Handle obj(id, H5Oclose);
  if (H5Iget_type(id) != H5I_GROUP) return std::nullopt;
  for (const char* a : {"index", kGeneration, "time", "step"})
    if (!h5::hasAttribute(id, a)) return std::nullopt;
  try {
    for (const char* d : {"position", "velocity", "pressure", "density", "kind", "id"})
      if (!linkExists(id, d, path)) return std::nullopt;
    ScannedFrame f;
    f.index = static_cast<int>(h5::readScalar<std::int64_t>(id, "index", path));
    f.generation = h5::readScalar<std::int64_t>(id, kGeneration, path);
    return f;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

}  // namespace

std::map<int, haddr_t> scanFrames(hid_t file, const std::filesystem::path& path) {
  std::map<int, std::pair<std::int64_t, haddr_t>> best;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "' to recover its frames");
  constexpr size_t kBlock = 1 << 22;
  std::vector<char> buf(kBlock + 3);
  size_t carry = 0;
  std::uint64_t base = 0;  // file offset of buf[0]
  while (in) {
    in.read(buf.data() + carry, static_cast<std::streamsize>(kBlock));
    const size_t n = carry + static_cast<size_t>(in.gcount());
    if (n < 4) break;
    for (size_t k = 0; k + 4 <= n; ++k) {
      if (std::memcmp(buf.data() + k, "OHDR", 4) != 0) continue;
      const auto f = frameAt(file, base + k, path);
      if (!f) continue;
      auto it = best.find(f->index);
      if (it == best.end() || it->second.first <= f->generation)
        best[f->index] = {f->generation, base + k};
    }
    std::memmove(buf.data(), buf.data() + n - 3, 3);
    base += n - 3;
    carry = 3;
  }
  std::map<int, haddr_t> out;
  for (const auto& [index, found] : best) out[index] = found.second;
  return out;
}

h5::Handle openFrame(hid_t file, int frame, const std::filesystem::path& path) {
  if (frame < 0) throw noSuchFrame(frame, path);
  const std::string name = frameName(frame);
  try {
    h5::Handle snapshots = h5::openGroup(file, "snapshots", path);
    if (frame >= framesComplete(snapshots.get(), path) || !linkExists(snapshots.get(), name, path))
      throw noSuchFrame(frame, path);
    return h5::openGroup(snapshots.get(), name, path);
  } catch (const std::runtime_error&) {
    // /snapshots or this frame's group is unreadable: look for the frame itself.
  }
  const auto found = scanFrames(file, path);
  const auto it = found.find(frame);
  if (it == found.end()) throw noSuchFrame(frame, path);
  return h5::Handle(h5::checkId(H5Oopen_by_addr(file, it->second), "cannot open a frame in", path),
                    H5Oclose);
}

std::vector<FrameSummary> listFramesIn(hid_t file, const std::filesystem::path& path) {
  std::vector<FrameSummary> out;
  const auto summary = [&](hid_t g, int index) {
    try {
      FrameSummary s;
      s.index = index;
      s.time = h5::readScalar<double>(g, "time", path);
      s.step = static_cast<long>(h5::readScalar<std::int64_t>(g, "step", path));
      for (auto [name, count] : {std::pair{"leaflet_crossings", &s.leaflet_crossings},
                                 std::pair{"leaflet_put_back", &s.leaflet_put_back}})
        if (h5::hasAttribute(g, name))
          *count = static_cast<long>(h5::readScalar<std::int64_t>(g, name, path));
      if (h5::hasAttribute(g, "exchange_density_peak"))
        s.exchange_density_peak = h5::readScalar<double>(g, "exchange_density_peak", path);
      out.push_back(s);
    } catch (const std::runtime_error&) {
      // A frame whose metadata cannot be read is not listed; reopen() repairs the file.
    }
  };
  try {
    if (!linkExists(file, "snapshots", path)) return out;
    h5::Handle snapshots = h5::openGroup(file, "snapshots", path);
    // Frames are looked up by name below the marker, never by iterating /snapshots: a kill
    // can leave the link index of the frame in flight half-written, and H5Literate over that
    // dense storage crashed in HDF5's own clean-up (a double free, 1 in ~500 SIGKILL trials);
    // a lookup reads only checksummed B-tree nodes and fails cleanly, and then the scan below
    // takes over.
    const std::int64_t limit = std::min<std::int64_t>(framesComplete(snapshots.get(), path),
                                                      linkCount(snapshots.get(), path));
    for (int index = 0; index < limit; ++index) {
      const std::string name = frameName(index);
      if (!linkExists(snapshots.get(), name, path)) continue;
      const hid_t g = H5Gopen2(snapshots.get(), name.c_str(), H5P_DEFAULT);
      if (g < 0) {
        H5Eclear2(H5E_DEFAULT);
        continue;
      }
      h5::Handle group(g, H5Gclose);
      summary(g, index);
    }
  } catch (const std::runtime_error&) {
    // The crash tore /snapshots: list the frame groups that are still intact.
    out.clear();
    for (const auto& [index, addr] : scanFrames(file, path)) {
      const hid_t g = H5Oopen_by_addr(file, addr);
      if (g < 0) continue;
      h5::Handle group(g, H5Oclose);
      summary(g, index);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const FrameSummary& a, const FrameSummary& b) { return a.index < b.index; });
  return out;
}

FrameArrays readFrameIn(hid_t file, int frame, const std::vector<std::string>& fields,
                        const std::filesystem::path& path) {
  for (const std::string& f : fields)
    if (std::find(kFields.begin(), kFields.end(), f) == kFields.end())
      throw std::invalid_argument("unknown frame field '" + f +
                                  "' (position, velocity, pressure, density, kind, id, stress)");
  h5::Handle g = openFrame(file, frame, path);
  FrameArrays out;
  out.info.index = frame;
  out.info.time = h5::readScalar<double>(g.get(), "time", path);
  out.info.step = static_cast<long>(h5::readScalar<std::int64_t>(g.get(), "step", path));
  const hid_t id = g.get();
  if (wanted(fields, "position")) out.position = h5::readArray<double>(id, "position", path);
  if (wanted(fields, "velocity")) out.velocity = h5::readArray<double>(id, "velocity", path);
  if (wanted(fields, "pressure")) out.pressure = h5::readArray<double>(id, "pressure", path);
  if (wanted(fields, "density")) out.density = h5::readArray<double>(id, "density", path);
  if (wanted(fields, "kind")) out.kind = h5::readArray<std::int32_t>(id, "kind", path);
  if (wanted(fields, "id")) out.id = h5::readArray<std::int64_t>(id, "id", path);
  if (wanted(fields, "stress") && h5::exists(id, "stress"))
    out.stress = h5::readArray<double>(id, "stress", path);
  return out;
}

}  // namespace result_format

std::vector<FrameSummary> listFrames(const std::filesystem::path& path) {
  Hdf5Lock lock;
  h5::Handle file = h5::openFile(path, false);
  return result_format::listFramesIn(file.get(), path);
}

FrameArrays readFrame(const std::filesystem::path& path, int frame,
                      const std::vector<std::string>& fields) {
  Hdf5Lock lock;
  h5::Handle file = h5::openFile(path, false);
  return result_format::readFrameIn(file.get(), frame, fields, path);
}

}  // namespace mitralsph
