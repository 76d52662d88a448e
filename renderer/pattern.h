// renderer/pattern.h: the base colour of the procedural patterns (scene_desc.h's Pattern) at a
// surface point. Shared by the renderer's shading and the scenes' pattern baking, which must
// give the same colours; pattern_uniform lets the shading's 3 x 3 filter skip footprints that
// lie in one region of constant colour.
#pragma once

#include "renderer/portable_math.h"
#include "renderer/sampler.h"
#include "renderer/scene_desc.h"

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace renderer {

inline float pattern_fract(float x) { return x - floor_exact(x); }

// A window's glass colour, varied by a hash of its cell (the floors of the cell coordinates
// across, up and the wall's depth coordinate) so facades are not uniform. Cell indices as
// unsigned before multiplying: wrap-around is defined.
inline glm::vec3 window_glass(const Material& m, float across, float up, float depth) {
  auto cell_index = [](float x) { return static_cast<std::uint32_t>(static_cast<int>(floor_exact(x))); };
  const std::uint32_t cell = hash32(cell_index(across) * 73856093u ^ cell_index(up) * 19349663u ^ cell_index(depth) * 83492791u);
  const float k = 0.6f + 0.8f * static_cast<float>(cell & 0xffu) / 255.0f;
  return glm::clamp(m.secondary_color * k, 0.0f, 1.0f);
}

// Base colour at a surface point with world position p and unit shading normal n (patterns
// applied): kSolid the base colour; kGrid lines of line_width every `scale` metres in x and z;
// kWindows, on walls (|n.y| <= 0.5) above the first storey, windows in cells of scale x scale_y
// metres, each window's glass colour varied by a hash of its cell. Inline, so the shading's
// 3 x 3 filter (shading.cpp) runs without calls and does what does not depend on p (the
// pattern, the wall test on n, the cell sizes) once.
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
      return window_glass(m, cx, cy, std::abs(n.x) > std::abs(n.z) ? p.x : p.z);
    }
  }
  return m.base_color;
}

// Where the points p + a u + b v (|a|, |b| <= 1/3, as the shading's 3 x 3 filter places them)
// certainly lie in one region of surface_albedo's constant colour: each coordinate's range of
// values over the points (widened well past their rounding; every later step is monotone, so
// the bounds bound the computed values) within one cell and one side of each of its edges. Then
// all nine have one colour, returned. Empty where they may not (evaluate the points), also for
// non-finite input.
struct PatternSpan {
  float lo, hi;          // bounds on a pattern coordinate over the points, after `to`
  float cell_lo, cell_hi;  // their floors
  bool one_cell() const { return cell_lo == cell_hi; }
  // Every point's fraction within its cell in [a, b], or below a; or every one outside [a, b]
  // (one cell, or across one cell edge from above b to below a).
  bool all_in(float a, float b) const { return one_cell() && lo - cell_lo >= a && hi - cell_hi <= b; }
  bool all_below(float a) const { return one_cell() && hi - cell_hi < a; }
  bool all_out(float a, float b) const {
    const float flo = lo - cell_lo, fhi = hi - cell_hi;
    if (one_cell()) return fhi < a || flo > b;
    return cell_hi == cell_lo + 1.0f && flo > b && fhi < a;
  }
};
template <class To>
PatternSpan pattern_span(float p, float u, float v, To to) {
  const float e = (std::abs(u) + std::abs(v)) * (1.0f / 3.0f + 1e-6f) + (std::abs(p) + std::abs(u) + std::abs(v)) * 1e-6f;
  const float lo = to(p - e), hi = to(p + e);
  return {lo, hi, floor_exact(lo), floor_exact(hi)};
}
inline std::optional<glm::vec3> pattern_uniform(const Material& m, const glm::vec3& p, const glm::vec3& u, const glm::vec3& v,
                                                const glm::vec3& n) {
  auto same = [](float x) { return x; };
  switch (m.pattern) {
    case Pattern::kSolid: return m.base_color;
    case Pattern::kGrid: {
      const float s = std::max(m.scale, 1e-6f), w = m.line_width / s;
      const float h = 0.5f * w;
      auto to = [&](float x) { return (x - m.offset) / s + h; };
      const PatternSpan x = pattern_span(p.x, u.x, v.x, to), z = pattern_span(p.z, u.z, v.z, to);
      if (x.all_in(w, 2.0f) && z.all_in(w, 2.0f)) return m.base_color;  // no line
      if (x.all_below(w) || z.all_below(w)) return m.secondary_color;   // all on one
      return std::nullopt;
    }
    case Pattern::kWindows: {
      if (std::abs(n.y) > 0.5f) return m.base_color;
      const bool across_x = std::abs(n.x) > std::abs(n.z);
      const float sx = std::max(m.scale, 1e-6f), sy = std::max(m.scale_y, 1e-6f);
      const PatternSpan cx = across_x ? pattern_span(p.z, u.z, v.z, [&](float x) { return x / sx; })
                                      : pattern_span(p.x, u.x, v.x, [&](float x) { return x / sx; });
      const PatternSpan cy = pattern_span(p.y, u.y, v.y, [&](float y) { return y / sy; });
      const PatternSpan depth = across_x ? pattern_span(p.x, u.x, v.x, same) : pattern_span(p.z, u.z, v.z, same);
      const float margin = 0.5f * (1.0f - std::clamp(m.line_width, 0.0f, 1.0f));
      if (cy.hi < 1.0f || cx.all_out(margin, 1.0f - margin) || cy.all_out(0.3f, 0.85f)) return m.base_color;  // all wall
      if (cy.lo >= 1.0f && cx.all_in(margin, 1.0f - margin) && cy.all_in(0.3f, 0.85f) && depth.one_cell()) {
        return window_glass(m, cx.lo, cy.lo, depth.lo);  // one window (every point's cells are the bounds')
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace renderer
