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

}  // namespace renderer
