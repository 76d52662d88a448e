#include "animation/rotation.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/mat3x3.hpp>

#include <cmath>

namespace animation {

glm::dquat safe_normalize(const glm::dquat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(n > 0.0) || !std::isfinite(n)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return glm::dquat(q.w / n, q.x / n, q.y / n, q.z / n);
}

glm::dquat quat_from_basis(const glm::dvec3& x_axis, const glm::dvec3& y_axis, const glm::dvec3& z_axis) {
  glm::dmat3 m(1.0);
  m[0] = x_axis;
  m[1] = y_axis;
  m[2] = z_axis;
  return safe_normalize(glm::quat_cast(m));
}

glm::dquat look_rotation(const glm::dvec3& forward_in, const glm::dvec3& up_in) {
  const double fl = glm::length(forward_in);
  const glm::dvec3 f = fl > 0.0 && std::isfinite(fl) ? forward_in / fl : glm::dvec3(0.0, 0.0, -1.0);
  glm::dvec3 right = glm::cross(f, up_in);
  double rl = glm::length(right);
  if (!(rl > 1e-9 * std::max(1.0, glm::length(up_in))) || !std::isfinite(rl)) {
    // Up is parallel to forward: use the world axis least aligned with forward.
    const glm::dvec3 a = glm::abs(f);
    const glm::dvec3 axis = a.y <= a.x && a.y <= a.z ? glm::dvec3(0, 1, 0)
                            : a.z <= a.x             ? glm::dvec3(0, 0, 1)
                                                     : glm::dvec3(1, 0, 0);
    right = glm::cross(f, axis);
    rl = glm::length(right);
  }
  right /= rl;
  const glm::dvec3 up = glm::cross(right, f);
  return quat_from_basis(right, up, -f);
}

glm::dquat quat_from_xyzw(const std::array<double, 4>& v) {
  return safe_normalize(glm::dquat(v[3], v[0], v[1], v[2]));
}

std::array<double, 4> quat_to_xyzw(const glm::dquat& q) { return {q.x, q.y, q.z, q.w}; }

}  // namespace animation
