// RFC 7386 merge patch: the examples of the RFC's Appendix A.
#include <gtest/gtest.h>

#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {
namespace {

using nlohmann::json;

struct MergeCase {
  const char* target;
  const char* patch;
  const char* expected;
};

class MergePatchRfcExample : public ::testing::TestWithParam<MergeCase> {};

TEST_P(MergePatchRfcExample, GivesTheRfcResult) {
  const MergeCase& c = GetParam();
  EXPECT_EQ(mergePatch(json::parse(c.target), json::parse(c.patch)), json::parse(c.expected))
      << "target " << c.target << " patch " << c.patch;
}

INSTANTIATE_TEST_SUITE_P(
    Rfc7386AppendixA, MergePatchRfcExample,
    ::testing::Values(MergeCase{R"({"a":"b"})", R"({"a":"c"})", R"({"a":"c"})"},
                      MergeCase{R"({"a":"b"})", R"({"b":"c"})", R"({"a":"b","b":"c"})"},
                      MergeCase{R"({"a":"b"})", R"({"a":null})", R"({})"},
                      MergeCase{R"({"a":"b","b":"c"})", R"({"a":null})", R"({"b":"c"})"},
                      MergeCase{R"({"a":["b"]})", R"({"a":"c"})", R"({"a":"c"})"},
                      MergeCase{R"({"a":"c"})", R"({"a":["b"]})", R"({"a":["b"]})"},
                      MergeCase{R"({"a":{"b":"c"}})", R"({"a":{"b":"d","c":null}})",
                                R"({"a":{"b":"d"}})"},
                      MergeCase{R"({"a":[{"b":"c"}]})", R"({"a":[1]})", R"({"a":[1]})"},
                      MergeCase{R"(["a","b"])", R"(["c","d"])", R"(["c","d"])"},
                      MergeCase{R"({"a":"b"})", R"(["c"])", R"(["c"])"},
                      MergeCase{R"({"a":"foo"})", R"(null)", R"(null)"},
                      MergeCase{R"({"a":"foo"})", R"("bar")", R"("bar")"},
                      MergeCase{R"({"e":null})", R"({"a":1})", R"({"e":null,"a":1})"},
                      MergeCase{R"([1,2])", R"({"a":"b","c":null})", R"({"a":"b"})"},
                      MergeCase{R"({})", R"({"a":{"bb":{"ccc":null}}})", R"({"a":{"bb":{}}})"}));

TEST(MergePatch, ArraysReplaceWholeSoNullsInsideThemStay) {
  const json merged =
      mergePatch(json::parse(R"({"a":[1,2]})"), json::parse(R"({"a":[{"b":null}]})"));
  EXPECT_EQ(merged, json::parse(R"({"a":[{"b":null}]})"));
}

}  // namespace
}  // namespace mitralsph
