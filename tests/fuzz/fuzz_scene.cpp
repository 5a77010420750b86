// Fuzzes the scene parser and validator: any bytes, as JSON, through loadScene (defaults,
// merge patch, validation) and checkRunnable. A SceneError is the expected answer to bad
// input; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto patch = nlohmann::json::parse(data, data + size, nullptr, false);
  if (patch.is_discarded()) return 0;
  try {
    const mitralsph::Scene scene = mitralsph::loadScene(patch);
    mitralsph::checkRunnable(scene);
  } catch (const mitralsph::SceneError&) {
  }
  return 0;
}
