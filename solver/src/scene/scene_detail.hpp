#pragma once
// Pieces shared by the scene's validation and conversion files (private to solver/src/scene).
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "json_checker.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph::scene_detail {

inline constexpr std::array<const char*, 4> kSideNames = {"left", "right", "bottom", "top"};

// What the body checks need to know of the rest of the scene; unset where that part is invalid.
struct SceneFacts {
  bool has_fluid = false;
  std::optional<Real> length, height, dx;
  std::array<std::optional<std::string>, 4> side_types;  // in kSideNames order
};

void validateBodies(JsonChecker& check, const json& filled, const SceneFacts& facts);
void checkInitialVelocity(JsonChecker& check, const json& filled, const SceneFacts& facts);
void validateProbes(JsonChecker& check, const json& filled);
// Checks a shape; returns it when it is usable.
std::optional<Shape> checkShape(JsonChecker& check, const json& v, const std::string& pointer);

// Conversions of valid JSON (validateScene() found nothing) to structs.
Shape shapeFromJson(const json& j);
Waveform waveformFromJson(const json& j);

}  // namespace mitralsph::scene_detail
