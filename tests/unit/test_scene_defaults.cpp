// The default scene (the paper's case), filling a submitted patch, and conversion to structs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {
namespace {

using nlohmann::json;

json readExample(const std::string& name) {
  const auto path = std::filesystem::path(MITRALSPH_SOURCE_DIR) / "api" / "examples" / name;
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  return json::parse(in);
}

TEST(SceneDefaults, ExampleFileIsTheDefaultScene) {
  EXPECT_EQ(readExample("default.json"), defaultSceneJson());
}

TEST(SceneDefaults, DefaultSceneIsValidAndAlreadyFilled) {
  EXPECT_TRUE(validateScene(defaultSceneJson()).empty());
  EXPECT_EQ(fillScene(json::object()), defaultSceneJson());
  // Submitting the full default scene is the same as submitting nothing.
  EXPECT_EQ(fillScene(defaultSceneJson()), defaultSceneJson());
}

TEST(SceneDefaults, EmptyPatchGivesThePapersCase) {
  const Scene s = loadScene(json::object());
  ASSERT_TRUE(s.fluid.has_value());
  EXPECT_DOUBLE_EQ(s.fluid->density, 1056.0);
  EXPECT_DOUBLE_EQ(s.fluid->viscosity, 4e-3);
  EXPECT_DOUBLE_EQ(s.body_force.maxMagnitude(), 0.0);
  EXPECT_DOUBLE_EQ(s.domain.length, 0.19);  // the paper's 0.15 + 4 cm upstream
  EXPECT_DOUBLE_EQ(s.domain.height, 0.02);
  EXPECT_EQ(s.domain.left.type, Side::Type::inlet);
  EXPECT_EQ(s.domain.left.profile, Side::Profile::uniform);
  EXPECT_EQ(s.domain.left.velocity.shape, Waveform::Shape::sine);
  EXPECT_DOUBLE_EQ(s.domain.left.velocity.period, 1.0);
  EXPECT_NEAR(s.domain.left.velocity.scalarAt(0.25), 0.1, 1e-15);
  EXPECT_NEAR(s.domain.left.velocity.scalarAt(0.75), -0.1, 1e-15);
  EXPECT_EQ(s.domain.right.type, Side::Type::outlet);
  EXPECT_DOUBLE_EQ(s.domain.right.pressure, 0.0);
  EXPECT_EQ(s.domain.bottom.type, Side::Type::wall);
  EXPECT_DOUBLE_EQ(s.domain.bottom.wall_velocity, 0.0);
  EXPECT_EQ(s.domain.top.type, Side::Type::symmetry);

  ASSERT_EQ(s.bodies.size(), 1u);
  const Body& leaflet = s.bodies[0];
  EXPECT_EQ(leaflet.name, "leaflet");
  EXPECT_EQ(leaflet.kind, Body::Kind::elastic);
  EXPECT_EQ(leaflet.shape.type, Shape::Type::rectangle);
  EXPECT_DOUBLE_EQ(leaflet.shape.min.x(), 0.05);  // the paper's W1 = 0.01, see scene_defaults
  EXPECT_DOUBLE_EQ(leaflet.shape.max.x(), 0.0505);
  EXPECT_DOUBLE_EQ(leaflet.shape.min.y(), 0.0);
  EXPECT_DOUBLE_EQ(leaflet.shape.max.y(), 0.019);
  ASSERT_TRUE(leaflet.material.has_value());
  EXPECT_DOUBLE_EQ(leaflet.material->density, 1056.0);
  EXPECT_DOUBLE_EQ(leaflet.material->shear_modulus, 1.2e6);
  EXPECT_DOUBLE_EQ(leaflet.material->poisson_ratio, 0.5);
  EXPECT_DOUBLE_EQ(leaflet.material->artificial_stress, 0.3);
  ASSERT_TRUE(leaflet.clamp.has_value());
  EXPECT_DOUBLE_EQ(leaflet.clamp->min.y(), -0.002);
  // Its own spacing: 4 solid particles across the 0.5 mm leaflet (issue 3).
  ASSERT_TRUE(leaflet.dx.has_value());
  EXPECT_DOUBLE_EQ(*leaflet.dx, 1.25e-4);

  EXPECT_DOUBLE_EQ(s.resolution.dx, 5e-4);
  EXPECT_DOUBLE_EQ(s.time.end, 1.0);
  EXPECT_DOUBLE_EQ(s.time.output_interval, 0.01);
  EXPECT_DOUBLE_EQ(s.time.cfl, 0.2);
  EXPECT_EQ(s.method.scheme, Method::Scheme::isph);
  EXPECT_EQ(s.method.kernel, Method::Kernel::cubic_spline);
  EXPECT_DOUBLE_EQ(s.method.xsph_epsilon, 0.5);
  EXPECT_EQ(s.source, defaultSceneJson());
}

// The structs' own member defaults say the same as the default scene.
TEST(SceneDefaults, StructDefaultsAgreeWithTheDefaultScene) {
  const Scene s = loadScene(json::object());
  EXPECT_DOUBLE_EQ(Fluid{}.density, s.fluid->density);
  EXPECT_DOUBLE_EQ(Fluid{}.viscosity, s.fluid->viscosity);
  EXPECT_DOUBLE_EQ(Domain{}.length, s.domain.length);
  EXPECT_DOUBLE_EQ(Domain{}.height, s.domain.height);
  const Material m;
  EXPECT_DOUBLE_EQ(m.density, s.bodies[0].material->density);
  EXPECT_DOUBLE_EQ(m.shear_modulus, s.bodies[0].material->shear_modulus);
  EXPECT_DOUBLE_EQ(m.poisson_ratio, s.bodies[0].material->poisson_ratio);
  EXPECT_DOUBLE_EQ(m.artificial_stress, s.bodies[0].material->artificial_stress);
  EXPECT_DOUBLE_EQ(Resolution{}.dx, s.resolution.dx);
  EXPECT_DOUBLE_EQ(TimeSettings{}.end, s.time.end);
  EXPECT_DOUBLE_EQ(TimeSettings{}.output_interval, s.time.output_interval);
  EXPECT_DOUBLE_EQ(TimeSettings{}.cfl, s.time.cfl);
  EXPECT_DOUBLE_EQ(Method{}.xsph_epsilon, s.method.xsph_epsilon);
}

TEST(SceneDefaults, EmptyBodiesRemovesTheLeaflet) {
  const Scene s = loadScene(json::parse(R"({"bodies": []})"));
  EXPECT_TRUE(s.bodies.empty());
  EXPECT_TRUE(s.fluid.has_value());
  EXPECT_EQ(s.source["bodies"], json::array());
  // The example is the paper's 15 cm channel (the default's 19 cm make room for the leaflet
  // folding upstream), with the inlet and mid-channel flow-rate probes.
  const Scene c = loadScene(readExample("channel-no-leaflet.json"));
  EXPECT_TRUE(c.bodies.empty());
  EXPECT_DOUBLE_EQ(c.domain.length, 0.15);
  ASSERT_EQ(c.probes.size(), 2u);
  EXPECT_EQ(c.probes[1].from, Vec2(0.075, 0.0));
}

TEST(SceneDefaults, PaperGeometryExampleHasTheLeaflet1cmFromTheInlet) {
  // The paper's W1 = 1 cm and W^f = 15 cm; everything else is the default scene's.
  const Scene p = loadScene(readExample("paper-geometry.json"));
  EXPECT_DOUBLE_EQ(p.domain.length, 0.15);
  ASSERT_EQ(p.bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(p.bodies[0].shape.min.x(), 0.01);
  EXPECT_DOUBLE_EQ(p.bodies[0].shape.max.x(), 0.0105);
  EXPECT_DOUBLE_EQ(p.bodies[0].clamp->min.x(), 0.0095);
  EXPECT_EQ(p.probes[0].at, Vec2(0.0, 0.01));
  EXPECT_EQ(p.domain.left.sponge_width, 0.0);
  json d = defaultSceneJson(), g = readExample("paper-geometry.json");
  for (json* j : {&d, &g}) {
    (*j)["domain"].erase("length");
    (*j)["domain"]["left"].erase("sponge");  // the paper's leaflet stands where it would reach
    (*j)["bodies"][0].erase("shape");
    (*j)["bodies"][0].erase("clamp");
    (*j).erase("probes");
  }
  EXPECT_EQ(d, g);
}

TEST(SceneDefaults, NullFluidGivesASolidOnlyScene) {
  const Scene s = loadScene(json::parse(R"({
    "fluid": null,
    "domain": {"left": {"type": "wall"}, "right": {"type": "symmetry"}}
  })"));
  EXPECT_FALSE(s.fluid.has_value());
  EXPECT_FALSE(s.source.contains("fluid"));
  EXPECT_EQ(s.domain.left.type, Side::Type::wall);
  ASSERT_EQ(s.bodies.size(), 1u);
}

TEST(SceneFill, ChangingASidesTypeDropsTheDefaultSidesMembers) {
  const json filled = fillScene(json::parse(R"({"domain": {"left": {"type": "wall"}}})"));
  EXPECT_EQ(filled["domain"]["left"], json::parse(R"({"type": "wall", "velocity": 0.0})"));
  EXPECT_TRUE(validateScene(filled).empty());

  const json inlet = fillScene(
      json::parse(R"({"domain": {"right": {"type": "inlet", "velocity": {"amplitude": -0.05}}}})"));
  EXPECT_EQ(inlet["domain"]["right"], json::parse(R"({"type": "inlet", "profile": "uniform",
      "velocity": {"amplitude": -0.05, "mean": 0.0, "waveform": "constant", "period": 1.0}})"));
}

TEST(SceneFill, KeepingASidesTypeMergesIntoIt) {
  const Scene s =
      loadScene(json::parse(R"({"domain": {"left": {"velocity": {"amplitude": 0.2}}}})"));
  EXPECT_EQ(s.domain.left.type, Side::Type::inlet);
  EXPECT_EQ(s.domain.left.velocity.shape, Waveform::Shape::sine);
  EXPECT_NEAR(s.domain.left.velocity.scalarAt(0.25), 0.2, 1e-15);
}

TEST(SceneFill, NullResetsAnOptionalMemberToItsDefault) {
  const Scene s =
      loadScene(json::parse(R"({"domain": {"left": {"velocity": {"waveform": null}}}})"));
  EXPECT_EQ(s.domain.left.velocity.shape, Waveform::Shape::constant);
  EXPECT_EQ(s.source["domain"]["left"]["velocity"]["waveform"], "constant");
}

TEST(SceneFill, ElasticBodyMaterialDefaultsToTheLeaflet) {
  const Scene s = loadScene(json::parse(R"({"bodies": [
    {"name": "flap", "kind": "elastic",
     "shape": {"type": "rectangle", "min": [0.05, 0.0], "max": [0.052, 0.01]},
     "material": {"shear_modulus": 5e5}},
    {"name": "plate", "kind": "elastic",
     "shape": {"type": "rectangle", "min": [0.08, 0.0], "max": [0.082, 0.01]}},
    {"name": "post", "kind": "wall", "shape": {"type": "circle", "center": [0.1, 0.01], "radius": 0.002}}
  ]})"));
  ASSERT_EQ(s.bodies.size(), 3u);
  EXPECT_DOUBLE_EQ(s.bodies[0].material->shear_modulus, 5e5);
  EXPECT_DOUBLE_EQ(s.bodies[0].material->density, 1056.0);
  EXPECT_DOUBLE_EQ(s.bodies[0].material->poisson_ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.bodies[1].material->artificial_stress, 0.3);
  EXPECT_EQ(s.source["bodies"][1]["material"], defaultSceneJson()["bodies"][0]["material"]);
  EXPECT_FALSE(s.bodies[2].material.has_value());
  EXPECT_FALSE(s.source["bodies"][2].contains("material"));
  EXPECT_EQ(s.bodies[2].kind, Body::Kind::wall);
  EXPECT_EQ(s.bodies[2].shape.type, Shape::Type::circle);
}

TEST(SceneExamples, PoiseuilleIsAPeriodicChannelWithAConstantDrive) {
  const Scene s = loadScene(readExample("poiseuille.json"));
  EXPECT_EQ(s.domain.left.type, Side::Type::periodic);
  EXPECT_EQ(s.domain.right.type, Side::Type::periodic);
  EXPECT_EQ(s.domain.bottom.type, Side::Type::wall);
  EXPECT_EQ(s.domain.top.type, Side::Type::wall);
  EXPECT_TRUE(s.bodies.empty());
  EXPECT_DOUBLE_EQ(s.body_force.at(0.05).x(), 2e-4);
  EXPECT_NEAR(s.domain.height / s.resolution.dx, 40.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.fluid->viscosity / s.fluid->density, 1e-6);  // Morris 1997: nu = 1e-6
}

TEST(SceneExamples, WomersleyIsAPeriodicChannelWithASineDrive) {
  const Scene s = loadScene(readExample("womersley.json"));
  EXPECT_EQ(s.domain.left.type, Side::Type::periodic);
  EXPECT_EQ(s.body_force.shape, Waveform::Shape::sine);
  EXPECT_GT(s.time.end, 3.0 * s.body_force.period);  // compared after the start-up decays
}

TEST(SceneLoad, NonObjectIsRefusedAtTheRoot) {
  try {
    loadScene(json::array({1, 2}));
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].pointer, "");
    EXPECT_EQ(e.problems()[0].rule, "type");
  }
}

