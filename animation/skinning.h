// animation/skinning.h: linear blend skinning (glTF 2.0 skins).
//
//   animation::SkinWeights w = animation::SkinWeights::from_sets(nv, joints, weights);  // JOINTS_n / WEIGHTS_n
//   std::vector<glm::dmat4> m = ...;   // per joint: jointWorld x inverseBind, then the fallback
//   animation::skin(w, m, rest_positions, rest_normals, rest_tangents, out);
//
// Each vertex is moved by the weighted sum of its joints' matrices, M_v = sum_k w_k M[j_k]:
// p' = M_v p, normals n' = cof(M_v) n = det(M_v) M_v^-T n (normalised; the cofactor keeps a
// normal on the side the winding says, also where M_v mirrors), tangents t' = M_v t
// (normalised, handedness w times the sign of det M_v). Weights are normalised per vertex to
// sum to 1 (glTF: they "should" sum to 1; exporters round); a vertex whose weights are all zero
// (or negative / non-finite: dropped) uses the fallback matrix, the last entry of the matrix
// list (the skinned mesh node's world matrix: where an unskinned vertex would be).
// Pure maths: double accumulation, float in and out; every vertex a pure function of its own
// inputs (bit-identical for any chunking or thread count).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace animation {

struct SkinWeights {
  // Vertex v's influences are entries [offsets[v], offsets[v + 1]): a joint slot (index into the
  // matrix list) and its normalised weight. A vertex without influences uses the fallback.
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;

  std::size_t vertices() const { return offsets.size() - 1; }
  // From glTF's sets: joints[s] and weights[s] hold 4 values per vertex for set s (JOINTS_s,
  // WEIGHTS_s). Influences with weight <= 0 (or not finite) are dropped; the rest are divided by
  // their sum; equal joints of one vertex are merged. Joint values are taken as given (the
  // caller checks them against the skin's joint count).
  static SkinWeights from_sets(std::size_t vertex_count, std::span<const std::vector<std::uint32_t>> joints,
                               std::span<const std::vector<float>> weights);
};

// The skinned vertices. `matrices` has one entry per joint slot plus the fallback last.
// normals and tangents may be empty (then their outputs stay empty); otherwise one per vertex.
struct SkinnedVertices {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> tangents;
};
void skin(const SkinWeights& w, std::span<const glm::dmat4> matrices, std::span<const glm::vec3> positions,
          std::span<const glm::vec3> normals, std::span<const glm::vec4> tangents, SkinnedVertices& out);
// One range of vertices [begin, end) of skin(): `out` must already be sized (for parallel chunks).
void skin_range(const SkinWeights& w, std::span<const glm::dmat4> matrices, std::span<const glm::vec3> positions,
                std::span<const glm::vec3> normals, std::span<const glm::vec4> tangents, std::size_t begin, std::size_t end,
                SkinnedVertices& out);

// cof(A) for the linear part of A: columns (a1 x a2, a2 x a0, a0 x a1), i.e. det(A) A^-T.
glm::dmat3 cofactor(const glm::dmat3& a);

}  // namespace animation
