#include "animation/frames.h"

#include "animation/arc_length.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace animation {
namespace {

constexpr double kPi = std::numbers::pi;

// A helix x = r cos t, y = c t, z = -r sin t as cubic Bezier arcs of `step` radians.
Curve helix(double r, double c, double turns, int per_turn = 32) {
  std::vector<BezierSegment> segs;
  const double step = 2 * kPi / per_turn, k = 4.0 / 3.0 * std::tan(step / 4);
  auto p = [&](double t) { return glm::dvec3(r * std::cos(t), c * t, -r * std::sin(t)); };
  auto dir = [&](double t) { return glm::dvec3(-std::sin(t), 0, -std::cos(t)); };
  for (int i = 0; i < static_cast<int>(turns * per_turn); ++i) {
    const double a = i * step, b = a + step;
    const glm::dvec3 p0 = p(a), p3 = p(b);
    glm::dvec3 p1 = p0 + k * r * dir(a), p2 = p3 - k * r * dir(b);
    p1.y = c * (a + step / 3);
    p2.y = c * (a + 2 * step / 3);
    segs.push_back({p0, p1, p2, p3});
  }
  return Curve::from_segments(segs);
}

// Signed angle from a to b about unit axis t.
double signed_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& t) {
  return std::atan2(glm::dot(t, glm::cross(a, b)), glm::dot(a, b));
}

TEST(RotationMinimizingFrames, PlanarCurveKeepsUpOnThePlaneNormal) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {10, 0, 5}, {20, 0, -5}, {25, 0, 10}, {40, 0, 0}};
  const Curve c = Curve::catmull_rom(p, 0.5, false);
  const RotationMinimizingFrames rmf(c, {0, 1, 0});
  for (double u = 0.0; u <= c.u_max(); u += 0.003) {
    EXPECT_LT(glm::length(rmf.up(u) - glm::dvec3(0, 1, 0)), 1e-12) << u;
  }
}

TEST(RotationMinimizingFrames, TotalTwistOnAHelixMatchesTheAnalyticValue) {
  // Relative to the Frenet frame an RMF turns by -(torsion x arc length), torsion c / (r^2 + c^2).
  // The reference frame is the helix's exact Frenet frame, taken from the analytic helix at the
  // curve's position (normal towards the axis), so the check does not rest on derivatives of the
  // cubic approximation.
  const double r = 5.0, c = 1.0, turns = 2.0;
  const Curve h = helix(r, c, turns, 64);
  const RotationMinimizingFrames rmf(h, {0, 1, 0});
  double total = 0.0, prev = 0.0;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double u = h.u_max() * i / n;
    const glm::dvec3 p = h.position(u);
    const double t = p.y / c;
    const glm::dvec3 tangent = glm::normalize(glm::dvec3(-r * std::sin(t), c, -r * std::cos(t)));
    const glm::dvec3 normal = glm::normalize(glm::dvec3(-p.x, 0, -p.z));
    const double a = signed_angle(normal, rmf.up(u), tangent);
    if (i > 0) total += std::remainder(a - prev, 2 * kPi);
    prev = a;
  }
  const double length = turns * 2 * kPi * std::sqrt(r * r + c * c);
  const double expected = c / (r * r + c * c) * length;
  EXPECT_NEAR(std::abs(total), expected, 1e-5 * expected) << total;
}

TEST(FrenetFrames, NormalIsBTimesTAndPointsAtTheHelixAxis) {
  const Curve h = helix(5.0, 1.0, 1.0, 128);
  const FrenetFrames f(h);
  for (double u = 0.1; u < h.u_max(); u += 0.37) {
    const glm::dvec3 d1 = h.derivative(u), d2 = h.second_derivative(u);
    const glm::dvec3 exact = glm::normalize(glm::cross(glm::cross(d1, d2), d1));
    EXPECT_LT(glm::length(f.normal(u) - exact), 1e-12) << u;
    const glm::dvec3 p = h.position(u);
    EXPECT_LT(glm::length(f.normal(u) - glm::normalize(glm::dvec3(-p.x, 0, -p.z))), 1e-2) << u;
  }
}

TEST(FrenetFrames, StraightPartsAndInflectionsGiveAContinuousFrameWithoutNaN) {
  // An S-bend (inflection), then a straight run, then a left turn.
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {10, 0, 10}, {20, 0, 0}, {30, 0, -10}, {40, 0, 0},
                                     {60, 0, 0}, {80, 0, 0}, {90, 5, 10}};
  const Curve c = Curve::linear(std::vector<glm::dvec3>{p[4], p[5], p[6]}, false);  // purely straight
  const FrenetFrames straight(c, {0, 1, 0});
  EXPECT_LT(glm::length(straight.normal(0.7) - glm::dvec3(0, 1, 0)), 1e-12);  // world-up fallback

  const Curve s = Curve::catmull_rom(p, 0.5, false);
  const FrenetFrames f(s);
  for (int resolution : {2048, 8192}) {
    double worst = 0.0;
    glm::dvec3 prev = f.normal(0.0);
    for (int i = 1; i <= resolution * s.segment_count(); ++i) {
      const double u = s.u_max() * i / (resolution * s.segment_count());
      const glm::dvec3 n = f.normal(u);
      ASSERT_TRUE(std::isfinite(n.x + n.y + n.z)) << u;
      ASSERT_NEAR(glm::length(n), 1.0, 1e-12);
      ASSERT_NEAR(glm::dot(n, s.tangent(u)), 0.0, 1e-9);
      worst = std::max(worst, std::acos(std::clamp(glm::dot(n, prev), -1.0, 1.0)));
      prev = n;
    }
    // Continuous: the largest step shrinks with the step size (the inflection turns the frame
    // by 180 degrees within one table interval of 1/64 segment).
    EXPECT_LT(worst, 64.0 * kPi / resolution * 1.5) << resolution;
  }
}

}  // namespace
}  // namespace animation
