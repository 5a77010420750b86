// fillScene: a submitted scene (an RFC 7386 merge patch) becomes the full scene as run.
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {
namespace {

using nlohmann::json;

constexpr const char* kSideNames[] = {"left", "right", "bottom", "top"};

void setIfAbsent(json& object, const char* key, const json& value) {
  if (!object.contains(key)) object[key] = value;
}

// A merge patch that changes a side's type would otherwise leave the default side's members
// (an inlet's profile and velocity, say) on a side of another type. Such a side keeps only
// what the patch itself gave it.
void resetRetypedSides(json& filled, const json& patch) {
  if (!patch.contains("domain") || !patch["domain"].is_object()) return;
  if (!filled.contains("domain") || !filled["domain"].is_object()) return;
  const json& defaults = defaultSceneJson()["domain"];
  for (const char* side : kSideNames) {
    const json& given = patch["domain"].value(side, json());
    if (!given.is_object() || !given.contains("type") || !given["type"].is_string()) continue;
    if (given["type"] == defaults[side]["type"]) continue;
    filled["domain"][side] = mergePatch(json::object(), given);
  }
}

void fillWaveform(json& w, bool vector) {
  if (!w.is_object()) return;
  setIfAbsent(w, "mean", vector ? json::array({0.0, 0.0}) : json(0.0));
  setIfAbsent(w, "waveform", "constant");
  setIfAbsent(w, "period", 1.0);
}

void fillSide(json& side) {
  if (!side.is_object() || !side.contains("type") || !side["type"].is_string()) return;
  const std::string type = side["type"];
  if (type == "wall") {
    setIfAbsent(side, "velocity", 0.0);
  } else if (type == "inlet") {
    setIfAbsent(side, "profile", "uniform");
    if (side.contains("velocity")) fillWaveform(side["velocity"], false);
  } else if (type == "outlet") {
    setIfAbsent(side, "pressure", 0.0);
  }
}

// An elastic body's material members default to the paper's leaflet (the default body).
void fillBody(json& body) {
  if (!body.is_object() || body.value("kind", json()) != "elastic") return;
  const json& leaflet = defaultSceneJson()["bodies"][0]["material"];
  if (!body.contains("material")) {
    body["material"] = leaflet;
    return;
  }
  if (!body["material"].is_object()) return;
  for (const auto& [key, value] : leaflet.items())
    setIfAbsent(body["material"], key.c_str(), value);
}

}  // namespace

json fillScene(const json& patch) {
  json filled = mergePatch(defaultSceneJson(), patch);
  if (!filled.is_object()) return filled;
  resetRetypedSides(filled, patch);

  setIfAbsent(filled, "body_force", defaultSceneJson()["body_force"]);
  fillWaveform(filled["body_force"], true);
  if (filled.contains("domain") && filled["domain"].is_object()) {
    for (const char* side : kSideNames) {
      if (filled["domain"].contains(side)) fillSide(filled["domain"][side]);
    }
  }
  setIfAbsent(filled, "bodies", json::array());
  if (filled["bodies"].is_array()) {
    for (json& body : filled["bodies"]) fillBody(body);
  }
  return filled;
}

}  // namespace mitralsph
