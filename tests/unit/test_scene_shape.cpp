// Shape geometry: containment, signed distance (negative inside), outward normals, bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {
namespace {

Shape rectangle(Vec2 lo, Vec2 hi) {
  Shape s;
  s.type = Shape::Type::rectangle;
  s.min = lo;
  s.max = hi;
  return s;
}

Shape circle(Vec2 c, Real r) {
  Shape s;
  s.type = Shape::Type::circle;
  s.center = c;
  s.radius = r;
  return s;
}

Shape polygon(std::vector<Vec2> pts) {
  Shape s;
  s.type = Shape::Type::polygon;
  s.points = std::move(pts);
  return s;
}

void expectVec(const Vec2& got, const Vec2& want, Real tol = 1e-12) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
}

TEST(ShapeRectangle, SignedDistanceInsideOutsideAndCorner) {
  const Shape r = rectangle({0, 0}, {2, 1});
  EXPECT_NEAR(r.signedDistance({1.0, 0.5}), -0.5, 1e-15);  // centre: nearest are the long sides
  EXPECT_NEAR(r.signedDistance({0.1, 0.5}), -0.1, 1e-15);
  EXPECT_NEAR(r.signedDistance({3.0, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(r.signedDistance({5.0, 5.0}), 5.0, 1e-15);  // corner (2, 1): distance sqrt(9 + 16)
  EXPECT_NEAR(r.signedDistance({2.0, 0.5}), 0.0, 1e-15);
  EXPECT_TRUE(r.contains({2.0, 0.5}));  // the boundary belongs to the shape
  EXPECT_TRUE(r.contains({1.0, 0.2}));
  EXPECT_FALSE(r.contains({2.0 + 1e-9, 0.5}));
}

TEST(ShapeRectangle, OutwardNormalsInsideOutsideAndCorner) {
  const Shape r = rectangle({0, 0}, {2, 1});
  expectVec(r.outwardNormal({0.1, 0.5}), {-1, 0});  // nearest edge: left
  expectVec(r.outwardNormal({1.0, 0.9}), {0, 1});   // nearest edge: top
  expectVec(r.outwardNormal({1.0, -3.0}), {0, -1});
  expectVec(r.outwardNormal({3.0, 2.0}), Vec2(1, 1).normalized());
  expectVec(r.outwardNormal({2.0, 0.5}), {1, 0});  // on the right edge
}

TEST(ShapeRectangle, Bounds) {
  Vec2 lo, hi;
  rectangle({-1, 2}, {3, 4}).bounds(lo, hi);
  expectVec(lo, {-1, 2});
  expectVec(hi, {3, 4});
}

TEST(ShapeCircle, DistanceNormalAndBounds) {
  const Shape c = circle({1, 1}, 0.5);
  EXPECT_NEAR(c.signedDistance({1, 1}), -0.5, 1e-15);
  EXPECT_NEAR(c.signedDistance({1, 2}), 0.5, 1e-15);
  EXPECT_NEAR(c.signedDistance({1.3, 1.4}), 0.0, 1e-15);
  EXPECT_TRUE(c.contains({1.2, 1.2}));
  EXPECT_FALSE(c.contains({1.4, 1.4}));
  expectVec(c.outwardNormal({1, 1.2}), {0, 1});
  expectVec(c.outwardNormal({4, 5}), {0.6, 0.8});
  EXPECT_NEAR(c.outwardNormal({1, 1}).norm(), 1.0, 1e-15);  // centre: some unit vector
  Vec2 lo, hi;
  c.bounds(lo, hi);
  expectVec(lo, {0.5, 0.5});
  expectVec(hi, {1.5, 1.5});
}

// An L shape, given counter-clockwise and clockwise: the answers must not depend on it.
std::vector<Vec2> lShape(bool clockwise) {
  std::vector<Vec2> pts = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  if (clockwise) std::reverse(pts.begin(), pts.end());
  return pts;
}

class ShapePolygon : public ::testing::TestWithParam<bool> {};

TEST_P(ShapePolygon, SignedDistanceMatchesTheLShape) {
  const Shape p = polygon(lShape(GetParam()));
  EXPECT_NEAR(p.signedDistance({0.5, 0.5}), -0.5, 1e-15);
  EXPECT_NEAR(p.signedDistance({0.2, 1.5}), -0.2, 1e-15);
  EXPECT_NEAR(p.signedDistance({1.5, 1.2}), 0.2, 1e-15);               // in the notch
  EXPECT_NEAR(p.signedDistance({0.8, 0.8}), -std::sqrt(0.08), 1e-15);  // nearest: corner (1, 1)
  EXPECT_NEAR(p.signedDistance({3.0, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(p.signedDistance({2.0, 0.5}), 0.0, 1e-15);
  EXPECT_TRUE(p.contains({0.5, 1.5}));
  EXPECT_FALSE(p.contains({1.5, 1.5}));
  EXPECT_TRUE(p.contains({1.0, 1.5}));  // on the boundary
}

TEST_P(ShapePolygon, OutwardNormals) {
  const Shape p = polygon(lShape(GetParam()));
  expectVec(p.outwardNormal({0.1, 1.5}), {-1, 0});                      // inside, near x = 0
  expectVec(p.outwardNormal({1.5, 0.9}), {0, 1});                       // inside, under the notch
  expectVec(p.outwardNormal({3.0, 0.5}), {1, 0});                       // outside the right edge
  expectVec(p.outwardNormal({1.5, 1.2}), {0, 1});                       // outside, in the notch
  expectVec(p.outwardNormal({0.8, 0.8}), Vec2(1, 1).normalized());      // inside, nearest: corner
  expectVec(p.outwardNormal({-1.0, -1.0}), Vec2(-1, -1).normalized());  // outside a corner
  expectVec(p.outwardNormal({2.0, 0.5}), {1, 0});                       // on the right edge
  expectVec(p.outwardNormal({0.5, 0.0}), {0, -1});                      // on the bottom edge
}

TEST_P(ShapePolygon, Bounds) {
  Vec2 lo, hi;
  polygon(lShape(GetParam())).bounds(lo, hi);
  expectVec(lo, {0, 0});
  expectVec(hi, {2, 2});
}

INSTANTIATE_TEST_SUITE_P(BothOrientations, ShapePolygon, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "clockwise" : "ccw"; });

}  // namespace
}  // namespace mitralsph
