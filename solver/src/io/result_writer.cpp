// The run's result file. Crash safety (api/hdf5-layout.md) rests on one commit order per frame:
// write the frame's group, H5Fflush + fsync, then raise `frames_complete` on /snapshots and
// flush again. Readers show only frames below the marker. The root group is never rewritten
// after creation and a frame group never after its commit, so when a kill tears the one
// structure that every frame rewrites (/snapshots: its link index and header), the frames can
// still be found by their own headers (result_format::scanFrames) and the file rebuilt.
#include "mitralsph/io/result_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "hdf5_util.hpp"
#include "mitralsph/io/hdf5_lock.hpp"
#include "result_format.hpp"
#include "xdmf.hpp"

namespace mitralsph {

namespace fmt = result_format;

namespace {

// Body and probe samples are buffered and written with the next frame or flush: a solver may
// sample forces every step, and one small HDF5 append per step would cost more than the step's
// output.
constexpr size_t kMaxPendingSamples = 4096;
constexpr hsize_t kBodyChunk = 1024;

// The datasets a time series group (/bodies/NAME, /probes/NAME) may hold, in the order they
// are created: `time` first, then the values (api/hdf5-layout.md). cols 0: one value per row.
struct SeriesSpec {
  const char* name;
  hsize_t cols;
  const char* units;
  const char* columns;  // JSON list naming the columns, or null
};
constexpr SeriesSpec kSeriesSpecs[] = {
    {"time", 0, "s", nullptr},
    {"force", 2, "N/m", nullptr},
    {"tip", 2, "m", nullptr},
    {"max_von_mises", 0, "Pa", nullptr},
    {"energy", 2, "J/m", R"(["kinetic", "elastic"])"},
    {"pressure", 0, "Pa", nullptr},
    {"velocity", 2, "m/s", nullptr},
    {"flow_rate", 0, "m^2/s", nullptr},
};

const SeriesSpec* seriesSpec(const std::string& name) {
  for (const SeriesSpec& s : kSeriesSpecs)
    if (name == s.name) return &s;
  return nullptr;
}

struct SeriesColumn {
  const SeriesSpec* spec = nullptr;
  h5::Handle d;
  std::vector<double> pending;
};

// One group's series: columns[0] is `time`; every column has `count` rows on disk.
struct Series {
  std::vector<SeriesColumn> columns;
  hsize_t count = 0;

  SeriesColumn& column(const char* name) {
    for (SeriesColumn& c : columns)
      if (std::string(c.spec->name) == name) return c;
    throw std::logic_error(std::string("result series has no column '") + name + "'");
  }
  bool has(const char* name) const {
    for (const SeriesColumn& c : columns)
      if (std::string(c.spec->name) == name) return true;
    return false;
  }
};

void checkSeriesName(const char* what, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw std::invalid_argument(std::string("invalid ") + what + " name '" + name +
                                "' for the result file");
}

// Units of Diagnosis::OffendingParticle::value, which depend on the check that fired.
const char* valueUnits(const std::string& reason) {
  if (reason == "velocity_blowup") return "m/s";
  if (reason == "left_domain") return "m";
  if (reason == "time_step_collapse") return "s";
  return "1";
}

void requireSize(size_t got, size_t want, const char* name) {
  if (got != want)
    throw std::invalid_argument(std::string("FrameData.") + name + " has " + std::to_string(got) +
                                " values, expected " + std::to_string(want));
}

void syncDirectory(const std::filesystem::path& file) {
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

struct ResultWriter::Impl {
  std::filesystem::path path;
  h5::Handle file, snapshots, bodies, probes;
  std::vector<XdmfFrame> frames;
  std::map<std::string, Series> series;  // by "bodies/NAME" or "probes/NAME"
  bool write_xdmf = true;
  std::int64_t generation = 0;
  bool failed = false;  // a write threw: the file may hold a torn block, close leaves it marked

  void requireOpen() const {
    if (!file) throw std::logic_error("result file '" + path.string() + "' is closed");
  }

  void create(const nlohmann::json& scene, const std::map<std::string, int>& kinds) {
    file = h5::createFile(path);
    h5::writeScalar<std::int32_t>(file.get(), "format_version", fmt::kFormatVersion, path);
    h5::writeStringAttribute(file.get(), "kinds", nlohmann::json(kinds).dump(), path);
    h5::writeStringDataset(file.get(), "scene", scene.dump(), path);
    snapshots = h5::createGroup(file.get(), "snapshots", path);
    h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kFramesComplete, 0, path);
    h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kGeneration, 0, path);
    h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kWriting, 1, path);
    bodies = h5::createGroup(file.get(), "bodies", path);
    probes = h5::createGroup(file.get(), "probes", path);
  }

