#include <gtest/gtest.h>

#include "jobs/study_request.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::jobs {
namespace {

using nlohmann::json;

TEST(StudyRequest, SetInPatchCopiesWhatThePatchLacks) {
  const json base = {{"time", {{"end", 0.1}}}};
  const json filled = fillScene(base);
  json patch = base;
  ASSERT_TRUE(setInPatch(patch, filled, "/bodies/0/material/shear_modulus", 5e5));
  // The patch gained the whole filled bodies array (a merge patch replaces arrays) with the
  // one value changed, and kept its own members.
  const json run = fillScene(patch);
  EXPECT_EQ(run["bodies"][0]["material"]["shear_modulus"], 5e5);
  EXPECT_EQ(run["bodies"][0]["name"], filled["bodies"][0]["name"]);
  EXPECT_EQ(run["time"]["end"], 0.1);
  EXPECT_EQ(run["bodies"].size(), filled["bodies"].size());

  // A null in the patch (no fluid) stays a null: the fluid is not merged back in.
  const json solid = {{"fluid", nullptr}, {"resolution", {{"dx", 0.002}}}};
  json p2 = solid;
  ASSERT_TRUE(setInPatch(p2, fillScene(solid), "/resolution/dx", 0.004));
  EXPECT_TRUE(p2["fluid"].is_null());
  EXPECT_FALSE(fillScene(p2).contains("fluid"));
  EXPECT_EQ(fillScene(p2)["resolution"]["dx"], 0.004);
}

TEST(StudyRequest, SetInPatchRefusesMembersTheSceneLacks) {
  const json filled = fillScene(json::object());
  json patch = json::object();
  EXPECT_FALSE(setInPatch(patch, filled, "/fluid/viscosty", 1.0));
  EXPECT_FALSE(setInPatch(patch, filled, "/bodies/7/name", "x"));
  EXPECT_FALSE(setInPatch(patch, filled, "/bodies/01/name", "x"));
  EXPECT_FALSE(setInPatch(patch, filled, "/fluid/viscosity/x", 1.0));
  EXPECT_TRUE(setInPatch(patch, filled, "/fluid/viscosity", 1.0));
  EXPECT_EQ(patch,
            json({{"fluid", {{"density", filled["fluid"]["density"]}, {"viscosity", 1.0}}}}));
}

TEST(StudyRequest, SweepIsTheRowMajorGrid) {
  const json body = {{"base", json::object()},
                     {"sweep", {{"/fluid/viscosity", {1, 2}}, {"/fluid/density", {3, 4, 5}}}},
                     {"tags", {"t"}}};
  const StudyRequest r = parseStudyRequest(body, "study:x");
  ASSERT_EQ(r.variants.size(), 6u);
  EXPECT_EQ(r.parameters, (std::vector<std::string>{"/fluid/density", "/fluid/viscosity"}));
  EXPECT_EQ(r.variants[0].assignment, json({{"/fluid/density", 3}, {"/fluid/viscosity", 1}}));
  EXPECT_EQ(r.variants[1].assignment, json({{"/fluid/density", 3}, {"/fluid/viscosity", 2}}));
  EXPECT_EQ(r.variants[5].assignment, json({{"/fluid/density", 5}, {"/fluid/viscosity", 2}}));
  EXPECT_EQ(r.variants[5].value_pointer.at("/fluid/viscosity"), "/sweep/~1fluid~1viscosity/1");
  EXPECT_EQ(r.variants[5].job_body["tags"], json({"t", "study:x"}));
  EXPECT_EQ(r.variants[5].job_body["scene"]["fluid"]["density"], 5);
}

TEST(StudyRequest, ProblemsNameTheirPointers) {
  auto pointers = [](const json& body) {
    std::vector<std::string> out;
    try {
      parseStudyRequest(body, "study:x");
    } catch (const ServiceError& e) {
      for (const auto& p : e.problems()) out.push_back(p.pointer);
    }
    return out;
  };
  EXPECT_EQ(pointers({{"sweep", {{"/fluid/viscosity", {1}}}}}),
            (std::vector<std::string>{"/base"}));
  EXPECT_EQ(pointers({{"base", json::object()}}), (std::vector<std::string>{"/sweep"}));
  EXPECT_EQ(pointers({{"base", json::object()}, {"variants", {{{"nope", 1}}}}}),
            (std::vector<std::string>{"/variants/0/nope"}));
  EXPECT_EQ(pointers({{"base", json::object()}, {"variants", {{{"/fluid/nope", 1}}}}}),
            (std::vector<std::string>{"/variants/0/~1fluid~1nope"}));
  EXPECT_EQ(pointers({{"base", json::object()}, {"sweep", {{"/fluid/viscosity", json::array()}}}}),
            (std::vector<std::string>{"/sweep/~1fluid~1viscosity"}));
}

}  // namespace
}  // namespace mitralsph::server::jobs
