// animation/camera_rig.h: a camera rig = path + timing + framing; pose(t) for any time.
//
//   animation::RigSpec spec;              // filled by scenes::load_shot or by hand
//   animation::CameraRig rig(spec);       // builds curve, arc-length table, timing
//   animation::Pose p = rig.pose(1.5);    // pure and const: safe from any thread
//
// Position: C(u(s(t))) with s(t) = timing fraction x true arc length. Orientation: the view
// direction from the look mode, the up from the up mode, combined by look_rotation().
#pragma once

#include "animation/arc_length.h"
#include "animation/curve.h"
#include "animation/timing.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace animation {

enum class PathType { kLinear, kCatmullRom };

struct PathSpec {
  PathType type = PathType::kCatmullRom;
  std::vector<glm::dvec3> points;  // at least 1 (coincident neighbours are merged)
  double alpha = 0.5;              // Catmull-Rom knot exponent, [0, 1]
  bool closed = false;
};

// Builds the curve a path spec describes.
Curve make_curve(const PathSpec& spec);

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

 private:
  RigSpec spec_;
  ArcLength arc_;
  Timing timing_;
};

}  // namespace animation