  void writeFrameGroup(const FrameData& f, int index) {
    const size_t n = f.pressure.size();
    requireSize(f.position.size(), 2 * n, "position");
    requireSize(f.velocity.size(), 2 * n, "velocity");
    requireSize(f.density.size(), n, "density");
    requireSize(f.kind.size(), n, "kind");
    requireSize(f.id.size(), n, "id");
    if (!f.stress.empty()) requireSize(f.stress.size(), 4 * n, "stress");

    const std::string name = fmt::frameName(index);
    // Left over from a write that failed (disk full) or a crash: never complete, so replace it.
    if (h5::exists(snapshots.get(), name))
      h5::checkOk(H5Ldelete(snapshots.get(), name.c_str(), H5P_DEFAULT),
                  "cannot remove an incomplete frame from", path);
    h5::Handle g = h5::createGroup(snapshots.get(), name, path);
    h5::writeScalar<std::int64_t>(g.get(), "index", index, path);
    h5::writeScalar<std::int64_t>(g.get(), fmt::kGeneration, generation, path);
    h5::writeScalar<double>(g.get(), "time", f.time, path);
    h5::writeScalar<std::int64_t>(g.get(), "step", f.step, path);
    if (f.has_leaflet_counts) {
      h5::writeScalar<std::int64_t>(g.get(), "leaflet_crossings", f.leaflet_crossings, path);
      h5::writeScalar<std::int64_t>(g.get(), "leaflet_put_back", f.leaflet_put_back, path);
    }
    if (f.has_exchange_peak)
      h5::writeScalar<double>(g.get(), "exchange_density_peak", f.exchange_density_peak, path);
    const hid_t id = g.get();
    h5::writeArray<double>(id, "position", f.position, 2, "m", path);
    h5::writeArray<double>(id, "velocity", f.velocity, 2, "m/s", path);
    h5::writeArray<double>(id, "pressure", f.pressure, 0, "Pa", path);
    h5::writeArray<double>(id, "density", f.density, 0, "kg/m^3", path);
    h5::writeArray<std::int32_t>(id, "kind", f.kind, 0, "1", path);
    h5::writeArray<std::int64_t>(id, "id", f.id, 0, "1", path);
    if (!f.stress.empty()) h5::writeArray<double>(id, "stress", f.stress, 4, "Pa", path);
    frames.push_back({index, f.time, n, !f.stress.empty()});
  }

  hid_t groupOf(const std::string& top) const {
    return top == "probes" ? probes.get() : bodies.get();
  }

  // The series of /TOP/NAME as it is in the file (every known dataset it holds), or nullptr
  // when the group does not exist yet.
  Series* openSeries(const std::string& top, const std::string& name) {
    const std::string key = top + "/" + name;
    auto it = series.find(key);
    if (it != series.end()) return &it->second;
    if (!h5::exists(groupOf(top), name)) return nullptr;
    h5::Handle g = h5::openGroup(groupOf(top), name, path);
    Series s;
    for (const SeriesSpec& spec : kSeriesSpecs) {
      if (!h5::exists(g.get(), spec.name)) continue;
      SeriesColumn c;
      c.spec = &spec;
      c.d = h5::Handle(h5::checkId(H5Dopen2(g.get(), spec.name, H5P_DEFAULT),
                                   "cannot open a time series in", path),
                       H5Dclose);
      s.columns.push_back(std::move(c));
    }
    if (s.columns.empty() || std::string(s.columns[0].spec->name) != "time")
      throw std::runtime_error("result file '" + path.string() + "': /" + key + " has no time");
    s.count = h5::datasetShape(s.columns[0].d.get(), path).at(0);
    return &series.emplace(key, std::move(s)).first->second;
  }

