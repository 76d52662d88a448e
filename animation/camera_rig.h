// animation/camera_rig.h: a camera rig = path + timing + framing; pose(t) for any time.
//
//   animation::RigSpec spec;              // filled by scenes::load_shot or by hand
//   animation::CameraRig rig(spec);       // builds curves, arc-length tables, frames
//   animation::Pose p = rig.pose(1.5);    // pure and const: safe from any thread
//
// Position: C(u(s(t))) with s(t) from the timing in metres of true arc length; or, for a toric
// path, its exact position T(t) around two subjects (animation/toric_path.h).
// Orientation = look_rotation(view l, up hint o), then roll about l:
//   view  kFocus   l = F - C, F fixed or moving on target_path (with the camera's timing spec)
//         kSecant  l = C(s + ahead) - C(s); past the end of an open path the point continues
//                  along the end tangent, on a closed path it wraps around
//         kTangent l = C'(u) (direction of travel; a toric path's T'(t))
//         kCompose one subject at its screen position (two: orientation and fov solved together;
//                  animation/compose.h)
//         kKeys    the orientation comes from keyed quaternions / Euler angles (up ignored)
//   up    kWorld   o = the world vector (zero roll about it)
//         kCurve   o = U(t) - C: the up point U on a second path with the camera's timing spec,
//                  i.e. w = l x (U - C), o = w x l
//         kFrenet  o = the Frenet normal N(u) (towards the centre of curvature; see frames.h)
//         kRmf     o = the rotation-minimising frame's up, started from the world vector
//   roll  roll keys (radians) rotate about l; positive banks right (up turns towards right)
// Degenerate cases, never NaN: a view of zero length (target at the camera, a zero secant)
// falls back to the direction of travel; where the view comes within 2 degrees of the up hint's
// line (along it or against it, or the hint is zero), the frame is interpolated (slerp along the
// short arc) between the frames at the times the view enters and leaves that cone, found when
// the rig is built (sampled 960 times a second of the shot, at least 4096 and at most 2^20
// times), so the camera turns
// smoothly through the vertical instead of flipping (a cone at the start or end of the shot
// holds the frame at its one boundary; a view inside the cone for the whole shot carries the
// up chosen at t = 0 along, projected off each new view direction). Details are in the cpp.
#pragma once

#include "animation/compose.h"
#include "animation/frames.h"
#include "animation/orientation_track.h"
#include "animation/path_motion.h"
#include "animation/scalar_track.h"
#include "animation/toric_path.h"
#include "portable/constants.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace animation {

// A subject of LookSpec::Mode::kCompose: a point, or a path moving with the camera's timing
// spec, and where it should appear on screen (animation/compose.h's normalised coordinates: x
// right, y up, [-1, 1], [0, 0] the centre), one (t, x, y) key (constant) or several (strictly
// increasing times, each coordinate Catmull-Rom in time as fov keys are).
struct Subject {
  glm::dvec3 point{0.0};
  std::optional<PathSpec> path;
  std::vector<glm::dvec3> screen_keys;  // (t, x, y)
};

struct LookSpec {
  enum class Mode { kFocus, kSecant, kTangent, kKeys, kCompose } mode = Mode::kTangent;
  glm::dvec3 target{0.0};               // kFocus, when no target_path
  std::optional<PathSpec> target_path;  // kFocus: a moving target
  double ahead = 1.0;                   // kSecant: metres of arc length, > 0
  // kKeys: times (s, strictly increasing) with camera-to-world quaternions, or Euler angles
  // (radians, in `order`) when quaternions is empty.
  std::vector<double> key_times;
  std::vector<glm::dquat> quaternions;
  std::vector<glm::dvec3> euler;
  EulerOrder order = EulerOrder::kXYZ;
  Interpolation interpolation = Interpolation::kSlerp;
  // kCompose: one or two subjects. One: the view that puts it on its screen position with the
  // up mode deciding the roll (compose_view), the fov as given. Two: orientation and fov solved
  // together (compose_two), the fov within fov_range (radians) nearest the given fov; the up mode
  // is not used (the two positions fix the roll).
  std::vector<Subject> subjects;
  glm::dvec2 fov_range{constants::kDegToRad * 1.0, constants::kDegToRad * 170.0};
};

