#pragma once
// The XDMF sidecar of a result file: a Temporal collection of Polyvertex grids, one per frame,
// whose DataItems point into the .h5 by its file name only (the pair moves together).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace mitralsph {

struct XdmfFrame {
  int index = 0;
  double time = 0;
  std::uint64_t particles = 0;
  bool stress = false;
};

// Writes `xdmfPathFor(h5)` through a temporary file and a rename, so a reader (ParaView, a
// crash) sees the old or the new sidecar, never half of one.
void writeXdmf(const std::filesystem::path& h5, const std::vector<XdmfFrame>& frames);

}  // namespace mitralsph
