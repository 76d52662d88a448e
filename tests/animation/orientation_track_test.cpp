#include "animation/orientation_track.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace animation {
namespace {

std::vector<glm::dquat> random_keys(int n) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<glm::dquat> q;
  for (int i = 0; i < n; ++i) q.push_back(safe_normalize(glm::dquat(d(rng), d(rng), d(rng), d(rng))));
  return q;
}

TEST(OrientationTrack, EveryInterpolationPassesThroughItsKeys) {
  const std::vector<double> t = {0.0, 1.0, 2.5, 3.0, 5.0};
  const auto q = random_keys(5);
  for (Interpolation m : {Interpolation::kSlerp, Interpolation::kSquad, Interpolation::kSphericalCatmullRom, Interpolation::kEuler}) {
    const OrientationTrack track(t, q, m);
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_LT(rotation_distance(track.value(t[i]), q[i]), 1e-9) << static_cast<int>(m);
    for (double x = -1.0; x < 6.0; x += 0.01) EXPECT_NEAR(glm::length(track.value(x)), 1.0, 1e-12);
    EXPECT_LT(rotation_distance(track.value(-3.0), q.front()), 1e-12);
    EXPECT_LT(rotation_distance(track.value(9.0), q.back()), 1e-12);
  }
}

// Angular velocity (axis times rate) of the track at t, by central differences.
glm::dvec3 angular_velocity(const OrientationTrack& tr, double t, double h = 1e-6) {
  glm::dquat a = tr.value(t - h), b = tr.value(t + h);
  glm::dquat d = b * glm::conjugate(a);
  if (d.w < 0) d = -d;
  return quat_axis(d) * (quat_angle(d) / (2 * h));
}

TEST(OrientationTrack, SplinesAreC1AtKeysWhileSlerpIsNot) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  const auto q = random_keys(5);
  const OrientationTrack cr(t, q, Interpolation::kSphericalCatmullRom);
  const OrientationTrack squad(t, q, Interpolation::kSquad);
  const OrientationTrack lin(t, q, Interpolation::kSlerp);
  double slerp_jump = 0.0;
  for (double k : {1.0, 2.0, 3.0}) {
    EXPECT_LT(glm::length(angular_velocity(cr, k - 1e-4) - angular_velocity(cr, k + 1e-4)), 1e-2) << k;
    EXPECT_LT(glm::length(angular_velocity(squad, k - 1e-4) - angular_velocity(squad, k + 1e-4)), 1e-2) << k;
    slerp_jump = std::max(slerp_jump, glm::length(angular_velocity(lin, k - 1e-4) - angular_velocity(lin, k + 1e-4)));
  }
  EXPECT_GT(slerp_jump, 0.1);
}

// The lecture's point: two Euler triples of one orientation (gimbal lock, b = 90 degrees, only
// a + c matters) interpolate differently, quaternions do not.
TEST(OrientationTrack, GimbalLockMakesEulerInterpolationDependOnTheRepresentation) {
  const double d = std::numbers::pi / 180.0;
  const glm::dvec3 e1(30 * d, 90 * d, 30 * d), e2(60 * d, 90 * d, 0.0);
  const glm::dquat q1 = quat_from_euler(EulerOrder::kXYZ, e1), q2 = quat_from_euler(EulerOrder::kXYZ, e2);
  ASSERT_LT(rotation_distance(q1, q2), 1e-12);  // one orientation, two triples
  const glm::dquat start(1, 0, 0, 0);
  const OrientationTrack euler1({0.0, 1.0}, {start, q1}, Interpolation::kEuler, EulerOrder::kXYZ, {glm::dvec3(0.0), e1});
  const OrientationTrack euler2({0.0, 1.0}, {start, q2}, Interpolation::kEuler, EulerOrder::kXYZ, {glm::dvec3(0.0), e2});
  EXPECT_GT(rotation_distance(euler1.value(0.5), euler2.value(0.5)), 0.1);
  const OrientationTrack s1({0.0, 1.0}, {start, q1}, Interpolation::kSlerp), s2({0.0, 1.0}, {start, q2}, Interpolation::kSlerp);
  EXPECT_LT(rotation_distance(s1.value(0.5), s2.value(0.5)), 1e-12);
}

}  // namespace
}  // namespace animation
