// The result file: layout round trip, readers beside a writer, resume, errors, and survival of
// a writer killed (SIGKILL) at random moments.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "mitralsph/io/hdf5_lock.hpp"
#include "mitralsph/io/result_series.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/particles/particle_kind.hpp"
#include "unit/scratch_dir.hpp"

namespace mitralsph {
namespace {

namespace fs = std::filesystem;

using testing::ScratchDir;

std::map<std::string, int> allKinds() {
  std::map<std::string, int> kinds;
  for (int k = 0; k < kKindCount; ++k) kinds[std::string(kindName(static_cast<Kind>(k)))] = k;
  return kinds;
}

// A frame whose every value is a known function of (frame, particle), so a reader can check
// what it got without keeping what was written.
struct OwnedFrame {
  std::vector<Real> position, velocity, pressure, density, stress;
  std::vector<std::int32_t> kind;
  std::vector<std::int64_t> id;
  Real time = 0;
  long step = 0;

  FrameData view() const {
    FrameData f;
    f.time = time;
    f.step = step;
    f.position = position;
    f.velocity = velocity;
    f.pressure = pressure;
    f.density = density;
    f.kind = kind;
    f.id = id;
    f.stress = stress;
    return f;
  }
};

Real frameTime(int k) {
  return 0.01 * k;
}

OwnedFrame makeFrame(int n, int k, bool stress) {
  OwnedFrame f;
  f.time = frameTime(k);
  f.step = 10L * k;
  for (int i = 0; i < n; ++i) {
    f.position.push_back(1e-3 * i + 1e-7 * k);
    f.position.push_back(-1e-3 * i + 2e-7 * k);
    f.velocity.push_back(0.5 + k);
    f.velocity.push_back(-0.25 * i);
    f.pressure.push_back(100.0 * k + i);
    f.density.push_back(1000.0 + 1e-3 * (i + k));
    f.kind.push_back(static_cast<std::int32_t>((i + k) % kKindCount));
    f.id.push_back(1000000L * k + i);
    if (stress)
      for (int c = 0; c < 4; ++c) f.stress.push_back(c + 10.0 * i + 0.5 * k);
  }
  return f;
}

void expectFrameEquals(const FrameArrays& got, const OwnedFrame& want) {
  EXPECT_EQ(got.info.time, want.time);
  EXPECT_EQ(got.info.step, want.step);
  EXPECT_EQ(got.position, want.position);
  EXPECT_EQ(got.velocity, want.velocity);
  EXPECT_EQ(got.pressure, want.pressure);
  EXPECT_EQ(got.density, want.density);
  EXPECT_EQ(got.kind, want.kind);
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.stress, want.stress);
}

nlohmann::json sampleScene() {
  return {{"name", "sample"}, {"scheme", "isph"}, {"note", "unicode: \u00b5m, \u03c1"}};
}

Diagnosis sampleDiagnosis() {
  Diagnosis d;
  d.reason = "velocity_blowup";
  d.limit = "|v| <= 10 * U_inlet = 5 m/s";
  d.message = "Particle 7 reached 12 m/s at step 420.";
  d.step = 420;
  d.time = 0.042;
  OffendingParticle p;
  p.id = 7;
  p.kind = 0;
  p.position = Vec2(0.1, 0.2);
  p.velocity = Vec2(12.0, -1.0);
  p.pressure = 5.0e3;
  p.density = 1003.0;
  p.value = 12.04;
  d.particles.push_back(p);
  p.id = 8;
  p.value = 11.0;
  d.particles.push_back(p);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes sample.h5 (+ sample.xmf): into $MITRALSPH_SAMPLE_DIR when set, where
// tests/py/test_hdf5_layout.py checks the layout with h5py.
TEST(ResultWriter, WritesSampleFile) {
  const char* env = std::getenv("MITRALSPH_SAMPLE_DIR");
  const ScratchDir scratch("io_sample");
  const fs::path dir = env != nullptr ? fs::path(env) : scratch.path;
  fs::create_directories(dir);
  const fs::path path = dir / "sample.h5";
  std::vector<OwnedFrame> written;
  {
    ResultWriter w(path, sampleScene(), allKinds());
    for (int k = 0; k < 3; ++k) {
      written.push_back(makeFrame(50 + k, k, k == 1));
      EXPECT_EQ(w.writeFrame(written.back().view()), k);
      for (int s = 0; s < 4; ++s)
        w.appendBodySample("leaflet", {frameTime(k) + 0.0025 * s, Vec2(1.0 * k, -0.5 * s)});
      // An elastic body's series (tip, max_von_mises, energy) and one probe of each type.
      BodySample b;
      b.time = frameTime(k);
      b.solid = true;
      b.tip = Vec2(0.2, 0.1 - 0.001 * k);
      b.max_von_mises = 1e3 * k;
      b.kinetic_energy = 0.5 * k;
      b.elastic_energy = 0.25 * k;
      w.appendBodySample("plate", b);
      ProbeSample point;
      point.time = frameTime(k);
      point.pressure = 100.0 + k;
      point.velocity = Vec2(0.1 * k, -0.01 * k);
      w.appendProbeSample("upstream", point);
      ProbeSample section;
      section.type = ProbeSample::Type::section;
      section.time = frameTime(k);
      section.flow_rate = 2e-3 * k;
      w.appendProbeSample("inlet", section);
    }
    w.writeDiagnosis(sampleDiagnosis());
    EXPECT_EQ(w.frameCount(), 3);
    w.close();
  }
  const auto frames = listFrames(path);
  ASSERT_EQ(frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(frames[k].index, k);
    EXPECT_EQ(frames[k].time, frameTime(k));
    expectFrameEquals(readFrame(path, k), written[k]);
  }
  const FrameArrays light = readFrame(path, 1, {"position", "id"});
  EXPECT_EQ(light.position, written[1].position);
  EXPECT_EQ(light.id, written[1].id);
  EXPECT_TRUE(light.velocity.empty());
  EXPECT_TRUE(light.stress.empty());
  EXPECT_THROW(readFrame(path, 0, {"vorticity"}), std::invalid_argument);

  const fs::path xmf = xdmfPathFor(path);
  EXPECT_EQ(xmf, dir / "sample.xmf");
  const std::string text = slurp(xmf);
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(text.find(">sample.h5:/snapshots/000002/position<"), std::string::npos);
  EXPECT_NE(text.find(">sample.h5:/snapshots/000001/stress<"), std::string::npos);
  EXPECT_EQ(text.find(dir.string()), std::string::npos) << "the sidecar must name the file only";
}

TEST(ResultWriter, DiagnosisJsonHasEveryField) {
  const nlohmann::json j = sampleDiagnosis().toJson();
  EXPECT_EQ(j.at("reason"), "velocity_blowup");
  EXPECT_EQ(j.at("step"), 420);
  EXPECT_DOUBLE_EQ(j.at("time").get<double>(), 0.042);
  ASSERT_EQ(j.at("particles").size(), 2u);
  const auto& p = j.at("particles")[0];
  EXPECT_EQ(p.at("id"), 7);
  EXPECT_EQ(p.at("position"), nlohmann::json::array({0.1, 0.2}));
  EXPECT_EQ(p.at("velocity"), nlohmann::json::array({12.0, -1.0}));
  for (const char* key : {"kind", "pressure", "density", "value"}) EXPECT_TRUE(p.contains(key));
  for (const char* key : {"limit", "message"}) EXPECT_TRUE(j.contains(key));
}

TEST(ResultWriter, MissingFrameThrowsOutOfRange) {
  const ScratchDir scratch("io_missing");
  const fs::path path = scratch / "run.h5";
  ResultWriter w(path, sampleScene(), allKinds());
  w.writeFrame(makeFrame(10, 0, false).view());
  EXPECT_NO_THROW(readFrame(path, 0));
  EXPECT_THROW(readFrame(path, 1), std::out_of_range);
  EXPECT_THROW(readFrame(path, -1), std::out_of_range);
  EXPECT_THROW(listFrames(path.parent_path() / "absent.h5"), std::runtime_error);
}

TEST(ResultWriter, MismatchedFrameSizesAreRefused) {
  const ScratchDir scratch("io_sizes");
  const fs::path path = scratch / "run.h5";
  ResultWriter w(path, sampleScene(), allKinds());
  OwnedFrame f = makeFrame(10, 0, false);
  f.velocity.pop_back();
  EXPECT_THROW(w.writeFrame(f.view()), std::invalid_argument);
  EXPECT_EQ(w.frameCount(), 0);
  EXPECT_EQ(w.writeFrame(makeFrame(10, 0, false).view()), 0);
}

TEST(ResultWriter, UnwritableDirectoryThrowsWithPath) {
  // Tests run as root, whom chmod does not stop: a path below a regular file cannot exist.
  const fs::path path = "/dev/null/run.h5";
  try {
    ResultWriter w(path, sampleScene(), allKinds());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("Not a directory"), std::string::npos) << what;  // HDF5's errno text
  }
}

TEST(ResultWriter, ReaderThreadReadsWhileWriterAppends) {
  const ScratchDir scratch("io_concurrent");
  const fs::path path = scratch / "run.h5";
  constexpr int kFrames = 40, kParticles = 5000;
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, errors{0};
  ResultWriter w(path, sampleScene(), allKinds());
  w.writeFrame(makeFrame(kParticles, 0, false).view());
  std::thread reader([&] {
    while (!done.load()) {
      try {
        const auto frames = listFrames(path);
        if (frames.empty()) continue;
        const int k = frames.back().index;
        const FrameArrays a = readFrame(path, k, {"pressure", "id"});
        const OwnedFrame want = makeFrame(kParticles, k, false);
        if (a.pressure != want.pressure || a.id != want.id) ++errors;
        ++reads;
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
        ++errors;
      }
    }
  });
  for (int k = 1; k < kFrames; ++k) w.writeFrame(makeFrame(kParticles, k, false).view());
  done = true;
  reader.join();
  w.close();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(listFrames(path).size(), static_cast<size_t>(kFrames));
}

// The solid and probe series are trimmed with the frames on resume and then continue.
TEST(ResultWriter, ReopenTrimsSolidAndProbeSeries) {
  const ScratchDir scratch("io_reopen_series");
  const fs::path path = scratch / "run.h5";
  auto solid = [](int k, double scale) {
    BodySample b;
    b.time = frameTime(k);
    b.solid = true;
    b.tip = Vec2(scale * k, 1);
    b.max_von_mises = scale * k;
    b.kinetic_energy = scale;
    b.elastic_energy = -scale;
    return b;
  };
  auto section = [](int k, double q) {
    ProbeSample p;
    p.type = ProbeSample::Type::section;
    p.time = frameTime(k);
    p.flow_rate = q;
    return p;
  };
  {
    ResultWriter w(path, sampleScene(), allKinds());
    for (int k = 0; k < 5; ++k) {
      w.writeFrame(makeFrame(20, k, true).view());
      w.appendBodySample("plate", solid(k, 1));
      w.appendProbeSample("q", section(k, 1));
    }
  }
  {
    auto w = ResultWriter::reopen(path, 3, frameTime(2));
    for (int k = 3; k < 5; ++k) {
      w->writeFrame(makeFrame(30, k, true).view());
      w->appendBodySample("plate", solid(k, 10));
      w->appendProbeSample("q", section(k, 10));
    }
  }
  const auto tip = readResultSeries(path, "bodies/plate/tip");
  const auto vm = readResultSeries(path, "bodies/plate/max_von_mises");
  const auto energy = readResultSeries(path, "bodies/plate/energy");
  const auto q = readResultSeries(path, "probes/q/flow_rate");
  ASSERT_TRUE(tip && vm && energy && q);
  ASSERT_EQ(tip->rows(), 5u);
  EXPECT_EQ(tip->cols(), 2u);
  EXPECT_EQ(energy->cols(), 2u);
  ASSERT_EQ(vm->rows(), 5u);
  ASSERT_EQ(q->rows(), 5u);
  EXPECT_EQ(vm->values, (std::vector<double>{0, 1, 2, 30, 40}));
  EXPECT_EQ(q->values, (std::vector<double>{1, 1, 1, 10, 10}));
  EXPECT_EQ(energy->values[2 * 4], 10);
  EXPECT_EQ(energy->values[2 * 4 + 1], -10);
  EXPECT_EQ(tip->values[2 * 3], 30);
}

TEST(ResultWriter, ReopenDropsLaterFramesAndAppends) {
  const ScratchDir scratch("io_reopen");
  const fs::path path = scratch / "run.h5";
  {
    ResultWriter w(path, sampleScene(), allKinds());
    for (int k = 0; k < 5; ++k) {
      w.writeFrame(makeFrame(20, k, false).view());
      w.appendBodySample("leaflet", {frameTime(k), Vec2(k, 0)});
    }
    w.writeDiagnosis(sampleDiagnosis());
  }
  {
    auto w = ResultWriter::reopen(path, 3, frameTime(2));
    EXPECT_EQ(w->frameCount(), 3);
    EXPECT_EQ(listFrames(path).size(), 3u);
    EXPECT_THROW(readFrame(path, 3), std::out_of_range);
    for (int k = 3; k < 5; ++k) {
      EXPECT_EQ(w->writeFrame(makeFrame(30, k, true).view()), k);
      w->appendBodySample("leaflet", {frameTime(k), Vec2(10.0 * k, 1)});
    }
  }
  const auto frames = listFrames(path);
  ASSERT_EQ(frames.size(), 5u);
  expectFrameEquals(readFrame(path, 1), makeFrame(20, 1, false));
  expectFrameEquals(readFrame(path, 4), makeFrame(30, 4, true));
  const std::string text = slurp(xdmfPathFor(path));
  EXPECT_NE(text.find("/snapshots/000004/stress"), std::string::npos);
  EXPECT_EQ(text.find("/snapshots/000005/"), std::string::npos);
  EXPECT_THROW(ResultWriter::reopen(path, 9, 1.0), std::runtime_error);
}

// Overwrites the object header at `object` with garbage (its checksum then fails), as a kill in
// the middle of a multi-page write leaves it.
void damageHeader(const fs::path& path, const std::string& object) {
  haddr_t addr = HADDR_UNDEF;
  {
    Hdf5Lock lock;
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5O_info_t info;
    ASSERT_GE(H5Oget_info_by_name(f, object.c_str(), &info, H5P_DEFAULT), 0);
    addr = info.addr;
    H5Fclose(f);
  }
  const int fd = ::open(path.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  const std::vector<char> junk(64, '\x5a');
  ASSERT_EQ(::pwrite(fd, junk.data(), junk.size(), static_cast<off_t>(addr)), 64);
  ::close(fd);
}

void damageFrameHeader(const fs::path& path, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "snapshots/%06d", index);
  damageHeader(path, name);
}

TEST(ResultWriter, FramesSurviveATornSnapshotsGroup) {
  const ScratchDir scratch("io_torn");
  const fs::path path = scratch / "run.h5";
  {
    ResultWriter w(path, sampleScene(), allKinds());
    for (int k = 0; k < 12; ++k) w.writeFrame(makeFrame(30, k, k % 3 == 0).view());
    auto again = ResultWriter::reopen(path, 10, frameTime(9));  // frames 10, 11 rewritten
  }
  {
    auto w = ResultWriter::reopen(path, 10, frameTime(9));
    for (int k = 10; k < 12; ++k) w->writeFrame(makeFrame(50, k, false).view());
  }
  damageHeader(path, "snapshots");
  // No repair step: the readers find the frame groups by their own headers.
  const auto frames = listFrames(path);
  ASSERT_EQ(frames.size(), 12u);
  for (int k = 0; k < 10; ++k) expectFrameEquals(readFrame(path, k), makeFrame(30, k, k % 3 == 0));
  for (int k = 10; k < 12; ++k) expectFrameEquals(readFrame(path, k), makeFrame(50, k, false));
  EXPECT_THROW(readFrame(path, 12), std::out_of_range);
  {
    auto w = ResultWriter::reopen(path, 11, frameTime(10));
    EXPECT_EQ(w->frameCount(), 11);
  }
  ASSERT_EQ(listFrames(path).size(), 11u);
  expectFrameEquals(readFrame(path, 10), makeFrame(50, 10, false));
}

TEST(ResultWriter, ReopenRebuildsAFileItCannotRepairInPlace) {
  const ScratchDir scratch("io_rebuild");
  const fs::path path = scratch / "run.h5";
  const auto writeFour = [&] {
    ResultWriter w(path, sampleScene(), allKinds());
    for (int k = 0; k < 4; ++k) {
      w.writeFrame(makeFrame(40, k, k == 2).view());
      w.appendBodySample("leaflet", {frameTime(k), Vec2(k, 2.0 * k)});
    }
  };
  writeFour();
  // A later frame that cannot be unlinked (its header is unreadable) forces the rebuild path.
  damageFrameHeader(path, 3);
  EXPECT_EQ(listFrames(path).size(), 3u) << "a damaged frame is not listed";
  struct stat before {};
  ::stat(path.c_str(), &before);
  {
    auto w = ResultWriter::reopen(path, 3, frameTime(2));
    EXPECT_EQ(w->frameCount(), 3);
    EXPECT_EQ(w->writeFrame(makeFrame(40, 3, false).view()), 3);
  }
  struct stat after {};
  ::stat(path.c_str(), &after);
  EXPECT_NE(before.st_ino, after.st_ino) << "expected a rebuilt file";
  ASSERT_EQ(listFrames(path).size(), 4u);
  for (int k = 0; k < 3; ++k) expectFrameEquals(readFrame(path, k), makeFrame(40, k, k == 2));
  expectFrameEquals(readFrame(path, 3), makeFrame(40, 3, false));
  EXPECT_FALSE(fs::exists(path.string() + ".rebuild"));

  // A damaged frame that the resumed run must keep cannot be recovered: a clear error.
  writeFour();
  damageFrameHeader(path, 1);
  try {
    ResultWriter::reopen(path, 3, frameTime(2));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path.string() + ".rebuild"));
  EXPECT_EQ(listFrames(path).size(), 3u) << "the damaged file is left as it was";
}

