#include "animation/camera_rig.h"
#include "animation/toric_path.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace animation {
namespace {

constexpr double kPi = std::numbers::pi;

double seen_angle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a - p, b - p)), glm::dot(a - p, b - p));
}

// Random subjects (points, or straight paths) and 2-6 keys with valid angles.
ToricSpec random_toric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.05, 0.95);
  ToricSpec s;
  for (int i = 0; i < 2; ++i) {
    s.points[i] = {40 * u(rng), 10 + 5 * u(rng), 40 * u(rng)};
    if (u(rng) > 0.0) {
      PathSpec p;
      p.type = PathType::kCatmullRom;
      p.points = {s.points[i], s.points[i] + glm::dvec3(10 * u(rng), 3 * u(rng), 10 * u(rng)), s.points[i] + glm::dvec3(20 * u(rng), 0, 20 * u(rng))};
      s.paths[i] = p;
    }
  }
  const int n = 2 + static_cast<int>(unit(rng) * 5);
  double t = 0.0;
  for (int k = 0; k < n; ++k) {
    const double alpha = kPi * (0.1 + 0.6 * unit(rng));
    s.keys.push_back({t, alpha, 2.0 * (kPi - alpha) * unit(rng), 2 * kPi * u(rng)});
    t += 0.5 + 2.0 * unit(rng);
  }
  return s;
}

TEST(ToricPath, TheCameraSeesTheSubjectsUnderExactlyAlphaAtEveryTime) {
  std::mt19937 rng(5);
  for (int c = 0; c < 200; ++c) {
    const ToricSpec s = random_toric(rng);
    ASSERT_TRUE(s.validate().empty()) << c;
    const ToricMotion m(s, {0, 1, 0});
    for (int i = 0; i <= 60; ++i) {
      const double t = m.duration() * i / 60.0;
      const glm::dvec3 p = m.position(t), a = m.subject(0, t), b = m.subject(1, t);
      const ToricCoordinates want = m.coordinates(t);
      // Where interpolation takes theta to (or past) an end of the arc, the camera comes to a
      // subject (theta clamped 1e-9 inside): the angle it sees is then as ill-conditioned as the
      // camera is close.
      if (std::min(glm::distance(p, a), glm::distance(p, b)) < 1e-4 * glm::distance(a, b)) {
        EXPECT_TRUE(want.theta < 1e-3 || want.theta > 2.0 * (kPi - want.alpha) - 1e-3) << c << " t=" << t;
        continue;
      }
      EXPECT_NEAR(seen_angle(p, a, b), want.alpha, 1e-9) << c << " t=" << t;
      const ToricCoordinates got = toric_coordinates(p, a, b, {0, 1, 0});
      EXPECT_NEAR(got.theta, want.theta, 1e-8) << c << " t=" << t;
      EXPECT_NEAR(std::remainder(got.phi - want.phi, 2 * kPi), 0.0, 1e-8) << c << " t=" << t;
    }
  }
}

TEST(ToricPath, KeysAreMetAtTheirTimesAndHeldOutside) {
  ToricSpec s;
  s.points = {glm::dvec3(0, 0, 0), glm::dvec3(4, 0, 0)};
  s.keys = {{1.0, 0.5, 1.0, 0.0}, {3.0, 0.7, 2.0, 1.5}, {6.0, 0.4, 3.0, -1.0}};
  const ToricMotion m(s, {0, 1, 0});
  EXPECT_EQ(m.duration(), 6.0);
  for (const glm::dvec4& k : s.keys) {
    const ToricCoordinates c = m.coordinates(k.x);
    EXPECT_DOUBLE_EQ(c.alpha, k.y);
    EXPECT_DOUBLE_EQ(c.theta, k.z);
    EXPECT_DOUBLE_EQ(c.phi, k.w);
  }
  EXPECT_EQ(m.position(0.0), m.position(1.0)) << "before the first key: its coordinates";
}

TEST(ToricPath, ThetaIsClampedToTheArcAtEachInstant) {
  // Alpha overshoots above 2.0 between keys 1 and 2 (Catmull-Rom), while theta sits just inside
  // the arc of alpha = 2.0 there: the arc shrinks below theta, which must be clamped onto it.
  ToricSpec s;
  s.points = {glm::dvec3(0, 0, 0), glm::dvec3(4, 0, 0)};
  const double theta = 2.0 * (kPi - 2.0) - 0.01;
  s.keys = {{0.0, 0.3, theta, 0.0}, {1.0, 2.0, theta, 0.0}, {2.0, 2.0, theta, 0.0}, {3.0, 0.3, theta, 0.0}};
  const ToricMotion m(s, {0, 1, 0});
  int clamped = 0;
  for (int i = 0; i <= 300; ++i) {
    const double t = i / 100.0;
    const ToricCoordinates c = m.coordinates(t);
    if (theta >= 2.0 * (kPi - c.alpha)) ++clamped;
    EXPECT_EQ(m.off_arc(t), theta >= 2.0 * (kPi - c.alpha) ? 1 : 0) << t;
    EXPECT_GT(c.theta, 0.0);
    EXPECT_LE(c.theta, theta + 1e-12);
    EXPECT_LT(c.theta, 2.0 * (kPi - c.alpha));
    EXPECT_TRUE(std::isfinite(glm::length(m.position(t)))) << t;
  }
  EXPECT_GT(clamped, 10) << "the overshoot must reach the clamp";
}