  // The series of /TOP/NAME with exactly `columns` (time first), created when new.
  Series& seriesFor(const std::string& top, const std::string& name,
                    std::initializer_list<const char*> columns) {
    if (Series* s = openSeries(top, name)) {
      for (const char* c : columns)
        if (!s->has(c))
          throw std::logic_error("result series /" + top + "/" + name + " has no '" + c + "'");
      return *s;
    }
    h5::Handle g = h5::createGroup(groupOf(top), name, path);
    Series s;
    for (const char* c : columns) {
      const SeriesSpec* spec = seriesSpec(c);
      if (!spec) throw std::logic_error(std::string("unknown result series '") + c + "'");
      SeriesColumn col;
      col.spec = spec;
      col.d = createSeries(g.get(), *spec);
      s.columns.push_back(std::move(col));
    }
    return series.emplace(top + "/" + name, std::move(s)).first->second;
  }

  h5::Handle createSeries(hid_t g, const SeriesSpec& spec) {
    const hsize_t cols = spec.cols;
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {0, cols}, maxdims[2] = {H5S_UNLIMITED, cols},
                  chunk[2] = {kBodyChunk, cols};
    h5::Handle space(H5Screate_simple(rank, dims, maxdims), H5Sclose);
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), rank, chunk);
    h5::Handle d(
        H5Dcreate2(g, spec.name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
        H5Dclose);
    h5::checkId(d.get(), "cannot create a time series in", path);
    h5::writeStringAttribute(d.get(), "units", spec.units, path);
    if (spec.columns) h5::writeStringAttribute(d.get(), "columns", spec.columns, path);
    return d;
  }

  void appendRows(hid_t d, hsize_t at, hsize_t m, hsize_t cols, const double* data) {
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t size[2] = {at + m, cols}, start[2] = {at, 0}, count[2] = {m, cols};
    h5::checkOk(H5Dset_extent(d, size), "cannot extend a time series in", path);
    h5::Handle fspace(H5Dget_space(d), H5Sclose);
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    h5::Handle mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
    h5::checkOk(H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, data),
                "cannot write a time series in", path);
  }

  void trimSeries(Series& s, hsize_t keep) {
    for (SeriesColumn& c : s.columns) {
      const hsize_t dims[2] = {keep, c.spec->cols};
      h5::checkOk(H5Dset_extent(c.d.get(), dims), "cannot trim a time series in", path);
    }
    s.count = keep;
  }

  void writePendingBodies() {
    for (auto& [name, s] : series) {
      const hsize_t m = s.columns[0].pending.size();
      if (m == 0) continue;
      for (SeriesColumn& c : s.columns) {
        appendRows(c.d.get(), s.count, m, c.spec->cols, c.pending.data());
        c.pending.clear();
      }
      s.count += m;
    }
  }

  void flushFile(bool sync) {
    h5::checkOk(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush", path);
    if (sync) h5::syncFile(file.get(), path);
  }

  void setFramesComplete(std::int64_t n) {
    h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kFramesComplete, n, path);
  }

  void commit() {
    writePendingBodies();
    flushFile(true);
  }

  void updateXdmf() {
    if (write_xdmf) writeXdmf(path, frames);
  }

  void closeFile() {
    if (!file) return;
    writePendingBodies();
    series.clear();
    if (!failed) h5::writeScalar<std::int64_t>(snapshots.get(), fmt::kWriting, 0, path);
    snapshots.reset();
    bodies.reset();
    probes.reset();
    H5Fflush(file.get(), H5F_SCOPE_GLOBAL);
    const bool ok = file.reset();
    if (!ok) h5::fail("cannot close", path);
  }
};

ResultWriter::ResultWriter(const std::filesystem::path& path, const nlohmann::json& scene,
                           const std::map<std::string, int>& kinds)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  Hdf5Lock lock;
  impl_->create(scene, kinds);
  impl_->commit();
  impl_->updateXdmf();
}

