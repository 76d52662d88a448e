// animation/toric_path.h: a camera path in the toric space of two subjects A and B (Lino and
// Christie 2015; animation/compose.h's ToricCoordinates): keyed toric coordinates, interpolated
// in time, give the camera position toric_position(A(t), B(t), (alpha, theta, phi)(t), up).
//
//   animation::ToricSpec spec;
//   spec.points = {a, b};
//   spec.keys = {{0.0, alpha, theta, 0.0}, {8.0, alpha, theta, 2.0 * pi}};  // a full orbit
//   animation::ToricMotion orbit(spec, {0.0, 1.0, 0.0});
//   glm::dvec3 p = orbit.position(1.5);   // pure and const: safe from any thread
//
// Timing is the keys' times (arc-length timing does not apply): the duration is the last key
// time; before the first key the coordinates hold its values, after the last key its. Each
// angle is Catmull-Rom in time (ScalarTrack, C1). At each instant alpha is clamped to
// [kMinToricAlpha, pi - kMinToricAlpha] and theta to (0, 2 (pi - alpha)) (1e-9 inside), so the
// camera sees A and B under exactly the clamped alpha. A subject on a path moves along it at constant
// speed over [0, duration] (TimingSpec::eased(duration)), and the torus moves with it.
#pragma once

#include "animation/compose.h"
#include "animation/path_motion.h"
#include "animation/scalar_track.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <functional>
#include <optional>
#include <vector>

namespace animation {

// The range of alpha, radians (0.01 degrees inside (0, pi)): nearer 0 the camera would sit
// |AB| / sin(alpha) away, beyond any scene. The bound of |phi|, radians (1e6 degrees).
inline constexpr double kMinToricAlpha = 0.01 * 3.14159265358979323846 / 180.0;
inline constexpr double kMaxToricPhi = 1e6 * 3.14159265358979323846 / 180.0;

struct ToricSpec {
  std::array<glm::dvec3, 2> points{};            // A and B, where they have no path
  std::array<std::optional<PathSpec>, 2> paths;  // A and B on paths (see above)
  std::vector<glm::dvec4> keys;                  // (t seconds, alpha, theta, phi radians)
  // The alpha of the keys is not used: alpha(t) is the angle between the screen directions of
  // A and B at the rig's fov and aspect (CameraRig), their screen positions given as (t, x, y)
  // keys as LookSpec's subjects give them, so that composing A and B there keeps that fov. The
  // orbit is the shot's whatever the look (compare's variants share it).
  bool alpha_from_screen = false;
  std::array<std::vector<glm::dvec3>, 2> screen_keys;

  // The rules (pointers relative to the path block): at least two keys ("/keys"), times finite,
  // >= 0 and at least kMinKeyGap apart ("/keys/i/0"), alpha in [0.01, 179.99] degrees
  // ("/keys/i/1"), theta in (0, 2 (180 - alpha)) degrees ("/keys/i/2"), |phi| <= 1e6 degrees
  // ("/keys/i/3"); with alpha_from_screen keys are [t, theta, phi] ("/keys/i/1", "/keys/i/2"),
  // theta in (0, 360) (the arc at each key needs the image's aspect: scenes/ checks it) and
  // screen keys for both subjects ("/alpha"); subject coordinates within +-1e12 m
  // ("/subjects/i/point") and apart ("/subjects/1"); a subject path's own rules
  // ("/subjects/i/path/...").
  SpecProblems validate() const;
  // The last key time (0 without keys): the shot's duration.
  double duration() const { return keys.empty() ? 0.0 : keys.back().x; }
  // The timing a subject path moves with: constant speed over [0, duration()].
  TimingSpec subject_timing() const;
};

class ToricMotion {
 public:
  // `up` orients phi (toric_position). alpha_at, when given, replaces the keys' alpha (radians
  // as a function of time; required with alpha_from_screen, which otherwise uses alpha = pi / 2).
  ToricMotion(const ToricSpec& spec, const glm::dvec3& up, std::function<double(double)> alpha_at = {});

  double duration() const { return spec_.duration(); }
  // Subject i (0: A, 1: B) and the toric coordinates at t, clamped as described above.
  glm::dvec3 subject(int i, double t) const;
  ToricCoordinates coordinates(double t) const;
  // The camera position at t; where A and B coincide at t, A's position.
  glm::dvec3 position(double t) const;
  // n + 1 uniform times over [0, duration()], 240 a second with 256 <= n <= 65536, the last
  // exactly duration(): where the rig's distance polyline and the arc check sample the path.
  std::vector<double> sample_times() const;
  // Alpha at t before clamping (the keys', or alpha_at's).
  double alpha(double t) const;
  // Where the interpolated theta at t lies against the arc of the clamped alpha: 0 inside it,
  // -1 at or below 0 (the camera pinned to B), +1 at or above 2 (pi - alpha) (pinned to A).
  int off_arc(double t) const;
  // The direction of travel at t (a central difference of position over +-1e-6 max(1, duration)
  // s within [first key time, duration], so one-sided at its ends and held outside them); where
  // the camera is still, towards the subjects' midpoint (never zero unless the camera is there).
  glm::dvec3 travel(double t) const;

 private:
  ToricSpec spec_;
  glm::dvec3 up_;
  std::function<double(double)> alpha_at_;
  std::array<std::optional<PathMotion>, 2> paths_;
  ScalarTrack alpha_, theta_, phi_;
};

}  // namespace animation