struct UpSpec {
  enum class Mode { kWorld, kCurve, kFrenet, kRmf } mode = Mode::kWorld;
  glm::dvec3 vector{0.0, 1.0, 0.0};  // kWorld; also the start of kRmf and Frenet's last resort
  std::optional<PathSpec> path;      // kCurve
};

// A thin lens (depth of field). The aperture is a radius in metres or an f-number N (radius =
// focal length / (2 N), the focal length f = sensor_height / (2 tan(fov_y / 2)) at each
// instant, so zooming at a fixed f-number changes the aperture as a real lens does). The focus
// distance (metres along the view axis) is a value, or the distance to the focus point of
// LookSpec::Mode::kFocus ("target": autofocus). Values and keys (t, value) as ScalarTrack
// interpolates them; evaluated radii are clamped to >= 0, focus distances to >= 1e-6 m.
struct LensSpec {
  enum class Aperture { kNone, kRadius, kFStop } aperture = Aperture::kNone;
  std::vector<glm::dvec2> aperture_keys;  // (t, metres or f-number); one key: a constant
  bool focus_on_target = false;
  std::vector<glm::dvec2> focus_keys;     // (t, metres); unused with focus_on_target
  double sensor_height_m = 0.024;         // for f-numbers (and focal lengths, in scenes/)
};

struct RigSpec {
  PathSpec path;
  TimingSpec timing;
  // A toric path (animation/toric_path.h): when set, it gives the camera position at each time
  // and its keys the timing; path and timing are then not used. The distance (Pose::distance,
  // path_length, arc_length) is measured along a polyline through the toric positions at 240
  // uniform times a second (at least 256, at most 65536 in all), while positions and the
  // direction of travel are exact. Companion paths (a focus target_path, an up path, compose
  // subjects) move with companion_timing().
  std::optional<ToricSpec> toric;
  LookSpec look;
  UpSpec up;
  double fov_y_rad = constants::kDefaultFovYRad;  // 50 degrees; used when fov_keys is empty
  std::vector<glm::dvec2> fov_keys;         // (t, radians) keys, Catmull-Rom in time
  std::vector<glm::dvec2> roll_keys;        // (t, radians) keys, Catmull-Rom in time
  // > 0: an orthographic camera seeing this many metres from the bottom to the top of the
  // image (fov unused); 0: perspective.
  double ortho_height = 0.0;
  // Camera poses sampled over time (e.g. an animated glTF camera node, one sample per frame):
  // when set, pose(t) interpolates them (position linearly, orientation by slerp along the
  // shorter arc, distance along the polyline; held outside the sample times) and path, timing,
  // look, up and roll are not used. Times strictly increasing; orientations unit.
  struct Samples {
    std::vector<double> times;
    std::vector<glm::dvec3> positions;
    std::vector<glm::dquat> orientations;
  };
  std::optional<Samples> samples;
  LensSpec lens;
  double aspect = 16.0 / 9.0;  // image width / height: the screen positions of kCompose use it

  // The rules of the whole rig (pointers as in a shot file's camera block): path's and
  // timing's (timing with key_count(path) keys); a focus target_path and an up path follow
  // PathSpec's rules and, with key_times, pass through their points and have the camera path's
  // key count ("/look/target_path/points", "/up/path/points"); secant ahead > 0; a fov_y
  // without keys in (0, pi) radians; ortho_height >= 0. Samples, when set, replace path and
  // timing, which are then not checked. Compose: 1 or 2 subjects ("/look/subjects"), each a
  // point or a companion path with screen keys in [-1, 1] at increasing times
  // ("/look/subjects/i/screen"); two subjects at different screen positions; fov_range with
  // 0 < min < max < 180 degrees; no roll keys ("/roll_deg": the composition decides the roll); not
  // orthographic; aspect > 0. A toric path: its rules ("/path/..."); no secant look
  // ("/look/mode") and no Frenet or RMF up ("/up/mode"), which need a curve's arc length and
  // derivatives; with alpha from the screen, fov_y (or each fov key) within look.fov_range
  // ("/fov_y").
  SpecProblems validate() const;
  // The timing companion paths move with: `timing`, or for a toric path constant speed over its
  // keys' span (ToricSpec::subject_timing).
  TimingSpec companion_timing() const { return toric ? toric->subject_timing() : timing; }
};

