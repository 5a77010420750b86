// fluid.initial_velocity: uniform, or the Taylor-Green vortex, which is a solution only on a
// square box with all four sides periodic (its velocity is periodic with the box's side).
#include <cmath>

#include "scene_detail.hpp"

namespace mitralsph::scene_detail {

void checkInitialVelocity(JsonChecker& check, const json& filled, const SceneFacts& facts) {
  if (!filled.contains("fluid") || !filled["fluid"].is_object()) return;
  const std::string pointer = "/fluid/initial_velocity";
  const json* iv = check.member(filled["fluid"], "/fluid", "initial_velocity", Presence::optional);
  if (!iv) return;
  if (!iv->is_object()) {
    check.object(*iv, pointer, {});
    return;
  }
  const auto type =
      check.enumeration(*iv, pointer, "type", {"uniform", "taylor_green"}, Presence::required);
  if (!type) return;
  if (*type == "uniform") {
    check.object(*iv, pointer, {"type", "value"});
    check.point(*iv, pointer, "value", Presence::required);
    return;
  }
  check.object(*iv, pointer, {"type", "amplitude"});
  check.number(*iv, pointer, "amplitude", Presence::required);
  for (std::size_t i = 0; i < 4; ++i) {
    if (!facts.side_types[i] || *facts.side_types[i] == "periodic") continue;
    check.report(childPointer(pointer, "type"), "needs_periodic_box",
                 std::string("taylor_green needs all four sides periodic, but ") + kSideNames[i] +
                     " is \"" + *facts.side_types[i] + "\"");
  }
  if (facts.length && facts.height &&
      std::abs(*facts.length - *facts.height) > 1e-9 * std::max(*facts.length, *facts.height)) {
    check.report(childPointer(pointer, "type"), "needs_square_box",
                 "taylor_green needs a square box, got length " + describe(*facts.length) +
                     " and height " + describe(*facts.height));
  }
}

}  // namespace mitralsph::scene_detail
