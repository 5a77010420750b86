#include <gtest/gtest.h>

#include "http/byte_range.hpp"

namespace mitralsph::server::http {
namespace {

TEST(ByteRange, Forms) {
  auto d = decideRange("bytes=0-99", "", "\"e\"", 1000);
  ASSERT_EQ(d.result, RangeResult::partial);
  EXPECT_EQ(d.range.first, 0u);
  EXPECT_EQ(d.range.length(), 100u);
  d = decideRange("bytes=900-", "", "\"e\"", 1000);
  EXPECT_EQ(d.range.first, 900u);
  EXPECT_EQ(d.range.last, 999u);
  d = decideRange("bytes=-10", "", "\"e\"", 1000);
  EXPECT_EQ(d.range.first, 990u);
  d = decideRange("bytes=-5000", "", "\"e\"", 1000);
  EXPECT_EQ(d.range.first, 0u);
  d = decideRange("bytes=10-5000", "", "\"e\"", 1000);
  EXPECT_EQ(d.range.last, 999u);
}

TEST(ByteRange, UnsatisfiableAndIgnored) {
  EXPECT_EQ(decideRange("bytes=1000-", "", "e", 1000).result, RangeResult::unsatisfiable);
  EXPECT_EQ(decideRange("bytes=-0", "", "e", 1000).result, RangeResult::unsatisfiable);
  EXPECT_EQ(decideRange("", "", "e", 1000).result, RangeResult::whole);
  EXPECT_EQ(decideRange("bytes=0-1,5-6", "", "e", 1000).result, RangeResult::whole);
  EXPECT_EQ(decideRange("items=0-1", "", "e", 1000).result, RangeResult::whole);
  EXPECT_EQ(decideRange("bytes=5-1", "", "e", 1000).result, RangeResult::whole);
}

TEST(ByteRange, IfRangeMustMatchTheEtag) {
  EXPECT_EQ(decideRange("bytes=0-1", "\"old\"", "\"new\"", 10).result, RangeResult::whole);
  EXPECT_EQ(decideRange("bytes=0-1", "\"new\"", "\"new\"", 10).result, RangeResult::partial);
}

}  // namespace
}  // namespace mitralsph::server::http