namespace {

// Opens `path` for a resumed run: checks frames [0, next_frame), lowers the commit marker to
// next_frame, then unlinks later frames, later body samples and any diagnosis.
std::unique_ptr<ResultWriter::Impl> openForResume(const std::filesystem::path& path, int next_frame,
                                                  Real last_time) {
  auto impl = std::make_unique<ResultWriter::Impl>();
  impl->path = path;
  impl->file = h5::openFile(path, true);
  const hid_t file = impl->file.get();
  const auto version = h5::readScalar<std::int32_t>(file, "format_version", path);
  if (version != fmt::kFormatVersion)
    throw std::runtime_error("result file '" + path.string() + "' has format_version " +
                             std::to_string(version) + ", expected " +
                             std::to_string(fmt::kFormatVersion));
  impl->snapshots = h5::openGroup(file, "snapshots", path);
  impl->bodies = h5::openGroup(file, "bodies", path);
  // Files written before probes existed have no /probes: add it (the one root-group change a
  // resume makes, before any frame of this generation is written).
  impl->probes = h5::exists(file, "probes") ? h5::openGroup(file, "probes", path)
                                            : h5::createGroup(file, "probes", path);
  // A file its writer did not close (killed, or a write failed) is rebuilt by the caller: a
  // kill during a flush can leave /snapshots' link index inconsistent across blocks whose
  // checksums each hold, and HDF5 then fails (or crashed) on the next link it inserts or
  // lists. Looking up the kept frames by name does not find that (1 in ~1000 SIGKILL trials).
  if (!h5::hasAttribute(impl->snapshots.get(), fmt::kWriting) ||
      h5::readScalar<std::int64_t>(impl->snapshots.get(), fmt::kWriting, path) != 0)
    throw std::runtime_error("its last writer did not close it");
  const std::int64_t complete = fmt::framesComplete(impl->snapshots.get(), path);
  if (complete < next_frame)
    throw std::runtime_error(
        "result file '" + path.string() + "' holds " + std::to_string(complete) +
        " complete frames; cannot resume at frame " + std::to_string(next_frame));
  for (int i = 0; i < next_frame; ++i) {
    // Metadata of every kept frame must be readable; raw data is never rewritten once flushed.
    FrameArrays a = fmt::readFrameIn(file, i, {"kind"}, path);
    h5::Handle g = h5::openGroup(impl->snapshots.get(), fmt::frameName(i), path);
    const size_t n = a.kind.size();
    for (const char* name : {"position", "velocity"}) {
      h5::Handle d(h5::checkId(H5Dopen2(g.get(), name, H5P_DEFAULT), "cannot open frame in", path),
                   H5Dclose);
      if (h5::datasetShape(d.get(), path) != std::vector<hsize_t>{n, 2})
        throw std::runtime_error("frame " + std::to_string(i) + " of '" + path.string() +
                                 "' has an inconsistent shape");
    }
    for (const char* name : {"pressure", "density", "id"}) {
      h5::Handle d(h5::checkId(H5Dopen2(g.get(), name, H5P_DEFAULT), "cannot open frame in", path),
                   H5Dclose);
      if (h5::datasetShape(d.get(), path) != std::vector<hsize_t>{n})
        throw std::runtime_error("frame " + std::to_string(i) + " of '" + path.string() +
                                 "' has an inconsistent shape");
    }
    impl->frames.push_back({i, a.info.time, n, h5::exists(g.get(), "stress")});
  }
  if (h5::hasAttribute(impl->snapshots.get(), fmt::kGeneration))
    impl->generation = h5::readScalar<std::int64_t>(impl->snapshots.get(), fmt::kGeneration, path);
  ++impl->generation;
  h5::writeScalar<std::int64_t>(impl->snapshots.get(), fmt::kGeneration, impl->generation, path);
  impl->setFramesComplete(next_frame);
  h5::writeScalar<std::int64_t>(impl->snapshots.get(), fmt::kWriting, 1, path);
  impl->flushFile(true);
  // Later frames go by name (frames are numbered from 0 without gaps), not by iterating
  // /snapshots, whose link index a kill may have torn (see listFramesIn).
  const std::int64_t links = fmt::linkCount(impl->snapshots.get(), path);
  for (std::int64_t i = next_frame; i <= next_frame + links; ++i) {
    const std::string name = fmt::frameName(static_cast<int>(i));
    if (h5::exists(impl->snapshots.get(), name))
      h5::checkOk(H5Ldelete(impl->snapshots.get(), name.c_str(), H5P_DEFAULT),
                  "cannot drop a later frame from", path);
  }
  for (const char* top : {"bodies", "probes"}) {
    const hid_t g = impl->groupOf(top);
    for (const std::string& name : fmt::childNames(g, path)) {
      Series* s = impl->openSeries(top, name);
      const std::vector<double> t = h5::readArray<double>(g, (name + "/time").c_str(), path);
      hsize_t keep = 0;
      while (keep < t.size() && t[keep] <= last_time) ++keep;
      impl->trimSeries(*s, keep);
    }
  }
  if (h5::exists(file, "diagnosis"))
    h5::checkOk(H5Ldelete(file, "diagnosis", H5P_DEFAULT), "cannot drop the diagnosis from", path);
  impl->commit();
  return impl;
}

// Copies what is readable of a damaged file, frames [0, next_frame) and body samples up to
// last_time, into a fresh file that then replaces it (temporary name, fsync, rename).
void rebuild(const std::filesystem::path& path, int next_frame, Real last_time,
             const std::string& damage) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("result file '" + path.string() + "' is damaged (" + damage +
                             ") and cannot be rebuilt: " + why);
  };
  h5::Handle src;
  try {
    src = h5::openFile(path, false);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  std::filesystem::path tmp = path;
  tmp += ".rebuild";
  ResultWriter::Impl dst;
  dst.path = tmp;
  dst.write_xdmf = false;
  try {
    const nlohmann::json scene =
        nlohmann::json::parse(h5::readStringDataset(src.get(), "scene", path));
    const auto kinds = nlohmann::json::parse(h5::readStringAttribute(src.get(), "kinds", path))
                           .get<std::map<std::string, int>>();
    dst.create(scene, kinds);
    // Each frame is read through a fresh handle, with no other handle on the file open (HDF5
    // shares one metadata cache between handles on a file): reading frame after frame through
    // one handle of a torn file once failed to find frame 1 that a fresh handle had just read
    // (1 in 1300 SIGKILL trials).
    src.reset();
    for (int i = 0; i < next_frame; ++i) {
      FrameArrays a;
      {
        h5::Handle one = h5::openFile(path, false);
        a = fmt::readFrameIn(one.get(), i, {}, path);
      }
      FrameData f;
      f.time = a.info.time;
      f.step = a.info.step;
      f.position = a.position;
      f.velocity = a.velocity;
      f.pressure = a.pressure;
      f.density = a.density;
      f.kind = a.kind;
      f.id = a.id;
      f.stress = a.stress;
      dst.writeFrameGroup(f, i);
    }
    dst.setFramesComplete(next_frame);
    src = h5::openFile(path, false);
    for (const char* top : {"bodies", "probes"}) {
      if (!h5::exists(src.get(), top)) continue;
      h5::Handle group = h5::openGroup(src.get(), top, path);
      for (const std::string& name : fmt::childNames(group.get(), path)) {
        std::vector<std::pair<const SeriesSpec*, std::vector<double>>> data;
        try {
          for (const SeriesSpec& spec : kSeriesSpecs)
            if (h5::exists(group.get(), name + "/" + spec.name))
              data.emplace_back(&spec, h5::readArray<double>(
                                           group.get(), (name + "/" + spec.name).c_str(), path));
        } catch (const std::runtime_error&) {
          continue;  // a series the crash damaged: its samples are lost, the frames are not
        }
        if (data.empty() || std::string(data[0].first->name) != "time") continue;
        const std::vector<double>& t = data[0].second;
        size_t keep = 0;
        while (keep < t.size() && t[keep] <= last_time) ++keep;
        for (const auto& [spec, values] : data)
          keep = std::min<size_t>(keep, values.size() / std::max<hsize_t>(1, spec->cols));
        h5::Handle g = h5::createGroup(dst.groupOf(top), name, tmp);
        Series s;
        for (const auto& [spec, values] : data) {
          SeriesColumn c;
          c.spec = spec;
          c.d = dst.createSeries(g.get(), *spec);
          const size_t width = std::max<hsize_t>(1, spec->cols);
          c.pending.assign(values.begin(), values.begin() + keep * width);
          s.columns.push_back(std::move(c));
        }
        dst.series.emplace(std::string(top) + "/" + name, std::move(s));
      }
    }
    dst.commit();
    dst.closeFile();
  } catch (const std::exception& e) {
    dst.series.clear();
    dst.snapshots.reset();
    dst.bodies.reset();
    dst.probes.reset();
    dst.file.reset();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    fail(e.what());
  }
  src.reset();
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot rename the rebuilt file: " + ec.message());
  syncDirectory(path);
}

}  // namespace

