// Waveform values: value(t) = mean + amplitude * f(t).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {
namespace {

TEST(Waveform, ConstantIsMeanPlusAmplitude) {
  Waveform w;
  w.amplitude = Vec2(2.0, -1.0);
  w.mean = Vec2(0.5, 0.5);
  for (Real t : {0.0, 0.3, 7.0}) {
    EXPECT_DOUBLE_EQ(w.factor(t), 1.0);
    EXPECT_DOUBLE_EQ(w.at(t).x(), 2.5);
    EXPECT_DOUBLE_EQ(w.at(t).y(), -0.5);
  }
}

TEST(Waveform, SineFollowsSinTwoPiTOverT) {
  Waveform w;
  w.shape = Waveform::Shape::sine;
  w.amplitude = Vec2(0.1, 0.0);
  w.period = 2.0;
  EXPECT_NEAR(w.factor(0.0), 0.0, 1e-15);
  EXPECT_NEAR(w.factor(0.5), 1.0, 1e-15);   // quarter period
  EXPECT_NEAR(w.factor(1.0), 0.0, 1e-15);   // half period
  EXPECT_NEAR(w.factor(1.5), -1.0, 1e-15);  // reversed flow in the second half
  EXPECT_NEAR(w.scalarAt(0.25), 0.1 * std::sin(std::numbers::pi * 0.25), 1e-15);
}

TEST(Waveform, RampStartsSmoothlyAndHolds) {
  Waveform w;
  w.shape = Waveform::Shape::ramp;
  w.amplitude = Vec2(4.0, 0.0);
  w.period = 0.5;
  EXPECT_DOUBLE_EQ(w.factor(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(w.factor(0.0), 0.0);
  EXPECT_NEAR(w.factor(0.25), 0.5, 1e-15);
  EXPECT_NEAR(w.factor(0.125), 0.5 * (1.0 - std::cos(std::numbers::pi / 4.0)), 1e-15);
  EXPECT_DOUBLE_EQ(w.factor(0.5), 1.0);
  EXPECT_DOUBLE_EQ(w.factor(3.0), 1.0);
  EXPECT_DOUBLE_EQ(w.scalarAt(3.0), 4.0);
}

TEST(Waveform, MaxMagnitudeBoundsTheValue) {
  Waveform w;
  w.shape = Waveform::Shape::sine;
  w.amplitude = Vec2(3.0, 4.0);
  w.mean = Vec2(0.0, -1.0);
  EXPECT_DOUBLE_EQ(w.maxMagnitude(), 6.0);
  for (int i = 0; i < 100; ++i) EXPECT_LE(w.at(0.01 * i).norm(), w.maxMagnitude() + 1e-12);
}

}  // namespace
}  // namespace mitralsph
