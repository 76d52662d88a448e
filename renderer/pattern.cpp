#include "renderer/pattern.h"

#include "renderer/sampler.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace renderer {
namespace {

float fract(float x) { return x - std::floor(x); }

}  // namespace

glm::vec3 surface_albedo(const Material& m, const glm::vec3& p, const glm::vec3& n) {
  switch (m.pattern) {
    case Pattern::kSolid: return m.base_color;
    case Pattern::kGrid: {
      const float s = std::max(m.scale, 1e-6f), w = m.line_width / s;
      const float h = 0.5f * w;
      const float fx = fract((p.x - m.offset) / s + h), fz = fract((p.z - m.offset) / s + h);
      const bool line = fx < w || fz < w;
      return line ? m.secondary_color : m.base_color;
    }
    case Pattern::kWindows: {
      if (std::abs(n.y) > 0.5f) return m.base_color;  // roofs and floors
      const float h = std::abs(n.x) > std::abs(n.z) ? p.z : p.x;
      const float cx = h / std::max(m.scale, 1e-6f), cy = p.y / std::max(m.scale_y, 1e-6f);
      const float fx = fract(cx), fy = fract(cy);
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