// The contract: "a crash or kill while writing loses at most the frame being written".
// A child writes 20k-particle frames in a loop and is SIGKILLed at a random moment; every frame
// it had finished must then be listed and read back bit for bit, and reopen() must continue
// the file after the last complete frame.
// Whether the killed writer left (part of) the group of the frame it was writing, which only the
// frames_complete marker keeps readers from listing.
bool hasFrameGroup(const fs::path& path, int index) {
  Hdf5Lock lock;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  char name[32];
  std::snprintf(name, sizeof name, "snapshots/%06d", index);
  const bool found =
      H5Lexists(f, "snapshots", H5P_DEFAULT) > 0 && H5Lexists(f, name, H5P_DEFAULT) > 0;
  H5Fclose(f);
  return found;
}

// MITRALSPH_SIGKILL_TRIALS=N runs N trials without the time cap (a measurement, not CI).
TEST(ResultWriter, SurvivesSigkillAtRandomMoments) {
  constexpr int kParticles = 20000;
  const char* trials_env = std::getenv("MITRALSPH_SIGKILL_TRIALS");
  const int kTrials = trials_env != nullptr ? std::atoi(trials_env) : 24;
  const auto kBudget = std::chrono::seconds(trials_env != nullptr ? 100000 : 25);
  const ScratchDir scratch("io_sigkill");
  const fs::path dir = scratch.path;
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> delay_us(0, 250000);
  const auto start = std::chrono::steady_clock::now();
  int trials = 0, lost_in_flight = 0, partial_groups = 0, rebuilt = 0, max_frames = 0;
  for (; trials < kTrials; ++trials) {
    if (std::chrono::steady_clock::now() - start > kBudget) break;
    const fs::path path = dir / ("run_" + std::to_string(trials) + ".h5");
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      try {
        ResultWriter w(path, sampleScene(), allKinds());
        const char ready = 'R';
        if (::write(fds[1], &ready, 1) != 1) ::_exit(2);
        for (int k = 0;; ++k) {
          w.appendBodySample("leaflet", {frameTime(k), Vec2(k, -k)});
          w.writeFrame(makeFrame(kParticles, k, k % 2 == 0).view());
          if (::write(fds[1], &k, sizeof k) != sizeof k) ::_exit(2);
        }
      } catch (...) {
        ::_exit(3);
      }
    }
    ::close(fds[1]);
    char ready = 0;
    ASSERT_EQ(::read(fds[0], &ready, 1), 1) << "child failed before its first frame";
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exited on its own, status " << status;
    int last_done = -1, k = 0;
    while (::read(fds[0], &k, sizeof k) == sizeof k) last_done = k;
    ::close(fds[0]);

    // Read the killed writer's file as any reader would, with no repair.
    std::vector<FrameSummary> frames;
    ASSERT_NO_THROW(frames = listFrames(path)) << "trial " << trials;
    const int complete = static_cast<int>(frames.size());
    ASSERT_GE(complete, last_done + 1) << "a finished frame was lost, trial " << trials;
    ASSERT_LE(complete, last_done + 2) << "trial " << trials;
    if (complete == last_done + 1) ++lost_in_flight;
    if (hasFrameGroup(path, complete)) ++partial_groups;
    max_frames = std::max(max_frames, complete);
    for (int i = 0; i < complete; ++i) {
      ASSERT_EQ(frames[i].index, i);
      expectFrameEquals(readFrame(path, i), makeFrame(kParticles, i, i % 2 == 0));
    }

    struct stat before {};
    ::stat(path.c_str(), &before);
    const Real last_time = complete > 0 ? frameTime(complete - 1) : -1.0;
    {
      auto w = ResultWriter::reopen(path, complete, last_time);
      ASSERT_EQ(w->frameCount(), complete);
      EXPECT_EQ(w->writeFrame(makeFrame(100, complete, false).view()), complete);
    }
    struct stat after {};
    ::stat(path.c_str(), &after);
    if (after.st_ino != before.st_ino) ++rebuilt;
    ASSERT_EQ(listFrames(path).size(), static_cast<size_t>(complete + 1));
    expectFrameEquals(readFrame(path, complete), makeFrame(100, complete, false));
    if (complete > 0)
      expectFrameEquals(readFrame(path, complete - 1),
                        makeFrame(kParticles, complete - 1, (complete - 1) % 2 == 0));
    fs::remove(path);
    fs::remove(xdmfPathFor(path));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[sigkill] %d trials in %.1f s: finished frames lost 0; kills that caught a frame in "
      "flight %d (its group already linked, hidden by frames_complete: %d); files rebuilt by "
      "reopen %d; up to %d frames per file\n",
      trials, seconds, lost_in_flight, partial_groups, rebuilt, max_frames);
  EXPECT_GE(trials, 20);
}

}  // namespace
}  // namespace mitralsph
