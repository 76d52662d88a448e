#include "renderer/camera.h"

#include "renderer/portable_math.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace renderer {

Camera::Camera(const glm::dvec3& position, const glm::dquat& orientation, double fov_y_rad, int width, int height)
    : position_(position), orientation_(glm::normalize(orientation)), width_(std::max(width, 1)),
      height_(std::max(height, 1)) {
  fov_y_rad = std::clamp(fov_y_rad, constants::kMinFovYRad, constants::kMaxFovYRad);
  tan_half_y_ = portable::tan(0.5 * fov_y_rad);
  aspect_ = static_cast<double>(width_) / static_cast<double>(height_);
  const glm::dvec3 right = orientation_ * glm::dvec3(1, 0, 0);
  const glm::dvec3 up = orientation_ * glm::dvec3(0, 1, 0);
  const glm::dvec3 forward = orientation_ * glm::dvec3(0, 0, -1);
  const double tx = tan_half_y_ * aspect_, ty = tan_half_y_;
  du_ = glm::vec3(right * (2.0 * tx / width_));
  dv_ = glm::vec3(-up * (2.0 * ty / height_));
  d0_ = glm::vec3(forward - right * tx + up * ty);
  forward_ = glm::vec3(forward);
  right_ = glm::vec3(right);
  up_ = glm::vec3(up);
}

void Camera::set_lens(double aperture_radius, double focus_distance) {
  const bool ok = std::isfinite(aperture_radius) && aperture_radius > 0.0 && std::isfinite(focus_distance) && focus_distance > 0.0;
  lens_radius_ = ok ? aperture_radius : 0.0;
  focus_distance_ = ok ? focus_distance : 0.0;
}

void Camera::ray(float x, float y, float u1, float u2, glm::vec3& o, glm::vec3& d) const {
  if (ortho_ || lens_radius_ == 0.0) {
    o = origin(x, y);
    d = direction(x, y);
    return;
  }
  // Concentric map of [0, 1)^2 onto the unit disc (Shirley and Chiu 1997).
  const float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
  float r = 0.0f, turns = 0.0f;  // the angle in turns (1 = 2 pi)
  if (a != 0.0f || b != 0.0f) {
    if (std::abs(a) > std::abs(b)) r = a, turns = 0.125f * (b / a);
    else r = b, turns = 0.25f - 0.125f * (a / b);
  }
  float sin_phi, cos_phi;
  sincos_turns(turns, sin_phi, cos_phi);
  const glm::vec3 lens = static_cast<float>(lens_radius_) * r * (cos_phi * right_ + sin_phi * up_);
  // The pinhole direction has a forward component of exactly 1: it reaches the plane of focus
  // after focus_distance.
  const glm::vec3 focus = static_cast<float>(focus_distance_) * (x * du_ + y * dv_ + d0_);
  o = glm::vec3(position_) + lens;
  d = glm::normalize(focus - lens);
}

Camera Camera::orthographic(const glm::dvec3& position, const glm::dquat& orientation, double height_m, int width, int height) {
  Camera c(position, orientation, 0.5, width, height);
  c.ortho_ = true;
  c.tan_half_y_ = 0.0;
  c.half_height_ = 0.5 * std::max(height_m, 1e-9);
  const glm::dvec3 right = c.orientation_ * glm::dvec3(1, 0, 0);
  const glm::dvec3 up = c.orientation_ * glm::dvec3(0, 1, 0);
  const double hx = c.half_height_ * c.aspect_, hy = c.half_height_;
  c.du_ = glm::vec3(right * (2.0 * hx / c.width_));
  c.dv_ = glm::vec3(-up * (2.0 * hy / c.height_));
  c.d0_ = glm::vec3(position - right * hx + up * hy);
  return c;
}

glm::vec3 Camera::origin(float x, float y) const { return ortho_ ? x * du_ + y * dv_ + d0_ : glm::vec3(position_); }

glm::vec3 Camera::direction(float x, float y) const { return ortho_ ? forward_ : glm::normalize(x * du_ + y * dv_ + d0_); }

glm::dmat4 Camera::camera_from_world() const {
  const glm::dmat4 world_from_camera = glm::translate(glm::dmat4(1.0), position_) * glm::mat4_cast(orientation_);
  return glm::inverse(world_from_camera);
}

glm::dmat4 Camera::ndc_from_world() const {
  if (ortho_) {
    // Affine: x_ndc = 0.5 x / (h aspect) + 0.5, y_ndc = -0.5 y / h + 0.5, z_ndc = z, w = 1.
    glm::dmat4 o(0.0);
    o[0][0] = 0.5 / (half_height_ * aspect_);
    o[3][0] = 0.5;
    o[1][1] = -0.5 / half_height_;
    o[3][1] = 0.5;
    o[2][2] = 1.0;
    o[3][3] = 1.0;
    return o * camera_from_world();
  }
  // Rows (math notation) of the projective map from camera space, w = -z:
  //   x_ndc w = 0.5 x / (tan_y aspect) + 0.5 (-z)
  //   y_ndc w = -0.5 y / tan_y + 0.5 (-z)
  //   z_ndc w = 1,  w = -z
  glm::dmat4 p(0.0);  // column-major: p[col][row]
  p[0][0] = 0.5 / (tan_half_y_ * aspect_);
  p[2][0] = -0.5;
  p[1][1] = -0.5 / tan_half_y_;
  p[2][1] = -0.5;
  p[3][2] = 1.0;
  p[2][3] = -1.0;
  return p * camera_from_world();
}

std::optional<glm::dvec2> Camera::project(const glm::dvec3& world) const {
  const glm::dvec4 c = camera_from_world() * glm::dvec4(world, 1.0);
  if (ortho_) {
    if (!(c.z <= 0.0)) return std::nullopt;
    return glm::dvec2((c.x / (half_height_ * aspect_) + 1.0) * 0.5 * width_, (1.0 - c.y / half_height_) * 0.5 * height_);
  }
  if (!(c.z < 0.0)) return std::nullopt;
  const double sx = c.x / (-c.z) / (tan_half_y_ * aspect_);
  const double sy = c.y / (-c.z) / tan_half_y_;
  return glm::dvec2((sx + 1.0) * 0.5 * width_, (1.0 - sy) * 0.5 * height_);
}

}  // namespace renderer
