#pragma once
// Every evolving variable of a World, to and from a checkpoint. Derived state (images, cells,
// neighbour list, density) is rebuilt by the next step in its fixed order, so a resumed run
// repeats the uninterrupted one exactly at the same thread count.
#include "mitralsph/io/checkpoint_file.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

CheckpointData snapshotWorld(const World& w);
void restoreWorld(World& w, const CheckpointData& cp);

}  // namespace mitralsph
