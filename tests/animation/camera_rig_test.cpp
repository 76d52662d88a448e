#include "animation/camera_rig.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace animation {
namespace {

RigSpec focus_rig() {
  RigSpec s;
  s.path.type = PathType::kCatmullRom;
  s.path.points = {{20, 5, 30}, {10, 8, 5}, {-5, 3, -10}, {-20, 12, -2}};
  s.timing = {.duration = 3.0, .ease = Ease::kSine, .ease_in = 1.0, .ease_out = 1.0};
  s.look = {.mode = LookSpec::Mode::kFocus, .target = {0, 1, 0}};
  s.up = {.vector = {0, 1, 0}};
  return s;
}

TEST(CameraRig, FocusModeLooksExactlyAtTheTarget) {
  const CameraRig rig(focus_rig());
  for (double t = 0.0; t <= 3.0; t += 0.05) {
    const Pose p = rig.pose(t);
    const glm::dvec3 want = glm::normalize(glm::dvec3(0, 1, 0) - p.position);
    const double angle = std::atan2(glm::length(glm::cross(p.forward(), want)), glm::dot(p.forward(), want));
    EXPECT_LT(angle, 1e-9) << t;
  }
}

TEST(CameraRig, WorldUpGivesZeroRollAndOrthonormalBasis) {
  const CameraRig rig(focus_rig());
  for (double t = 0.0; t <= 3.0; t += 0.05) {
    const Pose p = rig.pose(t);
    const glm::dvec3 right = p.orientation * glm::dvec3(1, 0, 0);
    EXPECT_NEAR(right.y, 0.0, 1e-12);  // horizon stays level
    EXPECT_NEAR(glm::dot(right, p.forward()), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(p.up(), p.forward()), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(p.up()), 1.0, 1e-12);
    EXPECT_GT(p.up().y, 0.0);
  }
}

TEST(CameraRig, StartsAtFirstPointEndsAtLastAndTravelsTheWholeLength) {
  const RigSpec spec = focus_rig();
  const CameraRig rig(spec);
  EXPECT_LT(glm::length(rig.pose(0.0).position - spec.path.points.front()), 1e-12);
  EXPECT_LT(glm::length(rig.pose(3.0).position - spec.path.points.back()), 1e-9);
  EXPECT_NEAR(rig.pose(3.0).distance, rig.path_length(), 1e-12);
  // Distance travelled is the arc length from the start to the position's parameter.
  for (double t = 0.1; t < 3.0; t += 0.3) {
    const Pose p = rig.pose(t);
    const double u = rig.arc_length().param_at_distance(p.distance);
    EXPECT_LT(glm::length(rig.arc_length().curve().position(u) - p.position), 1e-12);
  }
}

TEST(CameraRig, TangentModeLooksAlongTravelAndTargetAtCameraFallsBack) {
  RigSpec s = focus_rig();
  s.look.mode = LookSpec::Mode::kTangent;
  const CameraRig tangent(s);
  const Pose p = tangent.pose(1.3);
  const glm::dvec3 ahead = tangent.pose(1.3 + 1e-6).position - p.position;
  EXPECT_GT(glm::dot(p.forward(), glm::normalize(ahead)), 1.0 - 1e-6);

  s.look = {.mode = LookSpec::Mode::kFocus, .target = s.path.points[0]};
  const CameraRig at_target(s);
  const Pose q = at_target.pose(0.0);  // camera sits on the target
  EXPECT_TRUE(std::isfinite(q.orientation.w));
  EXPECT_NEAR(glm::length(q.forward()), 1.0, 1e-12);
}

}  // namespace
}  // namespace animation
