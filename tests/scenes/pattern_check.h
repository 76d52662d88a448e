// tests/scenes/pattern_check.h: whether a mesh with baked pattern uvs (scenes::PatternBaker,
// or such a mesh read back from glTF) shows the procedural material's colours.
#pragma once

#include "renderer/pattern.h"
#include "renderer/scene_desc.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>

namespace pattern_check {

struct Agreement {
  int compared = 0;               // samples where the pattern is constant around the point
  int samples = 0;
  std::set<std::tuple<float, float, float>> colours;  // distinct colours compared
  int mismatches = 0;             // compared samples whose texture colour differs
  std::string first_mismatch;
};

// Random points of every baked triangle: where surface_albedo is the same up to `delta` metres
// away along the face (checked every delta / 4), the texture at the interpolated uv must give
// that colour (lod 0, within `tolerance`).
inline Agreement compare(const renderer::Material& m, const renderer::Mesh& baked, const renderer::Texture& tex, int set, float delta,
                         float tolerance = 1e-4f) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const std::vector<glm::vec2>& uvs = set == 1 ? baked.uv1 : baked.uv0;
  Agreement r;
  for (const glm::uvec3& t : baked.triangles) {
    const glm::vec3 a = baked.positions[t.x], b = baked.positions[t.y], c = baked.positions[t.z];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    const glm::vec3 t1 = std::abs(n.y) < 0.99f ? glm::normalize(glm::cross(n, glm::vec3(0, 1, 0))) : glm::vec3(1, 0, 0);
    const glm::vec3 t2 = glm::cross(n, t1);
    for (int s = 0; s < 4; ++s) {
      float b1 = u01(rng), b2 = u01(rng);
      if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
      const float b0 = 1.0f - b1 - b2;
      const glm::vec3 p = b0 * a + b1 * b + b2 * c;
      const glm::vec3 want = renderer::surface_albedo(m, p, n);
      ++r.samples;
      bool steady = true;
      for (const glm::vec3& d : {t1, -t1, t2, -t2}) {
        for (float f : {0.25f, 0.5f, 0.75f, 1.0f}) steady = steady && renderer::surface_albedo(m, p + f * delta * d, n) == want;
      }
      if (!steady) continue;
      const glm::vec2 uv = b0 * uvs[t.x] + b1 * uvs[t.y] + b2 * uvs[t.z];
      const glm::vec3 got(tex.sample(uv, 0.0f));
      ++r.compared;
      r.colours.insert({want.r, want.g, want.b});
      if (glm::distance(got, want) > tolerance && r.mismatches++ == 0) {
        r.first_mismatch = "at (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
      }
    }
  }
  return r;
}

}  // namespace pattern_check
