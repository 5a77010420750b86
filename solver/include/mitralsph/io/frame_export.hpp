#pragma once
// One frame of a result file as a file of its own, in the same layout (api/hdf5-layout.md):
// /snapshots/NNNNNN with `frames_complete` = NNNNNN + 1, so readFrame(dest, NNNNNN) reads it.
// For a reader in another process while the run still writes the result: an HDF5 file open for
// writing elsewhere is not safely readable without SWMR, a closed, renamed frame file is.
#include <filesystem>

namespace mitralsph {

// The frame file's path for frame `index` in `dir` (DIR/NNNNNN.h5).
std::filesystem::path frameFilePath(const std::filesystem::path& dir, int index);

// Copies frame `index` of `result` (complete, possibly still open for writing in this process)
// to `dest`: written beside it, fsynced, then renamed, so `dest` is complete or absent.
void exportFrame(const std::filesystem::path& result, int index, const std::filesystem::path& dest);

}  // namespace mitralsph
