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

// Body samples are buffered and written with the next frame or flush: a solver may sample
// forces every step, and one small HDF5 append per step would cost more than the step's output.
constexpr size_t kMaxPendingSamples = 4096;
constexpr hsize_t kBodyChunk = 1024;

struct BodySeries {
  h5::Handle time, force;
  hsize_t count = 0;
  std::vector<double> pending_time, pending_force;
};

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
  h5::Handle file, snapshots, bodies;
  std::vector<XdmfFrame> frames;
  std::map<std::string, BodySeries> series;
  bool write_xdmf = true;
  std::int64_t generation = 0;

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
    bodies = h5::createGroup(file.get(), "bodies", path);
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

  BodySeries& body(const std::string& name) {
    auto it = series.find(name);
    if (it != series.end()) return it->second;
    BodySeries s;
    if (h5::exists(bodies.get(), name)) {
      h5::Handle g = h5::openGroup(bodies.get(), name, path);
      s.time = h5::Handle(
          h5::checkId(H5Dopen2(g.get(), "time", H5P_DEFAULT), "cannot open body time in", path),
          H5Dclose);
      s.force = h5::Handle(
          h5::checkId(H5Dopen2(g.get(), "force", H5P_DEFAULT), "cannot open body force in", path),
          H5Dclose);
      s.count = h5::datasetShape(s.time.get(), path).at(0);
    } else {
      h5::Handle g = h5::createGroup(bodies.get(), name, path);
      s.time = createSeries(g.get(), "time", 0, "s");
      s.force = createSeries(g.get(), "force", 2, "N/m");
    }
    return series.emplace(name, std::move(s)).first->second;
  }

  h5::Handle createSeries(hid_t g, const char* name, hsize_t cols, const char* units) {
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {0, cols}, maxdims[2] = {H5S_UNLIMITED, cols},
                  chunk[2] = {kBodyChunk, cols};
    h5::Handle space(H5Screate_simple(rank, dims, maxdims), H5Sclose);
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), rank, chunk);
    h5::Handle d(
        H5Dcreate2(g, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
        H5Dclose);
    h5::checkId(d.get(), "cannot create body series in", path);
    h5::writeStringAttribute(d.get(), "units", units, path);
    return d;
  }

  void appendRows(hid_t d, hsize_t at, hsize_t m, hsize_t cols, const double* data) {
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t size[2] = {at + m, cols}, start[2] = {at, 0}, count[2] = {m, cols};
    h5::checkOk(H5Dset_extent(d, size), "cannot extend body series in", path);
    h5::Handle fspace(H5Dget_space(d), H5Sclose);
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    h5::Handle mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
    h5::checkOk(H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, data),
                "cannot write body series in", path);
  }

  void writePendingBodies() {
    for (auto& [name, s] : series) {
      const hsize_t m = s.pending_time.size();
      if (m == 0) continue;
      appendRows(s.time.get(), s.count, m, 0, s.pending_time.data());
      appendRows(s.force.get(), s.count, m, 2, s.pending_force.data());
      s.count += m;
      s.pending_time.clear();
      s.pending_force.clear();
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
    snapshots.reset();
    bodies.reset();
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
  impl->flushFile(true);
  for (const std::string& name : fmt::childNames(impl->snapshots.get(), path)) {
    const auto index = fmt::parseFrameName(name);
    if (!index || *index >= next_frame)
      h5::checkOk(H5Ldelete(impl->snapshots.get(), name.c_str(), H5P_DEFAULT),
                  "cannot drop a later frame from", path);
  }
  for (const std::string& name : fmt::childNames(impl->bodies.get(), path)) {
    BodySeries& s = impl->body(name);
    const std::vector<double> t =
        h5::readArray<double>(impl->bodies.get(), (name + "/time").c_str(), path);
    hsize_t keep = 0;
    while (keep < t.size() && t[keep] <= last_time) ++keep;
    const hsize_t tdims[1] = {keep}, fdims[2] = {keep, 2};
    h5::checkOk(H5Dset_extent(s.time.get(), tdims), "cannot trim body series in", path);
    h5::checkOk(H5Dset_extent(s.force.get(), fdims), "cannot trim body series in", path);
    s.count = keep;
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
    for (int i = 0; i < next_frame; ++i) {
      FrameArrays a = fmt::readFrameIn(src.get(), i, {}, path);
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
    if (h5::exists(src.get(), "bodies")) {
      h5::Handle bodies = h5::openGroup(src.get(), "bodies", path);
      for (const std::string& name : fmt::childNames(bodies.get(), path)) {
        std::vector<double> t, force;
        try {
          t = h5::readArray<double>(bodies.get(), (name + "/time").c_str(), path);
          force = h5::readArray<double>(bodies.get(), (name + "/force").c_str(), path);
        } catch (const std::runtime_error&) {
          continue;  // a series the crash damaged: its samples are lost, the frames are not
        }
        BodySeries& s = dst.body(name);
        for (size_t k = 0; k < t.size() && 2 * k + 1 < force.size() && t[k] <= last_time; ++k) {
          s.pending_time.push_back(t[k]);
          s.pending_force.push_back(force[2 * k]);
          s.pending_force.push_back(force[2 * k + 1]);
        }
      }
    }
    dst.commit();
    dst.closeFile();
  } catch (const std::exception& e) {
    dst.series.clear();
    dst.snapshots.reset();
    dst.bodies.reset();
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
  impl_->writeFrameGroup(frame, index);
  try {
    impl_->commit();
    impl_->setFramesComplete(index + 1);
    impl_->flushFile(false);
  } catch (...) {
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
  if (body.empty() || body.find('/') != std::string::npos || body == "." || body == "..")
    throw std::invalid_argument("invalid body name '" + body + "' for the result file");
  Hdf5Lock lock;
  impl_->requireOpen();
  BodySeries& s = impl_->body(body);
  s.pending_time.push_back(sample.time);
  s.pending_force.push_back(sample.force.x());
  s.pending_force.push_back(sample.force.y());
  if (s.pending_time.size() >= kMaxPendingSamples) impl_->writePendingBodies();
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
  impl_->commit();
}

void ResultWriter::close() {
  if (!impl_) return;
  Hdf5Lock lock;
  impl_->closeFile();
}

}  // namespace mitralsph
