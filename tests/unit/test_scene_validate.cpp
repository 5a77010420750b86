// Scene validation: every rule reports its JSON pointer and rule name (table-driven), and
// scenes on the right side of each rule pass.
#include <gtest/gtest.h>

#include <sstream>

#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {
namespace {

using nlohmann::json;

// A scene with the default leaflet replaced by one body given as JSON text.
std::string withBody(const std::string& body) {
  return R"({"bodies": [)" + body + "]}";
}

const char* const kLeafletShape =
    R"("shape": {"type": "rectangle", "min": [0.01, 0.0], "max": [0.0105, 0.019]})";

std::string leaflet(const std::string& extra) {
  return withBody(std::string(R"({"name": "leaflet", "kind": "elastic", )") + kLeafletShape +
                  (extra.empty() ? "" : ", " + extra) + "}");
}

std::string wallBody(const std::string& shape, const std::string& extra = "") {
  return withBody(R"({"name": "post", "kind": "wall", "shape": )" + shape +
                  (extra.empty() ? "" : ", " + extra) + "}");
}

std::string listProblems(const std::vector<SceneProblem>& problems) {
  std::ostringstream out;
  for (const auto& p : problems) out << "\n  " << p.pointer << " [" << p.rule << "] " << p.message;
  return out.str();
}

struct RuleCase {
  std::string name;
  std::string patch;
  std::string pointer;
  std::string rule;
};

void PrintTo(const RuleCase& c, std::ostream* os) {
  *os << c.name;
}

class SceneRule : public ::testing::TestWithParam<RuleCase> {};

TEST_P(SceneRule, ReportsItsPointerAndRule) {
  const RuleCase& c = GetParam();
  const auto problems = validateScene(fillScene(json::parse(c.patch)));
  bool found = false;
  for (const auto& p : problems) {
    if (p.pointer == c.pointer && p.rule == c.rule) {
      found = true;
      EXPECT_FALSE(p.message.empty());
    }
  }
  EXPECT_TRUE(found) << "patch " << c.patch << "\nexpected " << c.pointer << " [" << c.rule
                     << "], got:" << listProblems(problems);
}

// clang-format off
const RuleCase kRuleCases[] = {
  {"root_not_object", R"([1])", "", "type"},
  {"unknown_top_level", R"({"colour": 1})", "/colour", "additionalProperties"},
  {"unknown_key_escaped", R"({"a/b~c": 1})", "/a~1b~0c", "additionalProperties"},
  {"unknown_in_fluid", R"({"fluid": {"temperature": 310}})", "/fluid/temperature", "additionalProperties"},
  {"fluid_not_object", R"({"fluid": 3})", "/fluid", "type"},
  {"density_wrong_type", R"({"fluid": {"density": "heavy"}})", "/fluid/density", "type"},
  {"density_bool", R"({"fluid": {"density": true}})", "/fluid/density", "type"},
  {"density_negative", R"({"fluid": {"density": -1}})", "/fluid/density", "exclusiveMinimum"},
  {"density_zero", R"({"fluid": {"density": 0}})", "/fluid/density", "exclusiveMinimum"},
  {"density_removed", R"({"fluid": {"density": null}})", "/fluid/density", "required"},
  {"viscosity_zero", R"({"fluid": {"viscosity": 0}})", "/fluid/viscosity", "exclusiveMinimum"},
  {"body_force_not_vector", R"({"body_force": {"amplitude": 9.81}})", "/body_force/amplitude", "type"},
  {"body_force_short_vector", R"({"body_force": {"amplitude": [1]}})", "/body_force/amplitude", "type"},
  {"body_force_mean_type", R"({"body_force": {"mean": "x"}})", "/body_force/mean", "type"},
  {"body_force_waveform", R"({"body_force": {"waveform": "square"}})", "/body_force/waveform", "enum"},
  {"body_force_period", R"({"body_force": {"period": 0}})", "/body_force/period", "exclusiveMinimum"},
  {"body_force_unknown", R"({"body_force": {"phase": 0}})", "/body_force/phase", "additionalProperties"},
  {"body_force_amplitude_removed", R"({"body_force": {"amplitude": null}})", "/body_force/amplitude", "required"},
  {"domain_removed", R"({"domain": null})", "/domain", "required"},
  {"domain_unknown", R"({"domain": {"width": 1}})", "/domain/width", "additionalProperties"},
  {"length_negative", R"({"domain": {"length": -0.1}})", "/domain/length", "exclusiveMinimum"},
  {"height_type", R"({"domain": {"height": "2 cm"}})", "/domain/height", "type"},
  {"side_removed", R"({"domain": {"top": null}})", "/domain/top", "required"},
  {"side_not_object", R"({"domain": {"top": "wall"}})", "/domain/top", "type"},
  {"side_type_enum", R"({"domain": {"left": {"type": "door"}}})", "/domain/left/type", "enum"},
  {"side_type_removed", R"({"domain": {"left": {"type": null}}})", "/domain/left/type", "required"},
  {"inlet_needs_velocity", R"({"domain": {"right": {"type": "inlet"}}})", "/domain/right/velocity", "required"},
  {"inlet_profile", R"({"domain": {"left": {"profile": "plug"}}})", "/domain/left/profile", "enum"},
  {"inlet_velocity_scalar", R"({"domain": {"left": {"velocity": {"amplitude": [0.1, 0]}}}})", "/domain/left/velocity/amplitude", "type"},
  {"inlet_velocity_period", R"({"domain": {"left": {"velocity": {"period": -1}}}})", "/domain/left/velocity/period", "exclusiveMinimum"},
  {"inlet_velocity_not_object", R"({"domain": {"left": {"velocity": 0.1}}})", "/domain/left/velocity", "type"},
  {"outlet_pressure_type", R"({"domain": {"right": {"pressure": "zero"}}})", "/domain/right/pressure", "type"},
  {"sponge_width_zero", R"({"domain": {"left": {"sponge": {"width": 0}}}})", "/domain/left/sponge/width", "exclusiveMinimum"},
  {"sponge_needs_width", R"({"domain": {"left": {"sponge": {"width": null, "rate": 10}}}})", "/domain/left/sponge/width", "required"},
  {"sponge_rate_negative", R"({"domain": {"left": {"sponge": {"rate": -5}}}})", "/domain/left/sponge/rate", "exclusiveMinimum"},
  {"sponge_unknown_key", R"({"domain": {"left": {"sponge": {"depth": 0.01}}}})", "/domain/left/sponge/depth", "additionalProperties"},
  {"sponge_not_object", R"({"domain": {"left": {"sponge": 0.01}}})", "/domain/left/sponge", "type"},
  {"sponge_on_an_outlet", R"({"domain": {"right": {"sponge": {"width": 0.01}}}})", "/domain/right/sponge", "additionalProperties"},
  {"wall_velocity_type", R"({"domain": {"bottom": {"velocity": [1, 0]}}})", "/domain/bottom/velocity", "type"},
  {"wall_with_pressure", R"({"domain": {"bottom": {"pressure": 0}}})", "/domain/bottom/pressure", "additionalProperties"},
  {"symmetry_with_velocity", R"({"domain": {"top": {"velocity": 1}}})", "/domain/top/velocity", "additionalProperties"},
  {"periodic_without_partner", R"({"domain": {"left": {"type": "periodic"}}})", "/domain/left/type", "periodic_pair"},
  {"periodic_bottom_only", R"({"domain": {"bottom": {"type": "periodic"}}})", "/domain/bottom/type", "periodic_pair"},
  {"dx_zero", R"({"resolution": {"dx": 0}})", "/resolution/dx", "exclusiveMinimum"},
  {"dx_removed", R"({"resolution": {"dx": null}})", "/resolution/dx", "required"},
  {"dx_larger_than_channel", R"({"resolution": {"dx": 0.03}})", "/resolution/dx", "too_coarse"},
  {"dx_three_across", R"({"resolution": {"dx": 0.006}, "bodies": []})", "/resolution/dx", "too_coarse"},
  {"dx_short_channel", R"({"domain": {"length": 0.0015}, "bodies": []})", "/resolution/dx", "too_coarse"},
  {"resolution_unknown", R"({"resolution": {"dy": 1e-3}})", "/resolution/dy", "additionalProperties"},
  {"end_zero", R"({"time": {"end": 0}})", "/time/end", "exclusiveMinimum"},
  {"output_interval_negative", R"({"time": {"output_interval": -0.01}})", "/time/output_interval", "exclusiveMinimum"},
  {"cfl_zero", R"({"time": {"cfl": 0}})", "/time/cfl", "exclusiveMinimum"},
  {"cfl_above_one", R"({"time": {"cfl": 1.5}})", "/time/cfl", "maximum"},
  {"time_unknown", R"({"time": {"start": 0}})", "/time/start", "additionalProperties"},
  {"scheme_enum", R"({"method": {"scheme": "dfsph"}})", "/method/scheme", "enum"},
  {"scheme_integer", R"({"method": {"scheme": 4}})", "/method/scheme", "type"},
  {"kernel_enum", R"({"method": {"kernel": "gaussian"}})", "/method/kernel", "enum"},
  {"coupling_passes_zero", R"({"method": {"coupling_passes": 0}})", "/method/coupling_passes", "minimum"},
  {"coupling_passes_many", R"({"method": {"coupling_passes": 5}})", "/method/coupling_passes", "maximum"},
  {"coupling_passes_fraction", R"({"method": {"coupling_passes": 1.5}})", "/method/coupling_passes", "type"},
  {"pressure_solver_enum", R"({"method": {"pressure_solver": "amg"}})", "/method/pressure_solver", "enum"},
  {"xsph_one", R"({"method": {"xsph_epsilon": 1}})", "/method/xsph_epsilon", "exclusiveMaximum"},
  {"xsph_negative", R"({"method": {"xsph_epsilon": -0.1}})", "/method/xsph_epsilon", "minimum"},
  {"method_unknown", R"({"method": {"solver": "cg"}})", "/method/solver", "additionalProperties"},
  {"bodies_not_list", R"({"bodies": {"name": "x"}})", "/bodies", "type"},
  {"body_not_object", R"({"bodies": [3]})", "/bodies/0", "type"},
  {"body_unknown", leaflet(R"("colour": "red")"), "/bodies/0/colour", "additionalProperties"},
  {"body_name_missing", withBody(std::string(R"({"kind": "wall", )") + kLeafletShape + "}"), "/bodies/0/name", "required"},
  {"body_name_empty", withBody(std::string(R"({"name": "", "kind": "wall", )") + kLeafletShape + "}"), "/bodies/0/name", "pattern"},
  {"body_name_slash", withBody(std::string(R"({"name": "a/b", "kind": "wall", )") + kLeafletShape + "}"), "/bodies/0/name", "pattern"},
  {"body_name_dot", withBody(std::string(R"({"name": "..", "kind": "wall", )") + kLeafletShape + "}"), "/bodies/0/name", "pattern"},
  {"body_name_too_long", withBody(R"({"name": ")" + std::string(65, 'a') + R"(", "kind": "wall", )" + kLeafletShape + "}"), "/bodies/0/name", "pattern"},
  {"body_name_type", withBody(std::string(R"({"name": 7, "kind": "wall", )") + kLeafletShape + "}"), "/bodies/0/name", "type"},
  {"body_names_unique", R"({"bodies": [
      {"name": "a", "kind": "wall", "shape": {"type": "circle", "center": [0.05, 0.01], "radius": 0.002}},
      {"name": "a", "kind": "wall", "shape": {"type": "circle", "center": [0.1, 0.01], "radius": 0.002}}]})", "/bodies/1/name", "unique"},
  {"body_kind_enum", withBody(std::string(R"({"name": "b", "kind": "rigid", )") + kLeafletShape + "}"), "/bodies/0/kind", "enum"},
  {"body_kind_missing", withBody(std::string(R"({"name": "b", )") + kLeafletShape + "}"), "/bodies/0/kind", "required"},
  {"body_shape_missing", R"({"bodies": [{"name": "b", "kind": "wall"}]})", "/bodies/0/shape", "required"},
  {"shape_type_enum", wallBody(R"({"type": "ellipse"})"), "/bodies/0/shape/type", "enum"},
  {"shape_not_object", wallBody(R"([0, 1])"), "/bodies/0/shape", "type"},
  {"circle_radius_zero", wallBody(R"({"type": "circle", "center": [0.05, 0.01], "radius": 0})"), "/bodies/0/shape/radius", "exclusiveMinimum"},
  {"circle_radius_missing", wallBody(R"({"type": "circle", "center": [0.05, 0.01]})"), "/bodies/0/shape/radius", "required"},
  {"circle_center_type", wallBody(R"({"type": "circle", "center": [0.05], "radius": 0.002})"), "/bodies/0/shape/center", "type"},
  {"rectangle_min_not_below_max", wallBody(R"({"type": "rectangle", "min": [0.05, 0.01], "max": [0.06, 0.01]})"), "/bodies/0/shape/max", "min_below_max"},
  {"rectangle_unknown", wallBody(R"({"type": "rectangle", "min": [0.05, 0.0], "max": [0.06, 0.01], "radius": 1})"), "/bodies/0/shape/radius", "additionalProperties"},
  {"polygon_two_points", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.06, 0.01]]})"), "/bodies/0/shape/points", "minItems"},
  {"polygon_points_type", wallBody(R"({"type": "polygon", "points": 3})"), "/bodies/0/shape/points", "type"},
  {"polygon_bad_point", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], ["a", 0.01], [0.06, 0.01]]})"), "/bodies/0/shape/points/1", "type"},
  {"polygon_bow_tie", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.06, 0.01], [0.06, 0.0], [0.05, 0.01]]})"), "/bodies/0/shape/points", "self_intersecting"},
  {"polygon_fold_back", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.07, 0.0], [0.06, 0.0], [0.06, 0.01]]})"), "/bodies/0/shape/points", "self_intersecting"},
  {"polygon_collinear", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.06, 0.005], [0.07, 0.01]]})"), "/bodies/0/shape/points", "degenerate"},
  {"polygon_repeated_point", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.06, 0.0], [0.06, 0.0], [0.06, 0.01]]})"), "/bodies/0/shape/points", "degenerate"},
  {"wall_body_clamp", wallBody(R"({"type": "circle", "center": [0.05, 0.01], "radius": 0.002})", R"("clamp": {"type": "circle", "center": [0.05, 0.01], "radius": 0.001})"), "/bodies/0/clamp", "elastic_only"},
  {"wall_body_material", wallBody(R"({"type": "circle", "center": [0.05, 0.01], "radius": 0.002})", R"("material": {"density": 1000})"), "/bodies/0/material", "elastic_only"},
  {"material_not_object", leaflet(R"("material": 1000)"), "/bodies/0/material", "type"},
  {"poisson_above_half", leaflet(R"("material": {"poisson_ratio": 0.6})"), "/bodies/0/material/poisson_ratio", "maximum"},
  {"poisson_minus_one", leaflet(R"("material": {"poisson_ratio": -1})"), "/bodies/0/material/poisson_ratio", "exclusiveMinimum"},
  {"shear_modulus_zero", leaflet(R"("material": {"shear_modulus": 0})"), "/bodies/0/material/shear_modulus", "exclusiveMinimum"},
  {"solid_density_negative", leaflet(R"("material": {"density": -1056})"), "/bodies/0/material/density", "exclusiveMinimum"},
  {"artificial_stress_negative", leaflet(R"("material": {"artificial_stress": -0.1})"), "/bodies/0/material/artificial_stress", "minimum"},
  {"formulation_unknown", leaflet(R"("material": {"formulation": "eulerian"})"), "/bodies/0/material/formulation", "enum"},
  {"material_unknown", leaflet(R"("material": {"youngs_modulus": 3.6e6})"), "/bodies/0/material/youngs_modulus", "additionalProperties"},
  {"material_member_null", leaflet(R"("material": {"density": null})"), "/bodies/0/material/density", "type"},
  {"body_dx_zero", leaflet(R"("dx": 0)"), "/bodies/0/dx", "exclusiveMinimum"},
  {"clamp_bad_shape", leaflet(R"("clamp": {"type": "circle", "radius": 1e-3})"), "/bodies/0/clamp/center", "required"},
  {"body_too_thin", withBody(R"({"name": "leaflet", "kind": "elastic", "shape": {"type": "rectangle", "min": [0.01, 0.0], "max": [0.0102, 0.019]}})"), "/bodies/0/shape", "body_too_thin"},
  {"circle_too_thin", wallBody(R"({"type": "circle", "center": [0.05, 0.01], "radius": 0.0002})"), "/bodies/0/shape", "body_too_thin"},
  {"polygon_too_thin", wallBody(R"({"type": "polygon", "points": [[0.05, 0.005], [0.07, 0.0051], [0.05, 0.0052]]})"), "/bodies/0/shape", "body_too_thin"},
  {"body_outside_domain", wallBody(R"({"type": "rectangle", "min": [0.2, 0.0], "max": [0.21, 0.01]})"), "/bodies/0/shape", "inside_domain"},
  {"circle_past_symmetry", wallBody(R"({"type": "circle", "center": [0.05, 0.019], "radius": 0.002})"), "/bodies/0/shape", "inside_domain"},
  {"wall_body_into_wall_layers", wallBody(R"({"type": "rectangle", "min": [0.05, -0.001], "max": [0.06, 0.01]})"), "/bodies/0/shape", "inside_domain"},
  {"elastic_without_clamp_into_wall", withBody(R"({"name": "l", "kind": "elastic", "shape": {"type": "rectangle", "min": [0.01, -0.001], "max": [0.0105, 0.019]}})"), "/bodies/0/shape", "inside_domain"},
  {"elastic_outside_its_clamp", withBody(R"({"name": "l", "kind": "elastic", "shape": {"type": "rectangle", "min": [0.009, -0.001], "max": [0.0105, 0.019]}, "clamp": {"type": "rectangle", "min": [0.0095, -0.002], "max": [0.011, 0.0005]}})"), "/bodies/0/shape", "inside_domain"},
  // Found by fuzz_scene: a body 1e300 m long, or one whose extent overflows to inf, once
  // reached an int conversion of its grid count that UBSan reports.
  {"elastic_reaching_1e300", withBody(R"({"name": "l", "kind": "elastic", "shape": {"type": "rectangle", "min": [0.0095, -0.001], "max": [1e300, 0.019]}, "clamp": {"type": "rectangle", "min": [0.0095, -0.001], "max": [0.011, 0.0005]}})"), "/bodies/0/shape", "inside_domain"},
  {"elastic_extent_overflows", withBody(R"({"name": "l", "kind": "elastic", "shape": {"type": "rectangle", "min": [-1.7e308, -0.001], "max": [1.7e308, 0.019]}, "clamp": {"type": "rectangle", "min": [0.0095, -0.001], "max": [0.011, 0.0005]}})"), "/bodies/0/shape", "inside_domain"},
  {"clamp_beyond_wall_layers", leaflet(R"("clamp": {"type": "rectangle", "min": [0.0095, -0.003], "max": [0.011, 0.0005]})"), "/bodies/0/clamp", "inside_domain"},
  {"clamp_past_symmetry", leaflet(R"("clamp": {"type": "rectangle", "min": [0.0095, 0.018], "max": [0.011, 0.021]})"), "/bodies/0/clamp", "inside_domain"},
  {"clamp_misses_body", leaflet(R"("clamp": {"type": "rectangle", "min": [0.05, 0.0], "max": [0.06, 0.001]})"), "/bodies/0/clamp", "clamp_misses_body"},
  {"solid_only_without_elastic", R"({"fluid": null, "bodies": [], "domain": {"left": {"type": "wall"}, "right": {"type": "wall"}}})", "/fluid", "needs_elastic_body"},
  {"solid_only_with_inlet", R"({"fluid": null})", "/domain/left/type", "needs_fluid"},
  {"solid_only_with_outlet", R"({"fluid": null})", "/domain/right/type", "needs_fluid"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(EveryRule, SceneRule, ::testing::ValuesIn(kRuleCases),
                         [](const auto& info) { return info.param.name; });

// Scenes on the allowed side of each boundary: no problems at all.
class SceneValid : public ::testing::TestWithParam<std::pair<const char*, std::string>> {};

TEST_P(SceneValid, HasNoProblems) {
  const auto problems = validateScene(fillScene(json::parse(GetParam().second)));
  EXPECT_TRUE(problems.empty()) << GetParam().second << listProblems(problems);
}

// clang-format off
INSTANTIATE_TEST_SUITE_P(Boundaries, SceneValid, ::testing::Values(
  std::pair{"defaults", std::string("{}")},
  std::pair{"cfl_one", std::string(R"({"time": {"cfl": 1}})")},
  std::pair{"xsph_zero", std::string(R"({"method": {"xsph_epsilon": 0, "kernel": "wendland_c2"}})")},
  std::pair{"poisson_half_and_compressible", leaflet(R"("material": {"poisson_ratio": 0.3975, "artificial_stress": 0})")},
  std::pair{"fine_leaflet", leaflet(R"("dx": 1.25e-4, "clamp": {"type": "rectangle", "min": [0.0095, -0.002], "max": [0.011, 0.0005]})")},
  std::pair{"thin_leaflet_with_fine_dx", withBody(R"({"name": "leaflet", "kind": "elastic", "dx": 5e-5, "shape": {"type": "rectangle", "min": [0.01, 0.0], "max": [0.0102, 0.019]}})")},
  std::pair{"four_across", std::string(R"({"resolution": {"dx": 0.005}, "bodies": []})")},
  std::pair{"wall_body_touching_the_wall", wallBody(R"({"type": "rectangle", "min": [0.05, 0.0], "max": [0.06, 0.01]})")},
  std::pair{"polygon_clockwise", wallBody(R"({"type": "polygon", "points": [[0.05, 0.0], [0.05, 0.01], [0.06, 0.01], [0.07, 0.0]]})")},
  std::pair{"periodic_pairs", std::string(R"({"bodies": [], "domain": {"left": {"type": "periodic"}, "right": {"type": "periodic"}, "bottom": {"type": "periodic"}, "top": {"type": "periodic"}}})")},
  std::pair{"inlet_without_sponge", std::string(R"({"domain": {"left": {"sponge": null}}})")},
  std::pair{"inlet_sponge_width_only", std::string(R"({"domain": {"left": {"sponge": {"width": 0.005, "rate": null}}}})")},
  std::pair{"moving_wall_and_parabolic_inlet", std::string(R"({"domain": {"top": {"type": "wall", "velocity": 0.01}, "left": {"profile": "parabolic"}}})")},
  std::pair{"ramp_gravity", std::string(R"({"body_force": {"amplitude": [0, -9.81], "waveform": "ramp", "period": 0.1}})")},
  std::pair{"solid_only_plate", std::string(R"({"fluid": null, "domain": {"left": {"type": "wall"}, "right": {"type": "symmetry"}}})")},
  std::pair{"clamp_inside_a_wall_body", std::string(R"({"fluid": null, "domain": {"left": {"type": "wall"}, "right": {"type": "wall"}}, "bodies": [
      {"name": "base", "kind": "wall", "shape": {"type": "rectangle", "min": [0.0, 0.0], "max": [0.02, 0.005]}},
      {"name": "plate", "kind": "elastic", "shape": {"type": "rectangle", "min": [0.01, 0.005], "max": [0.1, 0.007]},
       "clamp": {"type": "rectangle", "min": [0.01, 0.005], "max": [0.02, 0.007]}}]})")}
), [](const auto& info) { return std::string(info.param.first); });
// clang-format on

TEST(SceneValidate, ListsEveryProblemNotJustTheFirst) {
  const auto problems = validateScene(fillScene(json::parse(R"({
    "fluid": {"density": -1, "viscosity": "water"},
    "time": {"end": 0, "cfl": 3},
    "method": {"kernel": "gauss"},
    "bodies": [{"name": "x y", "kind": "elastic", "shape": {"type": "circle", "center": [1, 1], "radius": -1}}]
  })")));
  EXPECT_EQ(problems.size(), 7u) << listProblems(problems);
}

TEST(SceneValidate, MessagesNameTheValue) {
  const auto problems = validateScene(fillScene(json::parse(R"({"time": {"cfl": 1.5}})")));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("1.5"), std::string::npos) << problems[0].message;
}

}  // namespace
}  // namespace mitralsph
