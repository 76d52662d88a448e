// renderer/pattern.h: the base colour of the procedural patterns (scene_desc.h's Pattern) at a
// surface point. Shared by the renderer's shading and the scenes' pattern baking, which must
// give the same colours.
#pragma once

#include "renderer/sampler.h"
#include "renderer/scene_desc.h"

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace renderer {

// Base colour at a surface point with world position p and unit shading normal n (patterns
// applied): kSolid the base colour; kGrid lines of line_width every `scale` metres in x and z;
// kWindows, on walls (|n.y| <= 0.5) above the first storey, windows in cells of scale x scale_y
// metres, each window's glass colour varied by a hash of its cell. Inline, so the shading's
// 3 x 3 filter (shading.cpp) runs without calls and does what does not depend on p (the
// pattern, the wall test on n, the cell sizes) once.
inline float pattern_fract(float x) { return x - std::floor(x); }
inline glm::vec3 surface_albedo(const Material& m, const glm::vec3& p, const glm::vec3& n) {
  switch (m.pattern) {
    case Pattern::kSolid: return m.base_color;
    case Pattern::kGrid: {
      const float s = std::max(m.scale, 1e-6f), w = m.line_width / s;
      const float h = 0.5f * w;
      const float fx = pattern_fract((p.x - m.offset) / s + h), fz = pattern_fract((p.z - m.offset) / s + h);
      const bool line = fx < w || fz < w;
      return line ? m.secondary_color : m.base_color;
    }
    case Pattern::kWindows: {
      if (std::abs(n.y) > 0.5f) return m.base_color;  // roofs and floors
      const float h = std::abs(n.x) > std::abs(n.z) ? p.z : p.x;
      const float cx = h / std::max(m.scale, 1e-6f), cy = p.y / std::max(m.scale_y, 1e-6f);
      const float fx = pattern_fract(cx), fy = pattern_fract(cy);
      const float margin = 0.5f * (1.0f - std::clamp(m.line_width, 0.0f, 1.0f));
      if (cy < 1.0f || fx < margin || fx > 1.0f - margin || fy < 0.3f || fy > 0.85f) return m.base_color;
      // Vary the glass per window so facades are not uniform.
      // Cell indices as unsigned before multiplying: wrap-around is defined (the same bits as before).
      auto cell_index = [](float x) { return static_cast<std::uint32_t>(static_cast<int>(std::floor(x))); };
      const std::uint32_t cell = hash32(cell_index(cx) * 73856093u ^ cell_index(cy) * 19349663u ^
                                        cell_index(std::abs(n.x) > std::abs(n.z) ? p.x : p.z) * 83492791u);
      const float k = 0.6f + 0.8f * static_cast<float>(cell & 0xffu) / 255.0f;
      return glm::clamp(m.secondary_color * k, 0.0f, 1.0f);
    }
  }
  return m.base_color;
}

}  // namespace renderer
