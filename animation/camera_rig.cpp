#include "animation/camera_rig.h"

#include "animation/rotation.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace animation {

Curve make_curve(const PathSpec& spec) {
  switch (spec.type) {
    case PathType::kLinear: return Curve::linear(spec.points, spec.closed);
    case PathType::kCatmullRom: return Curve::catmull_rom(spec.points, spec.alpha, spec.closed);
  }
  return Curve::linear(spec.points, spec.closed);
}

CameraRig::CameraRig(const RigSpec& spec)
    : spec_(spec), arc_(make_curve(spec.path)), timing_(spec.timing) {}

Pose CameraRig::pose(double t) const {
  Pose p;
  p.time = t;
  p.distance = timing_.fraction(t) * arc_.length();
  const double u = arc_.param_at_distance(p.distance);
  const Curve& c = arc_.curve();
  p.position = c.position(u);
  p.fov_y_rad = spec_.fov_y_rad;

  glm::dvec3 travel = c.derivative(u);
  if (!(glm::length(travel) > 0.0)) travel = glm::dvec3(0.0, 0.0, -1.0);
  glm::dvec3 view = travel;
  if (spec_.look.mode == LookSpec::Mode::kFocus) {
    const glm::dvec3 to_target = spec_.look.target - p.position;
    const double scale = std::max({1.0, glm::length(spec_.look.target), glm::length(p.position)});
    if (glm::length(to_target) > 1e-12 * scale) view = to_target;
  }
  p.orientation = look_rotation(view, spec_.up.vector);
  return p;
}

}  // namespace animation