std::unique_ptr<ResultWriter> ResultWriter::reopen(const std::filesystem::path& path,
                                                   int next_frame, Real last_time) {
  if (next_frame < 0) throw std::invalid_argument("reopen: next_frame must be >= 0");
  if (!std::filesystem::exists(path))
    throw std::runtime_error("cannot reopen result file '" + path.string() +
                             "': it does not exist");
  Hdf5Lock lock;
  std::unique_ptr<ResultWriter> w(new ResultWriter());
  // Whether the last writer closed the file is read with the file open read-only: opening a
  // killed writer's file for writing and closing it again lets HDF5 truncate it to the end
  // its superblock records, which lost a committed frame in 1 of 600 SIGKILL trials.
  std::string unclean;
  try {
    h5::Handle f = h5::openFile(path, false);
    h5::Handle snapshots = h5::openGroup(f.get(), "snapshots", path);
    if (!h5::hasAttribute(snapshots.get(), fmt::kWriting) ||
        h5::readScalar<std::int64_t>(snapshots.get(), fmt::kWriting, path) != 0)
      unclean = "its last writer did not close it";
  } catch (const std::exception& e) {
    unclean = e.what();
  }
  if (!unclean.empty()) rebuild(path, next_frame, last_time, unclean);
  try {
    w->impl_ = openForResume(path, next_frame, last_time);
  } catch (const std::exception& e) {
    // The failed attempt's handles are closed by now (its Impl died in the unwinding).
    rebuild(path, next_frame, last_time, e.what());
    w->impl_ = openForResume(path, next_frame, last_time);
  }
  w->impl_->updateXdmf();
  return w;
}