TEST(ToricPath, TravelIsHeldOutsideTheKeysAndPointsAtTheSubjectsWhenStill) {
  ToricSpec s;
  s.points = {glm::dvec3(0, 0, 0), glm::dvec3(4, 0, 0)};
  s.keys = {{1.0, 0.5, 1.0, 0.0}, {3.0, 0.7, 2.0, 1.5}};
  const ToricMotion m(s, {0, 1, 0});
  EXPECT_EQ(m.travel(0.0), m.travel(1.0)) << "before the first key: the travel at it";
  EXPECT_EQ(m.travel(5.0), m.travel(3.0)) << "after the last: the travel at it";
  EXPECT_GT(glm::length(m.travel(1.0)), 0.1);
  s.keys = {{0.0, 0.5, 1.0, 0.0}, {3.0, 0.5, 1.0, 0.0}};  // a still camera
  const ToricMotion still(s, {0, 1, 0});
  EXPECT_LT(glm::length(glm::normalize(still.travel(1.0)) - glm::normalize(glm::dvec3(2, 0, 0) - still.position(1.0))), 1e-12);
}

TEST(ToricPath, MovingSubjectsCarryTheTorusWithThem) {
  // Both subjects translate by the same straight path: with constant keys the camera keeps its
  // offset from A, and the subjects move at constant speed over the keys' span.
  ToricSpec s;
  PathSpec pa, pb;
  pa.type = pb.type = PathType::kLinear;
  pa.points = {{0, 5, 0}, {30, 5, 0}};
  pb.points = {{0, 5, 10}, {30, 5, 10}};
  s.paths = {pa, pb};
  s.keys = {{0.0, 0.8, 1.2, 0.3}, {5.0, 0.8, 1.2, 0.3}};
  const ToricMotion m(s, {0, 1, 0});
  const glm::dvec3 offset = m.position(0.0) - m.subject(0, 0.0);
  for (double t : {1.0, 2.5, 5.0}) {
    EXPECT_LT(glm::length(m.subject(0, t) - glm::dvec3(6 * t, 5, 0)), 1e-9) << t;
    EXPECT_LT(glm::length(m.position(t) - m.subject(0, t) - offset), 1e-9) << t;
  }
}

// A two-shot rig on a toric path: subjects A and B composed at fixed screen positions.
RigSpec two_shot(const ToricSpec& toric, bool alpha_from_screen) {
  RigSpec r;
  r.toric = toric;
  r.toric->alpha_from_screen = alpha_from_screen;
  r.look.mode = LookSpec::Mode::kCompose;
  for (int i = 0; i < 2; ++i) {
    Subject sub;
    sub.point = toric.points[i];
    sub.path = toric.paths[i];
    sub.screen_keys = {i == 0 ? glm::dvec3(0, -0.4, -0.1) : glm::dvec3(0, 0.35, 0.25)};
    r.look.subjects.push_back(sub);
    r.toric->screen_keys[i] = sub.screen_keys;
  }
  r.fov_y_rad = 55.0 * kPi / 180.0;
  return r;
}

TEST(ToricPath, WithAlphaFromTheScreenTheComposedSubjectsStayPutAtAFixedFov) {
  std::mt19937 rng(11);
  for (int c = 0; c < 50; ++c) {
    ToricSpec toric = random_toric(rng);
    for (glm::dvec4& k : toric.keys) k.z = std::min(k.z, 1.5);  // inside the arc for the screen's alpha
    const RigSpec r = two_shot(toric, true);
    ASSERT_TRUE(r.validate().empty()) << c;
    const CameraRig rig(r);
    RigSpec other = r;  // another look (a compare variant) flies the same orbit
    other.look = LookSpec{};
    other.look.mode = LookSpec::Mode::kFocus;
    const CameraRig focus(other);
    for (int i = 0; i <= 48; ++i) {
      const Pose p = rig.pose(rig.duration() * i / 48.0);
      EXPECT_LT(p.composition_error, 1e-9) << c << " frame " << i;
      EXPECT_NEAR(p.fov_y_rad, r.fov_y_rad, 1e-9) << c << " frame " << i;
      EXPECT_EQ(focus.pose(p.time).position, p.position) << c << " frame " << i;
    }
  }
}

