#include "animation/blend.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace animation {

WeightTrack::WeightTrack(std::vector<WeightKey> keys) {
  std::size_t n = 0;
  for (const WeightKey& k : keys) n = std::max(n, k.w.size());
  for (WeightKey& k : keys) {
    if (!keys_.empty() && (!(k.t > keys_.back().t) || k.w.size() != keys_.front().w.size())) continue;
    keys_.push_back(std::move(k));
  }
  if (!keys_.empty()) n = keys_.front().w.size();
  tracks_.reserve(n);
  std::vector<glm::dvec2> comp(keys_.size());
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < keys_.size(); ++i) comp[i] = {keys_[i].t, keys_[i].w[j]};
    tracks_.emplace_back(std::span<const glm::dvec2>(comp));
  }
}

std::vector<double> WeightTrack::value(double t) const {
  std::vector<double> w(tracks_.size());
  for (std::size_t j = 0; j < tracks_.size(); ++j) w[j] = tracks_[j].value(t);
  return w;
}

double base_weight(std::span<const double> weights) {
  double s = 0.0;
  for (double w : weights) s += w;
  return 1.0 - s;
}

namespace {

// out = base + sum_j w_j (v_j - (relative ? base : 0)); the shape count is the shorter list.
template <bool kRelative, bool kNormalise>
void combine(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> shapes, std::span<const double> weights,
             std::span<glm::vec3> out) {
  const std::size_t m = std::min(shapes.size(), weights.size());
  const std::size_t n = std::min(base.size(), out.size());
  std::vector<std::size_t> used;  // shapes that contribute: non-zero weight, long enough
  for (std::size_t j = 0; j < m; ++j) {
    if (weights[j] != 0.0 && shapes[j].size() >= n) used.push_back(j);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 b(base[i]);
    glm::dvec3 p = b;
    for (const std::size_t j : used) {
      const glm::dvec3 s(shapes[j][i]);
      p += weights[j] * (kRelative ? s - b : s);
    }
    if constexpr (kNormalise) {
      const double len2 = glm::dot(p, p);
      p = len2 > 0.0 && std::isfinite(len2) ? p * (1.0 / std::sqrt(len2)) : b;
    }
    out[i] = glm::vec3(p);
  }
}

}  // namespace

void apply_blendshapes(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> shapes,
                       std::span<const double> weights, std::span<glm::vec3> out) {
  combine<true, false>(base, shapes, weights, out);
}
void apply_blendshape_normals(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> shapes,
                              std::span<const double> weights, std::span<glm::vec3> out) {
  combine<true, true>(base, shapes, weights, out);
}
void apply_morph_deltas(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> deltas,
                        std::span<const double> weights, std::span<glm::vec3> out) {
  combine<false, false>(base, deltas, weights, out);
}
void apply_morph_normal_deltas(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> deltas,
                               std::span<const double> weights, std::span<glm::vec3> out) {
  combine<false, true>(base, deltas, weights, out);
}

}  // namespace animation
