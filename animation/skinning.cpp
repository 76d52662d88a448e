#include "animation/skinning.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace animation {

SkinWeights SkinWeights::from_sets(std::size_t vertex_count, std::span<const std::vector<std::uint32_t>> joints,
                                   std::span<const std::vector<float>> weights) {
  SkinWeights w;
  w.offsets.reserve(vertex_count + 1);
  const std::size_t sets = std::min(joints.size(), weights.size());
  std::vector<std::pair<std::uint32_t, double>> v;
  for (std::size_t i = 0; i < vertex_count; ++i) {
    v.clear();
    double sum = 0.0;
    for (std::size_t s = 0; s < sets; ++s) {
      for (std::size_t c = 0; c < 4; ++c) {
        const std::size_t k = 4 * i + c;
        if (k >= joints[s].size() || k >= weights[s].size()) continue;
        const float wt = weights[s][k];
        if (!(wt > 0.0f) || !std::isfinite(wt)) continue;
        const std::uint32_t j = joints[s][k];
        auto same = std::find_if(v.begin(), v.end(), [&](const auto& e) { return e.first == j; });
        if (same != v.end()) same->second += wt;
        else v.emplace_back(j, wt);
        sum += wt;
      }
    }
    for (const auto& [j, wt] : v) {
      w.joints.push_back(static_cast<std::uint16_t>(j));
      w.weights.push_back(static_cast<float>(wt / sum));
    }
    w.offsets.push_back(static_cast<std::uint32_t>(w.joints.size()));
  }
  return w;
}

glm::dmat3 cofactor(const glm::dmat3& a) { return glm::dmat3(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1])); }

namespace {

glm::vec3 unit_or(const glm::dvec3& v, const glm::vec3& fallback) {
  const double l = glm::length(v);
  return l > 0.0 && std::isfinite(l) ? glm::vec3(v / l) : fallback;
}

}  // namespace

void skin_range(const SkinWeights& w, std::span<const glm::dmat4> matrices, std::span<const glm::vec3> positions,
                std::span<const glm::vec3> normals, std::span<const glm::vec4> tangents, std::size_t begin, std::size_t end,
                SkinnedVertices& out) {
  const glm::dmat4& fallback = matrices.back();
  for (std::size_t i = begin; i < end; ++i) {
    glm::dmat4 m(0.0);
    const std::uint32_t a = w.offsets[i], b = w.offsets[i + 1];
    if (a == b) m = fallback;
    for (std::uint32_t k = a; k < b; ++k) m += static_cast<double>(w.weights[k]) * matrices[w.joints[k]];
    out.positions[i] = glm::vec3(m * glm::dvec4(glm::dvec3(positions[i]), 1.0));
    const glm::dmat3 lin(m);
    if (!normals.empty()) out.normals[i] = unit_or(cofactor(lin) * glm::dvec3(normals[i]), normals[i]);
    if (!tangents.empty()) {
      const glm::vec4& t = tangents[i];
      const float hand = glm::determinant(lin) < 0.0 ? -t.w : t.w;
      out.tangents[i] = glm::vec4(unit_or(lin * glm::dvec3(t), glm::vec3(t)), hand);
    }
  }
}

void skin(const SkinWeights& w, std::span<const glm::dmat4> matrices, std::span<const glm::vec3> positions,
          std::span<const glm::vec3> normals, std::span<const glm::vec4> tangents, SkinnedVertices& out) {
  const std::size_t n = std::min(positions.size(), w.vertices());
  out.positions.resize(n);
  out.normals.resize(normals.empty() ? 0 : n);
  out.tangents.resize(tangents.empty() ? 0 : n);
  if (matrices.empty()) return;
  skin_range(w, matrices, positions, normals.empty() ? normals : normals.first(n), tangents.empty() ? tangents : tangents.first(n), 0, n, out);
}

}  // namespace animation