TEST(ToricPath, TheRigPlacesTheCameraExactlyAndTimesItByTheKeys) {
  std::mt19937 rng(3);
  const ToricSpec toric = random_toric(rng);
  RigSpec r;
  r.toric = toric;
  r.look.mode = LookSpec::Mode::kTangent;
  const CameraRig rig(r);
  const ToricMotion m(toric, r.up.vector);
  EXPECT_EQ(rig.duration(), toric.keys.back().x);
  double last = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const double t = rig.duration() * i / 100.0;
    const Pose p = rig.pose(t);
    EXPECT_EQ(p.position, m.position(t)) << t;
    const glm::dvec3 travel = m.travel(t);
    if (glm::length(travel) > 1e-6) {
      EXPECT_GT(glm::dot(p.forward(), glm::normalize(travel)), 1.0 - 1e-12) << t;
    }
    EXPECT_GE(p.distance, last) << "the polyline distance never goes back";
    last = p.distance;
  }
  // The polyline's length is the camera's travel to within a small chord error.
  double dense = 0.0;
  for (int i = 1; i <= 200000; ++i) dense += glm::distance(m.position(rig.duration() * (i - 1) / 200000), m.position(rig.duration() * i / 200000));
  EXPECT_NEAR(rig.path_length(), dense, 1e-4 * dense);
  EXPECT_NEAR(rig.pose(rig.duration()).distance, rig.path_length(), 1e-9 * dense);
}

TEST(ToricPath, RulesNameTheirPlace) {
  ToricSpec s;
  s.points = {glm::dvec3(0.0), glm::dvec3(0.0)};
  s.keys = {{0.0, 1.0, 1.0, 0.0}};
  SpecProblems p = s.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].where, "/keys");
  EXPECT_EQ(p[1].where, "/subjects/1");
  s.points[1] = {1, 0, 0};
  s.keys = {{0.0, 0.0, 1.0, 0.0}, {0.0, 1.0, 4.5, 0.0}, {1.0, 1.0, 1.0, NAN}};
  p = s.validate();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].where, "/keys/0/1");  // alpha 0
  EXPECT_EQ(p[1].where, "/keys/1/0");  // time not after the one before
  EXPECT_EQ(p[2].where, "/keys/1/2");  // theta past 2 (pi - alpha)
  EXPECT_EQ(p[3].where, "/keys/2/3");  // phi not finite

  RigSpec r;
  r.toric = ToricSpec{};
  r.toric->points = {glm::dvec3(0.0), glm::dvec3(1, 0, 0)};
  r.toric->keys = {{0.0, 1.0, 1.0, 0.0}, {1.0, 1.0, 1.0, 1.0}};
  EXPECT_TRUE(r.validate().empty());
  r.look.mode = LookSpec::Mode::kSecant;
  r.up.mode = UpSpec::Mode::kRmf;
  r.toric->alpha_from_screen = true;
  p = r.validate();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].where, "/path/alpha");
  EXPECT_EQ(p[1].where, "/look/mode");
  EXPECT_EQ(p[2].where, "/up/mode");
  r.toric->keys = {{0.0, 1.0, 1.0, 0.0}, {1.0, 1.0, 1.0, 2e6 * kPi / 180}, {2.0, 1e-4, 1.0, 0.0}};
  r.toric->alpha_from_screen = false;
  p = r.validate();
  ASSERT_GE(p.size(), 2u);
  EXPECT_EQ(p[0].where, "/path/keys/1/3");  // |phi| > 1e6 degrees
  EXPECT_EQ(p[1].where, "/path/keys/2/1");  // alpha below 0.01 degrees
  // Unvalidated: huge phi keys close in time overflow the Catmull-Rom slopes, yet poses stay
  // finite (as do Frenet on the polyline and secant along it).
  r.toric->keys = {{0.0, 1.0, 1.0, -1.79e308}, {0.034, 1.0, 1.0, 1.79e308}, {0.051, 1.0, 1.0, -1.79e308}};
  r.up.mode = UpSpec::Mode::kFrenet;
  const CameraRig rig(r);
  for (double t : {0.0, 0.01, 0.02, 0.04, 0.3, 1.0}) {
    const Pose q = rig.pose(t);
    EXPECT_TRUE(std::isfinite(q.position.x + q.orientation.w + q.orientation.x + q.distance)) << t;
  }
}

}  // namespace
}  // namespace animation
