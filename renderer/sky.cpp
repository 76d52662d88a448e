#include "renderer/sky.h"
#include "portable/math.h"

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace renderer {

SkyModel::SkyModel(const Sky& sky, const Sun& sun) : sky_(sky), sun_dir_(glm::normalize(sun.direction)) {
  const float m = std::max({sun.irradiance.x, sun.irradiance.y, sun.irradiance.z, 1e-6f});
  glow_tint_ = sun.irradiance / m;
  cos_radius_ = portable::cos(std::max(sun.angular_radius_rad, 1e-4f));
  disc_ = sun.irradiance / (2.0f * std::numbers::pi_v<float> * (1.0f - cos_radius_));
}

glm::vec3 SkyModel::radiance(const glm::vec3& dir) const {
  const Sky& sky = sky_;
  if (sky.type == Sky::Type::kConstant) return sky.constant;
  if (sky.type == Sky::Type::kEnvironment && sky.environment) {
    const float u = 0.5f + portable::atan2(dir.x, -dir.z) / (2.0f * std::numbers::pi_v<float>);
    const float v = portable::acos(std::clamp(dir.y, -1.0f, 1.0f)) / std::numbers::pi_v<float>;
    return glm::vec3(sky.environment->sample({u, v}, 0.0f)) * sky.intensity;
  }
  const float e = dir.y;
  glm::vec3 base;
  if (e >= 0.0f) {
    base = glm::mix(sky.horizon, sky.zenith, std::sqrt(std::min(e, 1.0f)));
  } else {
    base = glm::mix(sky.horizon, sky.ground, std::min(-e * 8.0f, 1.0f));
  }
  const float c = std::max(glm::dot(sun_dir_, dir), 0.0f);
  // The glow scales with the horizon's brightness and takes the sun's tint: a black sky has none.
  // c^48 and c^6 by multiplication (no libm pow: the same bits on every CPU, and cheaper).
  const float c2 = c * c, c6 = c2 * c2 * c2, c12 = c6 * c6, c24 = c12 * c12, c48 = c24 * c24;
  const float glow = 0.6f * c48 + 0.15f * c6;
  return base + glow * sky.horizon * glow_tint_ * (e > -0.05f ? 1.0f : 0.0f);
}

glm::vec3 SkyModel::background(const glm::vec3& dir) const {
  glm::vec3 l = radiance(dir);
  if (glm::dot(sun_dir_, dir) >= cos_radius_) l += disc_;
  return l;
}

glm::vec3 sky_radiance(const Sky& sky, const Sun& sun, const glm::vec3& dir) { return SkyModel(sky, sun).radiance(dir); }

glm::vec3 background_radiance(const Sky& sky, const Sun& sun, const glm::vec3& dir) { return SkyModel(sky, sun).background(dir); }

}  // namespace renderer
