#pragma once
// Scene JSON: defaults (the paper's Table I case), RFC 7386 merge patch, validation that
// lists every problem with its JSON pointer, and conversion to the Scene structs.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

struct SceneProblem {
  std::string pointer;  // RFC 6901 JSON pointer to the offending field, "" for the root
  std::string rule;     // short machine-readable rule name, e.g. "type", "minimum", "inside_domain"
  std::string message;  // a sentence a person can act on, naming the value
  nlohmann::json toJson() const;
};

class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<SceneProblem> problems);
  const std::vector<SceneProblem>& problems() const { return problems_; }

 private:
  std::vector<SceneProblem> problems_;
};

// The default scene: the paper's test case (Table I, as read in validation.md).
const nlohmann::json& defaultSceneJson();

// RFC 7386: objects merge recursively, null removes a member, anything else replaces.
nlohmann::json mergePatch(nlohmann::json target, const nlohmann::json& patch);

// Merges the patch on the defaults (mergePatch) and fills in what a submitted scene may leave
// out: a side whose "type" the patch changed keeps only the members the patch gave it (the
// default side's members belong to another type); omitted optional members (a side's
// velocity/profile/pressure, a waveform's mean/waveform/period, an elastic body's material
// members, an absent body_force or bodies list) get their defaults. No validation: the result
// may be invalid and is what validateScene() checks. Scene::source is this document.
nlohmann::json fillScene(const nlohmann::json& patch);

// Checks a filled-in scene (defaults merged) against the schema rules and physics.
// Returns every problem found; empty means valid.
std::vector<SceneProblem> validateScene(const nlohmann::json& filled);

// Converts a valid filled-in scene to structs. Precondition: validateScene() is empty.
Scene sceneFromJson(const nlohmann::json& filled);

// The whole path: fillScene(patch), validate, convert. Throws SceneError listing every problem.
Scene loadScene(const nlohmann::json& patch);

}  // namespace mitralsph
