// RFC 7386 JSON merge patch.
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {

nlohmann::json mergePatch(nlohmann::json target, const nlohmann::json& patch) {
  if (!patch.is_object()) return patch;
  if (!target.is_object()) target = nlohmann::json::object();
  for (const auto& [key, value] : patch.items()) {
    if (value.is_null()) {
      target.erase(key);
      continue;
    }
    auto it = target.find(key);
    if (it == target.end()) {
      target[key] = mergePatch(nlohmann::json(), value);
    } else {
      *it = mergePatch(std::move(*it), value);
    }
  }
  return target;
}

}  // namespace mitralsph
