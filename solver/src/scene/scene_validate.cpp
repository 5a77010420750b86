// validateScene: every problem of a filled-in scene, each with its JSON pointer and rule.
// The rules mirror api/scene.schema.json, plus what a schema cannot say (periodic pairs,
// resolution against the channel, bodies inside the domain).
#include <cmath>

#include "scene_detail.hpp"

namespace mitralsph {
namespace scene_detail {
namespace {

const Range kPositive = Range().above(0.0);

void checkFluid(JsonChecker& check, const json& scene, SceneFacts& facts) {
  const json* fluid = check.member(scene, "", "fluid", Presence::optional);
  facts.has_fluid = fluid != nullptr;
  if (!fluid || !check.object(*fluid, "/fluid", {"density", "viscosity", "initial_velocity"}))
    return;
  check.number(*fluid, "/fluid", "density", Presence::required, kPositive);
  check.number(*fluid, "/fluid", "viscosity", Presence::required, kPositive);
}

// A waveform {amplitude, mean, waveform, period}; amplitude and mean are numbers (scalar)
// or [x, y] (vector).
void checkWaveform(JsonChecker& check, const json& w, const std::string& pointer, bool vector) {
  if (!check.object(w, pointer, {"amplitude", "mean", "waveform", "period"})) return;
  for (const char* key : {"amplitude", "mean"}) {
    const Presence presence = key[0] == 'a' ? Presence::required : Presence::optional;
    if (vector) {
      check.point(w, pointer, key, presence);
    } else {
      check.number(w, pointer, key, presence);
    }
  }
  check.enumeration(w, pointer, "waveform", {"constant", "sine", "ramp"}, Presence::optional);
  check.number(w, pointer, "period", Presence::optional, kPositive);
}

std::optional<std::string> checkSide(JsonChecker& check, const json& domain, const char* name) {
  const std::string pointer = childPointer("/domain", name);
  const json* side = check.member(domain, "/domain", name, Presence::required);
  if (!side) return std::nullopt;
  if (!side->is_object()) {
    check.object(*side, pointer, {});
    return std::nullopt;
  }
  const auto type =
      check.enumeration(*side, pointer, "type", {"wall", "symmetry", "inlet", "outlet", "periodic"},
                        Presence::required);
  if (!type) return std::nullopt;
  if (*type == "wall") {
    check.object(*side, pointer, {"type", "velocity"});
    check.number(*side, pointer, "velocity", Presence::optional);
  } else if (*type == "inlet") {
    check.object(*side, pointer, {"type", "profile", "velocity", "sponge"});
    check.enumeration(*side, pointer, "profile", {"uniform", "parabolic"}, Presence::optional);
    const json* sponge = check.member(*side, pointer, "sponge", Presence::optional);
    if (sponge && !sponge->is_null()) {
      const std::string sp = childPointer(pointer, "sponge");
      if (check.object(*sponge, sp, {"width", "rate"})) {
        check.number(*sponge, sp, "width", Presence::required, kPositive);
        check.number(*sponge, sp, "rate", Presence::optional, kPositive);
      }
    }
    if (const json* w = check.member(*side, pointer, "velocity", Presence::required)) {
      checkWaveform(check, *w, childPointer(pointer, "velocity"), false);
    }
  } else if (*type == "outlet") {
    check.object(*side, pointer, {"type", "pressure"});
    check.number(*side, pointer, "pressure", Presence::optional);
  } else {
    check.object(*side, pointer, {"type"});
  }
  return type;
}

void checkPeriodicPairs(JsonChecker& check, const SceneFacts& facts) {
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t partner = i ^ 1;  // left <-> right, bottom <-> top
    if (facts.side_types[i] != "periodic" || !facts.side_types[partner]) continue;
    if (*facts.side_types[partner] == "periodic") continue;
    check.report(childPointer(childPointer("/domain", kSideNames[i]), "type"), "periodic_pair",
                 std::string(kSideNames[i]) + " is periodic, so " + kSideNames[partner] +
                     " must be periodic too, got \"" + *facts.side_types[partner] + "\"");
  }
}

void checkDomain(JsonChecker& check, const json& scene, SceneFacts& facts) {
  const json* domain = check.member(scene, "", "domain", Presence::required);
  if (!domain ||
      !check.object(*domain, "/domain", {"length", "height", "left", "right", "bottom", "top"})) {
    return;
  }
  facts.length = check.number(*domain, "/domain", "length", Presence::required, kPositive);
  facts.height = check.number(*domain, "/domain", "height", Presence::required, kPositive);
  for (std::size_t i = 0; i < 4; ++i)
    facts.side_types[i] = checkSide(check, *domain, kSideNames[i]);
  checkPeriodicPairs(check, facts);
}

// The lattice must resolve the channel: a kernel needs a few particles across it.
void checkResolution(JsonChecker& check, const json& scene, SceneFacts& facts) {
  const json* res = check.member(scene, "", "resolution", Presence::required);
  if (!res || !check.object(*res, "/resolution", {"dx"})) return;
  facts.dx = check.number(*res, "/resolution", "dx", Presence::required, kPositive);
  if (!facts.dx) return;
  constexpr Real kMinParticlesAcross = 4.0;
  const Real dx = *facts.dx;
  const std::pair<const char*, std::optional<Real>> extents[] = {{"length", facts.length},
                                                                 {"height", facts.height}};
  for (const auto& [name, extent] : extents) {
    if (!extent || *extent / dx >= kMinParticlesAcross * (1.0 - 1e-9)) continue;
    check.report("/resolution/dx", "too_coarse",
                 "dx = " + describe(dx) + " gives " + describe(std::floor(*extent / dx)) +
                     " particles across the channel " + name + " " + describe(*extent) +
                     "; at least 4 are needed (dx <= " +
                     describeApprox(*extent / kMinParticlesAcross) + ")");
  }
}

void checkTime(JsonChecker& check, const json& scene) {
  const json* time = check.member(scene, "", "time", Presence::required);
  if (!time || !check.object(*time, "/time", {"end", "output_interval", "cfl"})) return;
  check.number(*time, "/time", "end", Presence::required, kPositive);
  check.number(*time, "/time", "output_interval", Presence::required, kPositive);
  check.number(*time, "/time", "cfl", Presence::required, Range().above(0.0).atMost(1.0));
}

void checkMethod(JsonChecker& check, const json& scene) {
  const json* method = check.member(scene, "", "method", Presence::required);
  if (!method ||
      !check.object(*method, "/method",
                    {"scheme", "kernel", "xsph_epsilon", "pressure_gradient", "shifting",
                     "density_relaxation", "solid_substeps", "coupling_passes", "sound_speed",
                     "density_diffusion", "damping", "pressure_solver", "no_penetration"}))
    return;
  check.enumeration(*method, "/method", "scheme", {"isph", "wcsph"}, Presence::required);
  check.number(*method, "/method", "sound_speed", Presence::optional, Range().atLeast(0.0));
  check.number(*method, "/method", "density_diffusion", Presence::optional,
               Range().atLeast(0.0).atMost(1.0));
  check.enumeration(*method, "/method", "kernel", {"cubic_spline", "wendland_c2"},
                    Presence::required);
  check.number(*method, "/method", "xsph_epsilon", Presence::required,
               Range().atLeast(0.0).below(1.0));
  check.enumeration(*method, "/method", "pressure_gradient", {"symmetric", "difference"},
                    Presence::required);
  check.number(*method, "/method", "shifting", Presence::required,
               Range().atLeast(0.0).atMost(10.0));
  check.number(*method, "/method", "density_relaxation", Presence::required,
               Range().atLeast(0.0).atMost(1.0));
  check.enumeration(*method, "/method", "solid_substeps", {"auto", "off"}, Presence::required);
  if (const auto passes = check.number(*method, "/method", "coupling_passes", Presence::required,
                                       Range().atLeast(1).atMost(4));
      passes && *passes != std::floor(*passes))
    check.report("/method/coupling_passes", "type",
                 "must be a whole number of passes (1 to 4), got " + std::to_string(*passes));
  check.number(*method, "/method", "damping", Presence::optional, Range().atLeast(0.0));
  check.enumeration(*method, "/method", "pressure_solver", {"multigrid", "ilu"},
                    Presence::optional);
  check.boolean(*method, "/method", "no_penetration", Presence::optional);
}

// Open boundaries create and remove fluid particles; a scene without fluid cannot have them.
void checkSolidOnly(JsonChecker& check, const json& scene, const SceneFacts& facts) {
  if (facts.has_fluid) return;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& type = facts.side_types[i];
    if (type != "inlet" && type != "outlet") continue;
    check.report(childPointer(childPointer("/domain", kSideNames[i]), "type"), "needs_fluid",
                 std::string(kSideNames[i]) + " is an " + *type +
                     " but the scene has no fluid (\"fluid\": null); use wall, symmetry or "
                     "periodic");
  }
  bool elastic = false;
  if (scene.contains("bodies") && scene["bodies"].is_array()) {
    for (const json& body : scene["bodies"]) {
      elastic = elastic || (body.is_object() && body.value("kind", json()) == "elastic");
    }
  }
  if (!elastic) {
    check.report("/fluid", "needs_elastic_body",
                 "a scene without fluid (\"fluid\": null) needs at least one elastic body");
  }
}

}  // namespace
}  // namespace scene_detail

std::vector<SceneProblem> validateScene(const nlohmann::json& filled) {
  using namespace scene_detail;
  std::vector<SceneProblem> problems;
  JsonChecker check(problems);
  if (!check.object(
          filled, "",
          {"fluid", "body_force", "domain", "bodies", "resolution", "time", "method", "probes"})) {
    return problems;
  }
  SceneFacts facts;
  checkFluid(check, filled, facts);
  if (const json* force = check.member(filled, "", "body_force", Presence::optional)) {
    checkWaveform(check, *force, "/body_force", true);
  }
  checkDomain(check, filled, facts);
  checkInitialVelocity(check, filled, facts);
  checkResolution(check, filled, facts);
  checkTime(check, filled);
  checkMethod(check, filled);
  validateBodies(check, filled, facts);
  validateProbes(check, filled);
  checkSolidOnly(check, filled, facts);
  return problems;
}

}  // namespace mitralsph
