#include "animation/keyframes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace animation {
namespace {

TEST(Keyframes, StepLinearAndCubicSplineFollowTheGltfAppendix) {
  const std::vector<double> times = {1.0, 2.0, 4.0};
  double v[1];
  const KeyframeCurve step(KeyInterpolation::kStep, times, {10.0, 20.0, 30.0}, 1, false);
  step.sample(1.99, v);
  EXPECT_EQ(v[0], 10.0);
  step.sample(2.0, v);
  EXPECT_EQ(v[0], 20.0);
  const KeyframeCurve linear(KeyInterpolation::kLinear, times, {10.0, 20.0, 30.0}, 1, false);
  linear.sample(3.0, v);
  EXPECT_DOUBLE_EQ(v[0], 25.0);
  linear.sample(0.0, v);  // clamped before the first key
  EXPECT_EQ(v[0], 10.0);
  linear.sample(9.0, v);  // and after the last
  EXPECT_EQ(v[0], 30.0);
  // Cubic: (in-tangent, value, out-tangent) per key; tangents are scaled by the key interval.
  // Keys 0 -> 1 over [1, 2] with out-tangent 3 and in-tangent -1: at s = 0.5,
  // 0.5 * 0 + 1 * 0.125 * 3 + 0.5 * 1 + 1 * (-0.125) * (-1) = 1.0.
  const KeyframeCurve cubic(KeyInterpolation::kCubicSpline, {1.0, 2.0}, {0.0, 0.0, 3.0, -1.0, 1.0, 0.0}, 1, false);
  cubic.sample(1.5, v);
  EXPECT_DOUBLE_EQ(v[0], 0.375 + 0.5 + 0.125);
  cubic.sample(2.0, v);
  EXPECT_EQ(v[0], 1.0);
  // The interval scales the tangents: the same keys over [0, 2] give twice the tangent terms.
  const KeyframeCurve wide(KeyInterpolation::kCubicSpline, {0.0, 2.0}, {0.0, 0.0, 3.0, -1.0, 1.0, 0.0}, 1, false);
  wide.sample(1.0, v);
  EXPECT_DOUBLE_EQ(v[0], 2 * 0.375 + 0.5 + 2 * 0.125);
}

TEST(Keyframes, RotationsSlerpAlongTheShorterArcAndStayUnit) {
  // About z by 0 and by 90 degrees, the second stored with flipped sign (the same rotation).
  const double h = std::sqrt(0.5);
  const KeyframeCurve q(KeyInterpolation::kLinear, {0.0, 1.0}, {0, 0, 0, 1, 0, 0, -h, -h}, 4, true);
  double v[4];
  q.sample(0.5, v);
  // 45 degrees about +z: (0, 0, sin 22.5, cos 22.5), up to sign.
  const double s = std::sin(std::numbers::pi / 8), c = std::cos(std::numbers::pi / 8);
  const double sign = v[3] < 0 ? -1.0 : 1.0;
  EXPECT_NEAR(sign * v[2], s, 1e-12);
  EXPECT_NEAR(sign * v[3], c, 1e-12);
  EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3], 1.0, 1e-12);
  // Cubic rotations are normalised after the Hermite blend.
  const KeyframeCurve cq(KeyInterpolation::kCubicSpline, {0.0, 1.0},
                         {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0}, 4, true);
  cq.sample(0.3, v);
  EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3], 1.0, 1e-12);
}

}  // namespace
}  // namespace animation
