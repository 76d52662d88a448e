#include "animation/skinning.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace animation {
namespace {

TEST(Skinning, WeightsAreNormalisedMergedAndZeroOnesDropped) {
  // Vertex 0: joints 1 and 2 at 0.3 / 0.3 (sum 0.6: normalised to 0.5 / 0.5); vertex 1: joint 0
  // twice in two sets (merged); vertex 2: all zero or negative (no influence: the fallback).
  const std::vector<std::vector<std::uint32_t>> joints = {{1, 2, 0, 0, 0, 3, 0, 0, 4, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  const std::vector<std::vector<float>> weights = {{0.3f, 0.3f, 0, 0, 0.5f, 0.25f, 0, 0, -1.0f, 0, 0, 0}, {0, 0, 0, 0, 0.25f, 0, 0, 0, 0, 0, 0, 0}};
  const SkinWeights w = SkinWeights::from_sets(3, joints, weights);
  ASSERT_EQ(w.vertices(), 3u);
  ASSERT_EQ(w.offsets, (std::vector<std::uint32_t>{0, 2, 4, 4}));
  EXPECT_EQ(w.joints, (std::vector<std::uint16_t>{1, 2, 0, 3}));
  EXPECT_FLOAT_EQ(w.weights[0], 0.5f);
  EXPECT_FLOAT_EQ(w.weights[1], 0.5f);
  EXPECT_FLOAT_EQ(w.weights[2], 0.75f);  // 0.5 + 0.25 of joint 0, over 1.0
  EXPECT_FLOAT_EQ(w.weights[3], 0.25f);
}

TEST(Skinning, PositionsBlendTheJointMatricesAndUnweightedVerticesFollowTheFallback) {
  const std::vector<std::vector<std::uint32_t>> joints = {{0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  const std::vector<std::vector<float>> weights = {{0.25f, 0.75f, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}};
  const SkinWeights w = SkinWeights::from_sets(3, joints, weights);
  const std::vector<glm::dmat4> m = {glm::translate(glm::dmat4(1.0), {4, 0, 0}), glm::translate(glm::dmat4(1.0), {0, 8, 0}),
                                     glm::translate(glm::dmat4(1.0), {0, 0, -2})};  // fallback last
  const std::vector<glm::vec3> p = {{1, 1, 1}, {0, 0, 0}, {5, 5, 5}};
  SkinnedVertices out;
  skin(w, m, p, {}, {}, out);
  EXPECT_EQ(out.positions[0], glm::vec3(2, 7, 1));  // 0.25 (5, 1, 1) + 0.75 (1, 9, 1)
  EXPECT_EQ(out.positions[1], glm::vec3(4, 0, 0));
  EXPECT_EQ(out.positions[2], glm::vec3(5, 5, 3));
  EXPECT_TRUE(out.normals.empty());
}

TEST(Skinning, NormalsUseTheCofactorAndTangentsTheMatrixWithHandednessUnderMirroring) {
  const SkinWeights w = SkinWeights::from_sets(1, std::vector<std::vector<std::uint32_t>>{{0, 0, 0, 0}}, std::vector<std::vector<float>>{{1, 0, 0, 0}});
  // Non-uniform scale: a 45-degree normal in the x-y plane tilts towards the squashed axis.
  const std::vector<glm::dmat4> squash = {glm::scale(glm::dmat4(1.0), {1, 0.5, 1}), glm::dmat4(1.0)};
  const std::vector<glm::vec3> p = {{1, 1, 0}}, n = {glm::normalize(glm::vec3(1, 1, 0))};
  const std::vector<glm::vec4> t = {{glm::normalize(glm::vec3(1, -1, 0)), 1.0f}};
  SkinnedVertices out;
  skin(w, squash, p, n, t, out);
  // The surface x + y = 2 becomes x + 2y = 2: normal (1, 2, 0) / sqrt 5; the tangent (1, -1)
  // becomes (1, -0.5), still perpendicular to it.
  EXPECT_NEAR(glm::distance(out.normals[0], glm::normalize(glm::vec3(1, 2, 0))), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(out.normals[0], glm::vec3(out.tangents[0])), 0.0f, 1e-6f);
  EXPECT_EQ(out.tangents[0].w, 1.0f);
  // A mirror (det < 0): the cofactor turns the normal with the winding, the handedness flips.
  const std::vector<glm::dmat4> mirror = {glm::scale(glm::dmat4(1.0), {-1, 1, 1}), glm::dmat4(1.0)};
  skin(w, mirror, p, n, t, out);
  EXPECT_NEAR(glm::distance(out.normals[0], glm::normalize(glm::vec3(1, -1, 0))), 0.0f, 1e-6f);  // -(-1, 1, 0)/sqrt 2
  EXPECT_EQ(out.tangents[0].w, -1.0f);
}

TEST(Skinning, ChunkedSkinningIsBitIdenticalToOnePass) {
  const std::size_t n = 1000;
  std::vector<std::uint32_t> j(4 * n);
  std::vector<float> wt(4 * n);
  std::vector<glm::vec3> p(n), nn(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 4; ++c) j[4 * i + c] = static_cast<std::uint32_t>((i + c) % 3), wt[4 * i + c] = static_cast<float>((i * 7 + c * 3) % 5) / 5.0f;
    p[i] = glm::vec3(std::sin(0.1f * static_cast<float>(i)), 0.01f * static_cast<float>(i), 1.0f);
    nn[i] = glm::normalize(p[i] + glm::vec3(0.3f));
  }
  const SkinWeights w = SkinWeights::from_sets(n, std::vector<std::vector<std::uint32_t>>{j}, std::vector<std::vector<float>>{wt});
  const std::vector<glm::dmat4> m = {glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(0, 1, 0)), glm::scale(glm::dmat4(1.0), {2, 1, 1}),
                                     glm::translate(glm::dmat4(1.0), {0, 1, 0}), glm::dmat4(1.0)};
  SkinnedVertices whole, parts;
  skin(w, m, p, nn, {}, whole);
  parts.positions.resize(n);
  parts.normals.resize(n);
  for (std::size_t a = 0; a < n; a += 37) skin_range(w, m, p, nn, {}, a, std::min(n, a + 37), parts);
  EXPECT_EQ(whole.positions, parts.positions);
  EXPECT_EQ(whole.normals, parts.normals);
}

}  // namespace
}  // namespace animation