TEST(SceneLoad, ErrorListsEveryProblemReadably) {
  try {
    loadScene(json::parse(R"({"fluid": {"density": -1}, "time": {"cfl": 2}, "colour": "red"})"));
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.problems().size(), 3u);
    const std::string what = e.what();
    EXPECT_NE(what.find("3 problems"), std::string::npos) << what;
    EXPECT_NE(what.find("/fluid/density [exclusiveMinimum]"), std::string::npos) << what;
    EXPECT_NE(what.find("/time/cfl [maximum]"), std::string::npos) << what;
    EXPECT_NE(what.find("/colour [additionalProperties]"), std::string::npos) << what;
    EXPECT_NE(what.find("-1"), std::string::npos) << what;  // the message names the value
    const json j = e.problems()[0].toJson();
    EXPECT_EQ(j.size(), 3u);
    EXPECT_TRUE(j.contains("pointer") && j.contains("rule") && j.contains("message"));
  }
}

// The default scene probes the transvalvular pressure drop (1 cm upstream of the leaflet at
// x = 0.04, 2 cm downstream of its downstream face at x = 0.0705, mid-height) and the flow rate
// just past the inlet and at mid-channel; a patch replaces the list or removes it with null.
TEST(SceneDefaults, DefaultProbesReadThePressureDropAndTheFlowRates) {
  const Scene s = loadScene(json::object());
  ASSERT_EQ(s.probes.size(), 4u);
  EXPECT_EQ(s.probes[0].name, "upstream");
  EXPECT_EQ(s.probes[0].type, Probe::Type::point);
  EXPECT_EQ(s.probes[0].at, Vec2(0.04, 0.01));
  EXPECT_EQ(s.probes[1].name, "downstream");
  EXPECT_EQ(s.probes[1].at, Vec2(0.0705, 0.01));
  const Real leaflet_back = s.bodies[0].shape.max.x();
  EXPECT_NEAR(s.probes[0].at.x(), s.bodies[0].shape.min.x() - 0.01, 1e-12);
  EXPECT_NEAR(s.probes[1].at.x(), leaflet_back + 0.02, 1e-12);
  EXPECT_EQ(s.probes[2].name, "inlet");
  EXPECT_EQ(s.probes[2].type, Probe::Type::section);
  EXPECT_EQ(s.probes[2].from, Vec2(0.0005, 0.0));
  EXPECT_EQ(s.probes[2].to, Vec2(0.0005, 0.02));
  EXPECT_EQ(s.probes[3].name, "mid_channel");
  EXPECT_EQ(s.probes[3].from, Vec2(0.095, 0.0));
  EXPECT_EQ(Method{}.damping, s.method.damping);
  EXPECT_TRUE(loadScene(json::parse(R"({"probes": null})")).probes.empty());
  const Scene one = loadScene(json::parse(R"({"probes": [{"name": "q", "type": "section",
                                             "from": [0.02, 0.0], "to": [0.02, 0.02]}]})"));
  ASSERT_EQ(one.probes.size(), 1u);
  EXPECT_EQ(one.probes[0].to, Vec2(0.02, 0.02));
}

