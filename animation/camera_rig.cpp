#include "animation/camera_rig.h"

#include "animation/rotation.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace animation {

Curve make_curve(const PathSpec& spec) {
  switch (spec.type) {
    case PathType::kLinear: return Curve::linear(spec.points, spec.closed);
    case PathType::kCatmullRom: return Curve::catmull_rom(spec.points, spec.alpha, spec.closed);
    case PathType::kKochanekBartels: return Curve::kochanek_bartels(spec.points, spec.tcb, spec.closed);
    case PathType::kBSpline:
      return spec.interpolate ? Curve::bspline_interpolating(spec.points, spec.closed)
                              : Curve::bspline_approximating(spec.points, spec.closed);
    case PathType::kBezier: return Curve::bezier(spec.points, spec.closed);
  }
  return Curve::linear(spec.points, spec.closed);
}

bool passes_through_points(const PathSpec& spec) { return !(spec.type == PathType::kBSpline && !spec.interpolate); }

std::size_t key_count(const PathSpec& spec) {
  const std::size_t n = spec.points.size();
  if (spec.type == PathType::kBezier) return spec.closed ? n / 3 + 1 : (n >= 1 ? (n - 1) / 3 + 1 : 0);
  return n + (spec.closed ? 1 : 0);
}

Timing CameraRig::make_timing(const RigSpec& spec, const ArcLength& arc, std::vector<double>& key_distances) {
  key_distances.clear();
  for (double u : arc.curve().key_params()) {
    key_distances.push_back(std::max(arc.distance_at_param(u), key_distances.empty() ? 0.0 : key_distances.back()));
  }
  return Timing(spec.timing, arc.length(), key_distances);
}

CameraRig::CameraRig(const RigSpec& spec)
    : spec_(spec), arc_(make_curve(spec.path), spec.path.arc_length), timing_(make_timing(spec_, arc_, key_s_)) {}

double CameraRig::param_at(double distance) const {
  // Exactly on a key (as key_times timing gives at key times): its parameter, exactly.
  const auto it = std::lower_bound(key_s_.begin(), key_s_.end(), distance);
  if (it != key_s_.end() && *it == distance) {
    return arc_.curve().key_params()[static_cast<std::size_t>(it - key_s_.begin())];
  }
  return arc_.param_at_distance(distance);
}

Pose CameraRig::pose(double t) const {
  Pose p;
  p.time = t;
  p.distance = timing_.distance(t);
  const double u = param_at(p.distance);
  const Curve& c = arc_.curve();
  p.position = c.position(u);
  p.fov_y_rad = spec_.fov_y_rad;

  glm::dvec3 view = c.tangent(u);
  if (spec_.look.mode == LookSpec::Mode::kFocus) {
    const glm::dvec3 to_target = spec_.look.target - p.position;
    const double scale = std::max({1.0, glm::length(spec_.look.target), glm::length(p.position)});
    if (glm::length(to_target) > 1e-12 * scale) view = to_target;
  }
  p.orientation = look_rotation(view, spec_.up.vector);
  return p;
}

}  // namespace animation
