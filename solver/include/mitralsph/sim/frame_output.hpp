#pragma once
// World -> result file: one frame of the real particles and each body's force sample.
#include <map>
#include <string>
#include <vector>

#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

std::map<std::string, int> kindCodes();
void writeFrame(ResultWriter& out, const World& w, const std::vector<Vec2>& body_forces);

}  // namespace mitralsph
