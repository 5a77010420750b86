// Checkpoint files: exact round trip, atomic replacement, clear errors for missing or corrupt
// files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "mitralsph/io/checkpoint_file.hpp"
#include "unit/scratch_dir.hpp"

namespace mitralsph {
namespace {

namespace fs = std::filesystem;

using testing::ScratchDir;

CheckpointData sample(double scale) {
  CheckpointData d;
  d.meta = {{"time", 0.125 * scale},
            {"step", 4711},
            {"next_id", 1234567890123LL},
            {"format_version", 1},
            {"scheme", "isph"}};
  d.reals["x"] = {0.1 * scale, -0.2, 1e-300, std::numeric_limits<double>::denorm_min()};
  d.reals["ppe_warm_start"] = std::vector<double>(1000, 3.5 * scale);
  d.reals["empty"] = {};
  d.ints["id"] = {0, -1, std::numeric_limits<std::int64_t>::max(), 42};
  d.ints["buffer_state"] = {};
  return d;
}

void expectEqual(const CheckpointData& a, const CheckpointData& b) {
  EXPECT_EQ(a.meta, b.meta);
  EXPECT_EQ(a.reals, b.reals);
  EXPECT_EQ(a.ints, b.ints);
}

TEST(Checkpoint, RoundTripIsExact) {
  const ScratchDir scratch("ckpt_roundtrip");
  const fs::path path = scratch / "ckpt.h5";
  const CheckpointData d = sample(1.0);
  writeCheckpointFile(path, d);
  expectEqual(readCheckpointFile(path), d);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(Checkpoint, RewriteReplacesTheOldFile) {
  const ScratchDir scratch("ckpt_rewrite");
  const fs::path path = scratch / "ckpt.h5";
  writeCheckpointFile(path, sample(1.0));
  // A stray temporary from a crashed write must not get in the way.
  std::ofstream(path.string() + ".tmp") << "half a checkpoint";
  const CheckpointData second = sample(2.0);
  writeCheckpointFile(path, second);
  expectEqual(readCheckpointFile(path), second);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(Checkpoint, MissingFileThrowsWithPath) {
  const ScratchDir scratch("ckpt_missing");
  const fs::path path = scratch / "nope.h5";
  try {
    readCheckpointFile(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, CorruptFileThrowsWithPath) {
  const ScratchDir scratch("ckpt_corrupt");
  const fs::path dir = scratch.path;
  const fs::path garbage = dir / "garbage.h5";
  std::ofstream(garbage) << "this is not an HDF5 file";
  const fs::path truncated = dir / "truncated.h5";
  writeCheckpointFile(truncated, sample(1.0));
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  for (const fs::path& p : {garbage, truncated}) {
    try {
      readCheckpointFile(p);
      FAIL() << "expected std::runtime_error for " << p;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
    }
  }
}

TEST(Checkpoint, UnwritableDirectoryThrowsWithPath) {
  const fs::path path = "/dev/null/ckpt.h5";
  try {
    writeCheckpointFile(path, sample(1.0));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null/ckpt.h5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mitralsph
