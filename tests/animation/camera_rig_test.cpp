#include "animation/camera_rig.h"

#include "animation/rotation.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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

namespace animation {
namespace {

RigSpec base_rig() {
  RigSpec s;
  s.path.type = PathType::kCatmullRom;
  s.path.points = {{0, 2, 0}, {20, 4, 10}, {35, 3, -5}, {50, 10, 5}, {60, 6, 30}};
  s.timing = TimingSpec::eased(4.0, Ease::kSine, 1.0, 1.0);
  return s;
}

void expect_orthonormal(const Pose& p) {
  const glm::dvec3 x = p.right(), y = p.up(), z = -p.forward();
  EXPECT_NEAR(glm::length(x), 1.0, 1e-12);
  EXPECT_NEAR(glm::length(y), 1.0, 1e-12);
  EXPECT_NEAR(glm::length(z), 1.0, 1e-12);
  EXPECT_NEAR(glm::dot(x, y), 0.0, 1e-12);
  EXPECT_NEAR(glm::dot(y, z), 0.0, 1e-12);
  EXPECT_NEAR(glm::dot(x, z), 0.0, 1e-12);
  EXPECT_LT(glm::length(glm::cross(x, y) - z), 1e-12);
}

TEST(CameraRig, EveryViewAndUpModeGivesAnOrthonormalBasis) {
  for (auto look : {LookSpec::Mode::kFocus, LookSpec::Mode::kSecant, LookSpec::Mode::kTangent}) {
    for (auto up : {UpSpec::Mode::kWorld, UpSpec::Mode::kCurve, UpSpec::Mode::kFrenet, UpSpec::Mode::kRmf}) {
      RigSpec s = base_rig();
      s.look.mode = look;
      s.look.target = {30, 0, 0};
      s.look.ahead = 3.0;
      s.up.mode = up;
      PathSpec up_path;
      up_path.type = PathType::kLinear;
      up_path.points = {{0, 50, 0}, {60, 50, 30}};
      s.up.path = up_path;
      s.roll_keys = {{0.0, 0.0}, {4.0, 0.5}};
      const CameraRig rig(s);
      for (double t = 0.0; t <= 4.0; t += 0.01) {
        const Pose p = rig.pose(t);
        ASSERT_TRUE(std::isfinite(p.orientation.w + p.orientation.x + p.orientation.y + p.orientation.z));
        expect_orthonormal(p);
      }
    }
  }
}

TEST(CameraRig, SecantLooksAtThePointAheadByArcLength) {
  RigSpec s = base_rig();
  s.look.mode = LookSpec::Mode::kSecant;
  s.look.ahead = 7.5;
  const CameraRig rig(s);
  const ArcLength& al = rig.arc_length();
  for (double t = 0.0; t <= 4.0; t += 0.1) {
    const Pose p = rig.pose(t);
    const double s2 = p.distance + 7.5;
    glm::dvec3 ahead;
    if (s2 <= al.length()) {
      ahead = al.curve().position(al.param_at_distance(s2));
    } else {  // past the end: along the end tangent
      ahead = al.curve().position(al.curve().u_max()) + (s2 - al.length()) * al.curve().tangent(al.curve().u_max());
    }
    EXPECT_LT(glm::length(p.forward() - glm::normalize(ahead - p.position)), 1e-12) << t;
  }
}

TEST(CameraRig, MovingFocusTargetAndUpCurveFollowTheirPaths) {
  RigSpec s = base_rig();
  s.look.mode = LookSpec::Mode::kFocus;
  PathSpec target;
  target.type = PathType::kLinear;
  target.points = {{10, 0, 40}, {50, 0, 40}};
  s.look.target_path = target;
  s.up.mode = UpSpec::Mode::kCurve;
  PathSpec up;
  up.type = PathType::kLinear;
  up.points = {{0, 30, 0}, {60, 35, 30}};
  s.up.path = up;
  const CameraRig rig(s);
  const PathMotion t_motion(target, s.timing), u_motion(up, s.timing);
  for (double t = 0.0; t <= 4.0; t += 0.1) {
    const Pose p = rig.pose(t);
    const glm::dvec3 f = t_motion.position(t);
    const glm::dvec3 want = glm::normalize(f - p.position);
    EXPECT_LT(std::atan2(glm::length(glm::cross(p.forward(), want)), glm::dot(p.forward(), want)), 1e-9);
    // w = l x (U - C), o = w x l.
    const glm::dvec3 l = p.forward(), w = glm::normalize(glm::cross(l, u_motion.position(t) - p.position));
    EXPECT_LT(glm::length(p.up() - glm::cross(w, l)), 1e-9) << t;
  }
  EXPECT_LT(glm::length(t_motion.position(4.0) - glm::dvec3(50, 0, 40)), 1e-9);
}

TEST(CameraRig, FrenetAndRmfUpsAreTheirFramesWithTangentView) {
  RigSpec s = base_rig();
  s.up.mode = UpSpec::Mode::kFrenet;
  const CameraRig frenet(s);
  const FrenetFrames ff(make_curve(s.path));
  s.up.mode = UpSpec::Mode::kRmf;
  const CameraRig rmf(s);
  const RotationMinimizingFrames rf(make_curve(s.path), s.up.vector);
  for (double t = 0.05; t < 4.0; t += 0.1) {
    const Pose a = frenet.pose(t), b = rmf.pose(t);
    const double u = frenet.arc_length().param_at_distance(a.distance);
    EXPECT_LT(glm::length(a.up() - ff.normal(u)), 1e-9) << t;
    EXPECT_LT(glm::length(b.up() - rf.up(u)), 1e-9) << t;
  }
}

TEST(CameraRig, ViewThroughTheVerticalTurnsSmoothlyWithoutFlipping) {
  // A climb straight up and over: the tangent view passes through world up.
  RigSpec s;
  s.path.type = PathType::kCatmullRom;
  s.path.points = {{0, 0, 0}, {0, 10, 0}, {0, 20, 0}, {0, 25, 5}, {0, 20, 10}};
  s.timing = TimingSpec::eased(4.0, Ease::kLinear);
  s.look.mode = LookSpec::Mode::kTangent;
  const CameraRig rig(s);
  glm::dquat prev = rig.pose(0.0).orientation;
  double worst = 0.0;
  for (int i = 1; i <= 4000; ++i) {
    const Pose p = rig.pose(4.0 * i / 4000);
    ASSERT_TRUE(std::isfinite(p.orientation.w));
    expect_orthonormal(p);
    worst = std::max(worst, rotation_distance(prev, p.orientation));
    prev = p.orientation;
  }
  EXPECT_LT(worst, 0.05);  // no flip: at most ~3 degrees per millisecond-scale step
}

TEST(CameraRig, RollBanksRightAndFovFollowsItsKeys) {
  RigSpec s = base_rig();
  s.look.mode = LookSpec::Mode::kFocus;
  s.look.target = {30, 0, 0};
  const CameraRig level(s);
  s.roll_keys = {{0.0, std::numbers::pi / 2}};
  s.fov_keys = {{0.0, 0.5}, {4.0, 1.0}};
  const CameraRig rolled(s);
  for (double t = 0.0; t <= 4.0; t += 0.5) {
    const Pose a = level.pose(t), b = rolled.pose(t);
    EXPECT_LT(glm::length(a.forward() - b.forward()), 1e-12);
    EXPECT_LT(glm::length(b.up() - a.right()), 1e-12);  // 90 degrees: up turned to the right
  }
  EXPECT_NEAR(rolled.pose(0.0).fov_y_rad, 0.5, 1e-15);
  EXPECT_NEAR(rolled.pose(4.0).fov_y_rad, 1.0, 1e-15);
  EXPECT_NEAR(rolled.pose(2.0).fov_y_rad, 0.75, 1e-12);
}

TEST(CameraRig, OrientationKeysDriveTheCameraOnTheirTimes) {
  RigSpec s = base_rig();
  s.look.mode = LookSpec::Mode::kKeys;
  s.look.key_times = {0.0, 2.0, 4.0};
  s.look.quaternions = {glm::dquat(1, 0, 0, 0), quat_from_axis_angle({0, 1, 0}, 1.0), quat_from_axis_angle({1, 0, 0}, 0.5)};
  for (Interpolation m : {Interpolation::kSlerp, Interpolation::kSquad, Interpolation::kSphericalCatmullRom, Interpolation::kEuler}) {
    s.look.interpolation = m;
    const CameraRig rig(s);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_LT(rotation_distance(rig.pose(s.look.key_times[i]).orientation, s.look.quaternions[i]), 1e-9);
    }
  }
}

// #17: a camera rising straight up and looking up sees along its up hint for the whole shot;
// the up it falls back to must be continuous (it swung through 180 degrees before).
TEST(CameraRig, LookingAlongTheUpHintForTheWholeShotKeepsAContinuousUp) {
  RigSpec s;
  s.path.type = PathType::kCatmullRom;
  s.path.points = {{0, 10, 0}, {0.01, 40, 0.02}, {-0.02, 70, 0.01}, {0.01, 100, -0.01}};
  s.timing = TimingSpec::eased(2.0, Ease::kLinear, 0.0, 0.0);
  s.look.mode = LookSpec::Mode::kTangent;
  s.up.vector = {0, 1, 0};
  const CameraRig rig(s);
  glm::dvec3 last = rig.pose(0.0).up();
  double largest_step = 0.0;
  for (int f = 1; f <= 48; ++f) {
    const Pose p = rig.pose(f / 24.0);
    EXPECT_NEAR(glm::dot(p.up(), p.forward()), 0.0, 1e-12);
    largest_step = std::max(largest_step, std::acos(std::clamp(glm::dot(last, p.up()), -1.0, 1.0)));
    last = p.up();
  }
  // The view turns by well under a degree per frame here; so must the up.
  EXPECT_LT(largest_step, 0.5 * std::numbers::pi / 180.0);
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

// Focus shots that pass right under their target: the view goes through world up, and inside
// that cone the up turns from the frame before it to the frame after it along the short arc
// (about 180 degrees of roll in all for a pass under the target; the long arc took up to 360),
// whatever sign the boundary quaternions happen to have.
TEST(CameraRig, InsideTheUpConeTheUpTakesTheShortArc) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int crossings = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double heading = 3.14159 * u(rng), miss = 0.05 * u(rng), height = 10.0 + 5.0 * u(rng);
    const glm::dvec3 dir(std::cos(heading), 0.0, std::sin(heading)), side(-dir.z, 0.0, dir.x);
    RigSpec s;
    s.path.type = PathType::kLinear;
    s.path.points = {-20.0 * dir + miss * side, 20.0 * dir + miss * side};
    s.timing = TimingSpec::eased(2.0, Ease::kLinear);
    s.look.mode = LookSpec::Mode::kFocus;
    s.look.target = {0.0, height, 0.0};
    s.up.vector = {0, 1, 0};
    const CameraRig rig(s);
      double turned = 0.0;  // degrees the up turns while the view is within 3 degrees of world up
    glm::dvec3 prev_up = rig.pose(0.0).up();
    bool near = false;
    for (int i = 1; i <= 20000; ++i) {
      const Pose p = rig.pose(2.0 * i / 20000);
      const double from_vertical = std::acos(std::clamp(p.forward().y, -1.0, 1.0)) * 180.0 / std::numbers::pi;
      const glm::dvec3 up = p.up();
      if (from_vertical < 3.0) {
        turned += std::acos(std::clamp(glm::dot(prev_up, up), -1.0, 1.0)) * 180.0 / std::numbers::pi;
        near = true;
      }
      prev_up = up;
    }
    if (!near) continue;
    ++crossings;
    EXPECT_LE(turned, 185.0) << "trial " << trial << ": heading " << heading << ", miss " << miss;
  }
  EXPECT_GT(crossings, 50);
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

std::string first_where(const SpecProblems& p) { return p.empty() ? "" : p.front().where; }

TEST(PathSpecValidate, PointCountsRangesAndTheArcLengthBlock) {
  PathSpec p;
  p.type = PathType::kBezier;
  p.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(first_where(p.validate()), "");
  p.points.pop_back();
  ASSERT_EQ(first_where(p.validate()), "/points");
  EXPECT_EQ(p.validate().front().what, "a bezier path needs 3k + 1 control points (k >= 1), got 3");
  p.closed = true;
  EXPECT_EQ(first_where(p.validate()), "");  // 3k for a closed chain
  PathSpec kb;
  kb.type = PathType::kKochanekBartels;
  kb.points = {{0, 0, 0}, {1, 0, 0}};
  kb.tcb = {{0, 0, 0}, {0, 1.5, 0}};
  EXPECT_EQ(first_where(kb.validate()), "/tcb/1/1");
  kb.tcb = {{0, 0, 0}};
  EXPECT_EQ(first_where(kb.validate()), "/tcb");
  PathSpec far;
  far.points = {{0, 0, 0}, {2e12, 0, 0}};
  EXPECT_EQ(first_where(far.validate()), "/points/1");
  PathSpec cr;
  cr.points = {{0, 0, 0}, {1, 0, 0}};
  cr.alpha = 1.5;
  EXPECT_EQ(first_where(cr.validate()), "/alpha");
  cr.alpha = 0.5;
  cr.arc_length.table_size = 1;
  EXPECT_EQ(first_where(cr.validate()), "/arc_length/table_size");
  PathSpec deboor;
  deboor.type = PathType::kBSpline;
  deboor.interpolate = false;
  deboor.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_EQ(first_where(deboor.validate()), "/points");
}

TEST(RigSpecValidate, LocatesProblemsAsInAShotFilesCameraBlock) {
  RigSpec r = focus_rig();
  EXPECT_EQ(first_where(r.validate()), "");
  r.timing = TimingSpec::eased(-1.0, Ease::kLinear);
  EXPECT_EQ(first_where(r.validate()), "/timing/duration");
  r = focus_rig();
  r.path.points.resize(1);
  EXPECT_EQ(first_where(r.validate()), "/path/points");
  r = focus_rig();
  r.look.target_path = r.path;
  r.look.target_path->points.resize(1);
  EXPECT_EQ(first_where(r.validate()), "/look/target_path/points");
  r = focus_rig();
  r.timing.mode = TimingSpec::Mode::kKeyTimes;
  r.timing.key_times = {0.0, 1.0, 2.0, 3.0};
  r.up.mode = UpSpec::Mode::kCurve;
  r.up.path = PathSpec{};
  r.up.path->points = {{0, 5, 0}, {1, 5, 0}};
  EXPECT_EQ(first_where(r.validate()), "/up/path/points");  // 2 keys against the camera path's 4
  r = focus_rig();
  r.fov_y_rad = 0.0;
  EXPECT_EQ(first_where(r.validate()), "/fov_y");
  r = focus_rig();
  r.look.mode = LookSpec::Mode::kSecant;
  r.look.ahead = 0.0;
  EXPECT_EQ(first_where(r.validate()), "/look/ahead");
}

}  // namespace
}  // namespace animation