// Camera state at one instant. orientation is camera-to-world; the camera looks down its -z.
struct Pose {
  double time = 0.0;      // seconds
  double distance = 0.0;  // metres of arc length travelled
  glm::dvec3 position{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
  double fov_y_rad = constants::kDefaultFovYRad;
  double ortho_height = 0.0;  // RigSpec::ortho_height (> 0: orthographic, metres)
  double aperture_radius = 0.0;  // metres; 0: a pinhole (LensSpec)
  double focus_distance = 0.0;   // metres along the view axis (when aperture_radius > 0)
  // kCompose: the largest distance of a subject from its wanted screen position (normalised
  // units; 0 when exact up to rounding, infinity with a subject behind the camera); 0 otherwise.
  double composition_error = 0.0;

  glm::dvec3 forward() const { return orientation * glm::dvec3(0.0, 0.0, -1.0); }
  glm::dvec3 up() const { return orientation * glm::dvec3(0.0, 1.0, 0.0); }
  glm::dvec3 right() const { return orientation * glm::dvec3(1.0, 0.0, 0.0); }
};

class CameraRig {
 public:
  explicit CameraRig(const RigSpec& spec);

  Pose pose(double t) const;
  double duration() const { return motion_.duration(); }
  double path_length() const { return motion_.arc_length().length(); }
  const ArcLength& arc_length() const { return motion_.arc_length(); }
  const Timing& timing() const { return motion_.timing(); }
  const RigSpec& spec() const { return spec_; }
  // The point the view aims at, at time t: the focus target (fixed or on target_path) of kFocus
  // or the look-ahead point of kSecant (nullopt for the other modes and sampled rigs); and the up
  // point of UpSpec::Mode::kCurve (nullopt otherwise). For plans of the shot.
  std::optional<glm::dvec3> look_point(double t) const;
  std::optional<glm::dvec3> up_point(double t) const;
  // kCompose: the number of subjects, and subject i (< subject_count()) at time t: where it is
  // and where it should appear on screen.
  std::size_t subject_count() const { return subjects_.size(); }
  glm::dvec3 subject_at(std::size_t i, double t) const;
  glm::dvec2 screen_at(std::size_t i, double t) const;
  // The toric path's motion (its subjects, coordinates and exact positions), or nullptr.
  const ToricMotion* toric() const { return toric_ ? &*toric_ : nullptr; }

 private:
  struct Cone {  // a time interval in which the view is within the degenerate cone of the up hint
    double t0, t1;
    bool has0, has1;
    glm::dquat q0, q1;
  };
  // Where the camera is at t: distance s, curve parameter u (of the polyline for a toric path)
  // and the position (exact for a toric path).
  struct Place {
    double s, u;
    glm::dvec3 position;
  };
  Place place(double t) const;
  glm::dvec3 secant_point(double s) const;
  // View direction and up hint at t (before the degenerate-cone handling and roll).
  void view_and_hint(double t, double s, double u, const glm::dvec3& position, glm::dvec3& view, glm::dvec3& hint) const;
  glm::dquat frame(double t, double s, double u, const glm::dvec3& position) const;
  void find_cones();
  void carry_up(int samples);

  RigSpec spec_;
  std::optional<ToricMotion> toric_;  // before motion_, which samples it
  PathMotion motion_;
  std::optional<PathMotion> target_, up_curve_;
  std::optional<FrenetFrames> frenet_;
  std::optional<RotationMinimizingFrames> rmf_;
  OrientationTrack keys_;
  // kCompose: each subject's motion (when it has a path) and screen tracks.
  struct SubjectTrack {
    std::optional<PathMotion> path;
    ScalarTrack x, y;
  };
  std::vector<SubjectTrack> subjects_;
  void compose(Pose& p, double s, double u) const;  // two subjects: orientation and fov
  double composition_error(const Pose& p) const;
  void lens(Pose& p) const;  // aperture and focus at p.time (p's other fields set)
  ScalarTrack roll_, fov_, aperture_, focus_;
  std::vector<Cone> cones_;
  // Up hints at samples + 1 uniform times over [0, duration] (carry_up), used instead of the
  // up hint when the view is inside its degenerate cone for the whole shot; else empty.
  std::vector<glm::dvec3> carried_up_;
  std::vector<double> sample_distance_;  // polyline distance at each of spec_.samples
};

}  // namespace animation