TEST(SceneDefaults, BadProbesAreReportedWithTheirPointers) {
  auto pointers = [](const char* patch) {
    std::vector<std::string> out;
    for (const SceneProblem& p : validateScene(fillScene(json::parse(patch))))
      out.push_back(p.pointer + " " + p.rule);
    return out;
  };
  auto has = [](const std::vector<std::string>& v, const std::string& want) {
    return std::find(v.begin(), v.end(), want) != v.end();
  };
  EXPECT_TRUE(
      has(pointers(R"({"probes": [{"name": "a", "type": "point"}]})"), "/probes/0/at required"));
  EXPECT_TRUE(has(pointers(R"({"probes": [{"name": "a", "type": "point", "at": [0, 0]},
                                      {"name": "a", "type": "point", "at": [0, 0]}]})"),
                  "/probes/1/name unique"));
  EXPECT_TRUE(has(pointers(R"({"probes": [{"name": "s", "type": "section", "from": [0.01, 0],
                                       "to": [0.01, 0]}]})"),
                  "/probes/0/to distinct"));
  EXPECT_TRUE(has(pointers(R"({"probes": [{"name": "s", "type": "section", "at": [0, 0],
                                       "from": [0, 0], "to": [0, 0.01]}]})"),
                  "/probes/0/at not_allowed"));
  EXPECT_TRUE(has(pointers(R"({"probes": {"name": "s"}})"), "/probes type"));
  EXPECT_TRUE(has(pointers(R"({"method": {"damping": -1}})"), "/method/damping minimum"));
  EXPECT_TRUE(has(pointers(R"({"method": {"no_penetration": 1}})"), "/method/no_penetration type"));
  EXPECT_TRUE(
      has(pointers(R"({"method": {"no_penetration": "off"}})"), "/method/no_penetration type"));
}

TEST(SceneLoad, TheNoPenetrationGuardIsOnUnlessTheSceneTurnsItOff) {
  EXPECT_TRUE(loadScene(json::object()).method.no_penetration);
  EXPECT_FALSE(
      loadScene(json::parse(R"({"method": {"no_penetration": false}})")).method.no_penetration);
  EXPECT_TRUE(
      loadScene(json::parse(R"({"method": {"no_penetration": true}})")).method.no_penetration);
}

TEST(SceneLoad, PressureSolverIsMultigridUnlessTheSceneAsksForIncompleteLu) {
  EXPECT_EQ(loadScene(json::object()).method.pressure_solver, Method::PressureSolver::multigrid);
  EXPECT_EQ(
      loadScene(json::parse(R"({"method": {"pressure_solver": "ilu"}})")).method.pressure_solver,
      Method::PressureSolver::ilu);
  EXPECT_EQ(loadScene(json::parse(R"({"method": {"pressure_solver": "multigrid"}})"))
                .method.pressure_solver,
            Method::PressureSolver::multigrid);
}

}  // namespace
}  // namespace mitralsph
