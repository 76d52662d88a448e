#include "scenes/mesh_builder.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace scenes {
namespace {

constexpr float kPi = constants::kPiF;

std::uint32_t add_vertex(renderer::Mesh& m, const glm::vec3& p, const glm::vec3& n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

void add_quad(renderer::Mesh& m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
              const glm::vec3& n) {
  const std::uint32_t i = add_vertex(m, a, n), j = add_vertex(m, b, n), k = add_vertex(m, c, n),
                      l = add_vertex(m, d, n);
  m.triangles.push_back({i, j, k});
  m.triangles.push_back({i, k, l});
}

}  // namespace

void add_box(renderer::Mesh& m, const glm::vec3& lo, const glm::vec3& hi, bool bottom) {
  const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                          {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  add_quad(m, p[4], p[5], p[6], p[7], {0, 0, 1});   // +z
  add_quad(m, p[1], p[0], p[3], p[2], {0, 0, -1});  // -z
  add_quad(m, p[5], p[1], p[2], p[6], {1, 0, 0});   // +x
  add_quad(m, p[0], p[4], p[7], p[3], {-1, 0, 0});  // -x
  add_quad(m, p[7], p[6], p[2], p[3], {0, 1, 0});   // +y
  if (bottom) add_quad(m, p[0], p[1], p[5], p[4], {0, -1, 0});
}

void add_sphere(renderer::Mesh& m, const glm::vec3& centre, float radius, int segments, int rings) {
  segments = std::max(segments, 3);
  rings = std::max(rings, 2);
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 n(portable::sin(theta) * portable::cos(phi), portable::cos(theta), -portable::sin(theta) * portable::sin(phi));
      add_vertex(m, centre + radius * n, n);
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = base + static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(s);
      const std::uint32_t b = a + row;
      if (r != 0) m.triangles.push_back({a, b, a + 1});
      if (r != rings - 1) m.triangles.push_back({a + 1, b, b + 1});
    }
  }
}

void add_icosphere(renderer::Mesh& m, const glm::vec3& centre, float radius, int level) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                               {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < std::clamp(level, 0, 7); ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      const auto id = static_cast<std::uint32_t>(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<glm::uvec3> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const std::uint32_t a = midpoint(tri.x, tri.y), b = midpoint(tri.y, tri.z), c = midpoint(tri.z, tri.x);
      next.push_back({tri.x, a, c});
      next.push_back({tri.y, b, a});
      next.push_back({tri.z, c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const auto& n : v) add_vertex(m, centre + radius * n, n);
  for (const auto& tri : f) m.triangles.push_back(tri + glm::uvec3(base));
}

void add_cylinder(renderer::Mesh& m, const glm::vec3& base, float radius, float height, int segments) {
  segments = std::max(segments, 3);
  const auto first = static_cast<std::uint32_t>(m.positions.size());
  for (int s = 0; s <= segments; ++s) {
    const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
    const glm::vec3 n(portable::cos(phi), 0.0f, -portable::sin(phi));
    add_vertex(m, base + radius * n, n);
    add_vertex(m, base + radius * n + glm::vec3(0, height, 0), n);
  }
  for (int s = 0; s < segments; ++s) {
    const std::uint32_t a = first + 2u * static_cast<std::uint32_t>(s);
    m.triangles.push_back({a, a + 2, a + 1});
    m.triangles.push_back({a + 1, a + 2, a + 3});
  }
  const glm::vec3 top = base + glm::vec3(0, height, 0);
  const std::uint32_t c = add_vertex(m, top, {0, 1, 0});
  const auto ring = static_cast<std::uint32_t>(m.positions.size());
  for (int s = 0; s <= segments; ++s) {
    const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
    add_vertex(m, top + radius * glm::vec3(portable::cos(phi), 0.0f, -portable::sin(phi)), {0, 1, 0});
  }
  for (int s = 0; s < segments; ++s) {
    const std::uint32_t a = ring + static_cast<std::uint32_t>(s);
    m.triangles.push_back({c, a, a + 1});
  }
}

}  // namespace scenes
