// animation/path_motion.h: a path (PathSpec: its type, points and arc-length method), the curve
// it describes, and a point moving along it by arc length with a timing (PathMotion): the
// camera's path, a focus target's, an up curve's or a subject's.
//
//   animation::PathMotion m(spec, animation::TimingSpec::eased(4.0, animation::Ease::kSine));
//   glm::dvec3 p = m.position(1.5);   // pure and const: safe from any thread
#pragma once

#include "animation/arc_length.h"
#include "animation/curve.h"
#include "animation/spec_problem.h"
#include "animation/timing.h"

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

  // The rules (pointers relative to the path block): every coordinate within +-1e12 m
  // ("/points/i"); points ("/points"): linear, catmull-rom, kochanek-bartels and interpolating
  // bspline >= 2, approximating bspline >= 4 (closed >= 3), bezier 3k + 1 (closed 3k), k >= 1;
  // alpha in [0, 1]; tcb empty or one per point, each value in [-1, 1] ("/tcb/i/k"); and
  // arc_length's rules ("/arc_length/...").
  SpecProblems validate() const;
};

// The shot-file name of a path type: "linear", "catmull-rom", "kochanek-bartels", "bspline",
// "bezier".
const char* path_type_name(PathType type);

// Builds the curve a path spec describes.
Curve make_curve(const PathSpec& spec);
// Whether the path passes through its points (every type but an approximating B-spline), which
// key_times need.
bool passes_through_points(const PathSpec& spec);
// Number of key times a key_times timing needs for this path: one per point (open), one more for
// the return to the start (closed); bezier counts its on-curve points 0, 3, 6, ... only.
std::size_t key_count(const PathSpec& spec);

// The rules of a second path that moves with the camera's timing (a focus target_path, an up
// path), relative to that path: with key_times it passes through its points ("") and has the
// camera path's key count ("/points"). Its own PathSpec rules are checked by its validate().
SpecProblems validate_companion_path(const PathSpec& path, const TimingSpec& timing, const PathSpec& camera_path);

// A point moving along a path by arc length with a timing: the camera's path, a focus target's
// or an up curve's.
class PathMotion {
 public:
  PathMotion(const PathSpec& path, const TimingSpec& timing);
  double duration() const { return timing_.duration(); }
  // Distance at t and the curve parameter there (exact at keys of a key_times timing).
  double distance(double t) const { return timing_.distance(t); }
  double param_at(double distance) const;
  glm::dvec3 position(double t) const { return arc_.curve().position(param_at(distance(t))); }
  const ArcLength& arc_length() const { return arc_; }
  const Timing& timing() const { return timing_; }

 private:
  static Timing make_timing(const TimingSpec& spec, const ArcLength& arc, std::vector<double>& key_distances);
  ArcLength arc_;
  std::vector<double> key_s_;  // arc length of each key (non-decreasing), parallel to key_params()
  Timing timing_;
};

}  // namespace animation