ResultWriter::~ResultWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; callers who care call close() themselves.
  }
}

int ResultWriter::writeFrame(const FrameData& frame) {
  Hdf5Lock lock;
  impl_->requireOpen();
  const int index = static_cast<int>(impl_->frames.size());
  try {
    impl_->writeFrameGroup(frame, index);
  } catch (const std::invalid_argument&) {
    throw;  // a frame refused before anything was written
  } catch (...) {
    impl_->failed = true;
    throw;
  }
  try {
    impl_->commit();
    impl_->setFramesComplete(index + 1);
    impl_->flushFile(false);
  } catch (...) {
    impl_->failed = true;
    impl_->frames.pop_back();
    throw;
  }
  impl_->updateXdmf();
  return index;
}

int ResultWriter::frameCount() const {
  Hdf5Lock lock;
  return static_cast<int>(impl_->frames.size());
}

void ResultWriter::appendBodySample(const std::string& body, const BodySample& sample) {
  checkSeriesName("body", body);
  Hdf5Lock lock;
  impl_->requireOpen();
  Series& s = sample.solid ? impl_->seriesFor("bodies", body,
                                              {"time", "force", "tip", "max_von_mises", "energy"})
                           : impl_->seriesFor("bodies", body, {"time", "force"});
  s.column("time").pending.push_back(sample.time);
  auto& f = s.column("force").pending;
  f.insert(f.end(), {sample.force.x(), sample.force.y()});
  if (sample.solid) {
    auto& tip = s.column("tip").pending;
    tip.insert(tip.end(), {sample.tip.x(), sample.tip.y()});
    s.column("max_von_mises").pending.push_back(sample.max_von_mises);
    auto& e = s.column("energy").pending;
    e.insert(e.end(), {sample.kinetic_energy, sample.elastic_energy});
  }
  if (s.columns[0].pending.size() >= kMaxPendingSamples) impl_->writePendingBodies();
}

