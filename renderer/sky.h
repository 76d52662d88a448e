// renderer/sky.h: radiance of the analytic sky and sun of a SceneDesc.
// Directions are world-space unit vectors; results are linear RGB radiance, finite and >= 0.
#pragma once

#include "renderer/scene_desc.h"

namespace renderer {

// Sky radiance seen along `dir`, excluding the sun's disc (the sun is sampled separately), but
// including a soft glow around it (proportional to the horizon radiance, tinted by the sun).
glm::vec3 sky_radiance(const Sky& sky, const Sun& sun, const glm::vec3& dir);

// What a camera ray that escapes sees: the sky plus the sun's disc (radiance irradiance /
// solid angle of the disc) when `dir` is within the sun's angular radius.
glm::vec3 background_radiance(const Sky& sky, const Sun& sun, const glm::vec3& dir);

// The two for many directions under one sky and sun (an integrator's frame): what depends on
// the sun alone (its unit direction, the glow's tint, the disc's radius and radiance) derived
// once; the same results as the functions above, bit for bit. Keeps a reference to `sky`,
// which must outlive it.
class SkyModel {
 public:
  SkyModel(const Sky& sky, const Sun& sun);
  glm::vec3 radiance(const glm::vec3& dir) const;    // sky_radiance
  glm::vec3 background(const glm::vec3& dir) const;  // background_radiance

 private:
  const Sky& sky_;
  glm::vec3 sun_dir_;     // normalize(sun.direction)
  glm::vec3 glow_tint_;   // sun.irradiance over its largest channel
  glm::vec3 disc_;        // the disc's radiance: irradiance over its solid angle
  float cos_radius_;      // cos of the disc's angular radius (at least 1e-4 rad)
};

}  // namespace renderer
