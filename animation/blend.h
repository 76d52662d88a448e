// animation/blend.h: blendshapes (affine combinations of shapes) and glTF-style morph targets,
// with weight vectors keyed over time.
//
//   animation::WeightTrack w({{0.0, {0.0, 0.0}}, {1.0, {1.0, 0.0}}, {2.0, {0.0, 1.0}}});
//   std::vector<double> wt = w.value(t);
//   animation::apply_blendshapes(base, shapes, wt, out);   // out = B + sum_j w_j (S_j - B)
//
// Blendshapes: P = w0 B + sum_j w_j S_j with w0 = 1 - sum_j w_j, so the weights (base
// included) always sum to 1: an affine combination of the prototypes. Morph
// targets (glTF) store deltas D_j = S_j - B: P = B + sum_j w_j D_j, the same thing. Weights
// are not clamped: outside [0, 1] they extrapolate (w = 2 doubles the offset S - B, w = -1
// mirrors it through the base). Normals are combined the same way, then renormalised (a
// zero result keeps the base normal). Pure maths, float in and out, double accumulation.
#pragma once

#include "animation/scalar_track.h"

#include <glm/vec3.hpp>

#include <span>
#include <vector>

namespace animation {

// One key of a weight track: time (s) and one weight per shape.
struct WeightKey {
  double t = 0.0;
  std::vector<double> w{};
};

// Weight vector over time: each component interpolated by its own ScalarTrack (cubic Hermite
// with Catmull-Rom tangents for uneven times, clamped to the first / last key outside the
// keys). Keys must have strictly increasing times and equal lengths (scenes/ validates; a key
// whose time does not increase or whose length differs from the first key's is skipped).
class WeightTrack {
 public:
  WeightTrack() = default;
  explicit WeightTrack(std::vector<WeightKey> keys);

  std::size_t count() const { return tracks_.size(); }  // number of weights (shapes)
  const std::vector<WeightKey>& keys() const { return keys_; }
  std::vector<double> value(double t) const;
  bool animated() const { return keys_.size() > 1; }

 private:
  std::vector<WeightKey> keys_;
  std::vector<ScalarTrack> tracks_;
};

// The base's weight 1 - sum_j w_j.
double base_weight(std::span<const double> weights);

// out[i] = base[i] + sum_j weights[j] (shapes[j][i] - base[i]), for i < min(base, out sizes).
// out may be base itself (in place). Shapes shorter than that are ignored, and so are weights
// beyond shapes.size() and shapes beyond weights.size().
void apply_blendshapes(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> shapes,
                       std::span<const double> weights, std::span<glm::vec3> out);
// Same for normals, each result renormalised.
void apply_blendshape_normals(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> shapes,
                              std::span<const double> weights, std::span<glm::vec3> out);

// glTF morph targets: out[i] = base[i] + sum_j weights[j] deltas[j][i] (POSITION deltas).
// Same preconditions; out may be base.
void apply_morph_deltas(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> deltas,
                        std::span<const double> weights, std::span<glm::vec3> out);
// NORMAL deltas, each result renormalised.
void apply_morph_normal_deltas(std::span<const glm::vec3> base, std::span<const std::span<const glm::vec3>> deltas,
                               std::span<const double> weights, std::span<glm::vec3> out);

}  // namespace animation