void ResultWriter::appendProbeSample(const std::string& probe, const ProbeSample& sample) {
  checkSeriesName("probe", probe);
  Hdf5Lock lock;
  impl_->requireOpen();
  const bool section = sample.type == ProbeSample::Type::section;
  Series& s = section ? impl_->seriesFor("probes", probe, {"time", "flow_rate"})
                      : impl_->seriesFor("probes", probe, {"time", "pressure", "velocity"});
  s.column("time").pending.push_back(sample.time);
  if (section) {
    s.column("flow_rate").pending.push_back(sample.flow_rate);
  } else {
    s.column("pressure").pending.push_back(sample.pressure);
    auto& v = s.column("velocity").pending;
    v.insert(v.end(), {sample.velocity.x(), sample.velocity.y()});
  }
  if (s.columns[0].pending.size() >= kMaxPendingSamples) impl_->writePendingBodies();
}

void ResultWriter::writeDiagnosis(const Diagnosis& d) {
  Hdf5Lock lock;
  impl_->requireOpen();
  const std::filesystem::path& path = impl_->path;
  const hid_t file = impl_->file.get();
  if (h5::exists(file, "diagnosis"))
    h5::checkOk(H5Ldelete(file, "diagnosis", H5P_DEFAULT), "cannot replace the diagnosis in", path);
  h5::Handle g = h5::createGroup(file, "diagnosis", path);
  h5::writeStringAttribute(g.get(), "reason", d.reason, path);
  h5::writeStringAttribute(g.get(), "limit", d.limit, path);
  h5::writeStringAttribute(g.get(), "message", d.message, path);
  h5::writeScalar<std::int64_t>(g.get(), "step", d.step, path);
  h5::writeScalar<double>(g.get(), "time", d.time, path);
  h5::writeStringAttribute(g.get(), "json", d.toJson().dump(), path);
  const size_t m = d.particles.size();
  std::vector<std::int64_t> id(m);
  std::vector<std::int32_t> kind(m);
  std::vector<double> position(2 * m), velocity(2 * m), pressure(m), density(m), value(m);
  for (size_t k = 0; k < m; ++k) {
    const OffendingParticle& p = d.particles[k];
    id[k] = p.id;
    kind[k] = p.kind;
    position[2 * k] = p.position.x();
    position[2 * k + 1] = p.position.y();
    velocity[2 * k] = p.velocity.x();
    velocity[2 * k + 1] = p.velocity.y();
    pressure[k] = p.pressure;
    density[k] = p.density;
    value[k] = p.value;
  }
  const hid_t gid = g.get();
  h5::writeArray<std::int64_t>(gid, "id", id, 0, "1", path);
  h5::writeArray<std::int32_t>(gid, "kind", kind, 0, "1", path);
  h5::writeArray<double>(gid, "position", position, 2, "m", path);
  h5::writeArray<double>(gid, "velocity", velocity, 2, "m/s", path);
  h5::writeArray<double>(gid, "pressure", pressure, 0, "Pa", path);
  h5::writeArray<double>(gid, "density", density, 0, "kg/m^3", path);
  h5::writeArray<double>(gid, "value", value, 0, valueUnits(d.reason), path);
  g.reset();
  impl_->commit();
}

void ResultWriter::flush() {
  Hdf5Lock lock;
  impl_->requireOpen();
  try {
    impl_->commit();
  } catch (...) {
    impl_->failed = true;
    throw;
  }
}

void ResultWriter::close() {
  if (!impl_) return;
  Hdf5Lock lock;
  impl_->closeFile();
}

}  // namespace mitralsph
