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
  s.timing = TimingSpec::eased(3.0, Ease::kSine, 1.0, 1.0);
  s.look.mode = LookSpec::Mode::kFocus;
  s.look.target = {0, 1, 0};
  s.up.vector = {0, 1, 0};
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

  s.look.mode = LookSpec::Mode::kFocus;
  s.look.target = s.path.points[0];
  const CameraRig at_target(s);
  const Pose q = at_target.pose(0.0);  // camera sits on the target
  EXPECT_TRUE(std::isfinite(q.orientation.w));
  EXPECT_NEAR(glm::length(q.forward()), 1.0, 1e-12);
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

TEST(CameraRig, KeyTimesPutTheCameraOnEachPointAtItsTime) {
  const std::vector<glm::dvec3> pts = {{0, 2, 0}, {10, 3, 4}, {10, 3, 4}, {20, 5, -6}, {25, 2, 3}};
  for (PathType type : {PathType::kLinear, PathType::kCatmullRom, PathType::kKochanekBartels, PathType::kBSpline}) {
    for (bool closed : {false, true}) {
      RigSpec s;
      s.path.type = type;
      s.path.points = pts;
      s.path.closed = closed;
      s.timing.mode = TimingSpec::Mode::kKeyTimes;
      s.timing.key_times = {0.0, 1.0, 1.5, 3.0, 4.0};
      if (closed) s.timing.key_times.push_back(5.0);
      ASSERT_EQ(s.timing.key_times.size(), key_count(s.path));
      const CameraRig rig(s);
      EXPECT_EQ(rig.duration(), closed ? 5.0 : 4.0);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_LT(glm::length(rig.pose(s.timing.key_times[i]).position - pts[i]), 1e-9)
            << static_cast<int>(type) << " closed " << closed << " key " << i;
      }
      if (closed) {
        EXPECT_LT(glm::length(rig.pose(5.0).position - pts[0]), 1e-9);
      }
      // Keys 1 and 2 coincide: the camera holds between their times.
      EXPECT_LT(glm::length(rig.pose(1.25).position - pts[1]), 1e-9);
    }
  }
}

TEST(CameraRig, BezierKeyTimesUseOnCurvePoints) {
  RigSpec s;
  s.path.type = PathType::kBezier;
  s.path.points = {{0, 0, 0}, {3, 0, 0}, {6, 3, 0}, {6, 6, 0}, {6, 9, 0}, {3, 12, 0}, {0, 12, 0}};
  s.timing.mode = TimingSpec::Mode::kKeyTimes;
  s.timing.key_times = {0.0, 2.0, 3.0};
  ASSERT_EQ(key_count(s.path), 3u);
  const CameraRig rig(s);
  EXPECT_LT(glm::length(rig.pose(2.0).position - glm::dvec3(6, 6, 0)), 1e-9);
  EXPECT_LT(glm::length(rig.pose(3.0).position - glm::dvec3(0, 12, 0)), 1e-9);
}

TEST(CameraRig, SpeedTimingMovesAtTheGivenSpeed) {
  RigSpec s;
  s.path.type = PathType::kLinear;
  s.path.points = {{0, 0, 0}, {100, 0, 0}};
  s.timing.mode = TimingSpec::Mode::kSpeed;
  s.timing.duration = 0.0;
  s.timing.speed = {{0.0, 20.0}};
  const CameraRig rig(s);
  EXPECT_NEAR(rig.duration(), 5.0, 1e-12);
  EXPECT_NEAR(rig.pose(2.0).position.x, 40.0, 1e-9);
  EXPECT_NEAR(rig.pose(2.0).distance, 40.0, 1e-12);
}

}  // namespace
}  // namespace animation
