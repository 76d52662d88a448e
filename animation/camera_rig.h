// animation/camera_rig.h: a camera rig = path + timing + framing; pose(t) for any time.
//
//   animation::RigSpec spec;              // filled by scenes::load_shot or by hand
//   animation::CameraRig rig(spec);       // builds curve, arc-length table, timing
//   animation::Pose p = rig.pose(1.5);    // pure and const: safe from any thread
//
// Position: C(u(s(t))) with s(t) from the timing in metres of true arc length. Orientation: the
// view direction from the look mode, the up from the up mode, combined by look_rotation().
#pragma once

#include "animation/arc_length.h"
#include "animation/curve.h"
#include "animation/timing.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace animation {

enum class PathType { kLinear, kCatmullRom, kKochanekBartels, kBSpline, kBezier };

struct PathSpec {
  PathType type = PathType::kCatmullRom;
  std::vector<glm::dvec3> points;  // see Curve's factories for what each type needs
  double alpha = 0.5;              // kCatmullRom knot exponent, [0, 1]
  std::vector<glm::dvec3> tcb;     // kKochanekBartels: (tension, continuity, bias) per point
  bool interpolate = true;         // kBSpline: through the points (true) or over them as de Boor points
  bool closed = false;
  ArcLengthSpec arc_length;        // how distance along the path is measured and inverted
};

// Builds the curve a path spec describes.
Curve make_curve(const PathSpec& spec);
// Whether the path passes through its points (every type but an approximating B-spline), which
// key_times need.
bool passes_through_points(const PathSpec& spec);
// Number of key times a key_times timing needs for this path: one per point (open), one more for
// the return to the start (closed); bezier counts its on-curve points 0, 3, 6, ... only.
std::size_t key_count(const PathSpec& spec);

// View direction. kFocus looks from the camera at `target`; where the target coincides with
// the camera it falls back to the path's direction of travel (and to -z on a still path).
struct LookSpec {
  enum class Mode { kFocus, kTangent } mode = Mode::kTangent;
  glm::dvec3 target{0.0};
};

// Up direction: a fixed world vector (camera roll is zero relative to it). When the view
// direction is parallel to it, look_rotation()'s documented fallback applies.
struct UpSpec {
  glm::dvec3 vector{0.0, 1.0, 0.0};
};

struct RigSpec {
  PathSpec path;
  TimingSpec timing;
  LookSpec look;
  UpSpec up;
  double fov_y_rad = 0.872664625997164788;  // 50 degrees
};

// Camera state at one instant. orientation is camera-to-world; the camera looks down its -z.
struct Pose {
  double time = 0.0;      // seconds
  double distance = 0.0;  // metres of arc length travelled
  glm::dvec3 position{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
  double fov_y_rad = 0.872664625997164788;

  glm::dvec3 forward() const { return orientation * glm::dvec3(0.0, 0.0, -1.0); }
  glm::dvec3 up() const { return orientation * glm::dvec3(0.0, 1.0, 0.0); }
};

class CameraRig {
 public:
  explicit CameraRig(const RigSpec& spec);

  Pose pose(double t) const;
  double duration() const { return timing_.duration(); }
  double path_length() const { return arc_.length(); }
  const ArcLength& arc_length() const { return arc_; }
  const Timing& timing() const { return timing_; }

 private:
  static Timing make_timing(const RigSpec& spec, const ArcLength& arc, std::vector<double>& key_distances);
  double param_at(double distance) const;

  RigSpec spec_;
  ArcLength arc_;
  std::vector<double> key_s_;  // arc length of each key (non-decreasing), parallel to key_params()
  Timing timing_;
};

}  // namespace animation
