#pragma once
// What the result writer, its resume/repair path and the readers share about the file layout
// (api/hdf5-layout.md). Callers hold an Hdf5Lock.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hdf5_util.hpp"
#include "mitralsph/io/result_writer.hpp"

namespace mitralsph::result_format {

inline constexpr int kFormatVersion = 1;
// Attribute of /snapshots: frames with an index below it are complete. It is raised only after
// a frame's data and metadata have been flushed (and fsynced), so a frame at or beyond it may be
// half-written and readers never show it.
inline constexpr const char* kFramesComplete = "frames_complete";
// Attribute of /snapshots and of each frame group: raised by every reopen(), so that a recovery
// scan can tell a frame written after a resume from an unlinked one it replaced.
inline constexpr const char* kGeneration = "generation";
// 1 while a writer has the file open, 0 once it closed it after writes that all succeeded.
inline constexpr const char* kWriting = "writing";

std::string frameName(int index);
std::optional<int> parseFrameName(const std::string& name);
// Names of the links directly under `group`, in name order.
std::vector<std::string> childNames(hid_t group, const std::filesystem::path& path);
// The number of links in a group (from its header; no iteration).
std::int64_t linkCount(hid_t group, const std::filesystem::path& path);
// The frames_complete marker of /snapshots, or "every frame" for a file without one.
std::int64_t framesComplete(hid_t snapshots, const std::filesystem::path& path);

// Recovery when a crash tore /snapshots (its link index or its header): every frame group is
// self-describing (attributes `index`, `generation`, `time`, `step`) and never rewritten once
// flushed, so the frames can be found by scanning the file for object headers ("OHDR", each
// with a checksum). Returns index -> object address, newest generation per index.
std::map<int, haddr_t> scanFrames(hid_t file, const std::filesystem::path& path);
// Opens frame `frame`: through /snapshots, or by scanning when /snapshots is unreadable.
// Throws std::out_of_range when the frame is not complete or not there.
h5::Handle openFrame(hid_t file, int frame, const std::filesystem::path& path);

std::vector<FrameSummary> listFramesIn(hid_t file, const std::filesystem::path& path);
// Throws std::out_of_range when the frame is not complete or not there.
FrameArrays readFrameIn(hid_t file, int frame, const std::vector<std::string>& fields,
                        const std::filesystem::path& path);

}  // namespace mitralsph::result_format
