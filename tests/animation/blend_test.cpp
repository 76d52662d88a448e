#include "animation/blend.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <random>

namespace animation {
namespace {

constexpr float kFloat = 1e-6f;

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

struct Shapes {
  std::vector<glm::vec3> base, s1, s2;
};

Shapes shapes() {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<float> f(-1.0f, 1.0f);
  Shapes s;
  for (int i = 0; i < 50; ++i) {
    s.base.push_back({f(rng), f(rng), f(rng)});
    s.s1.push_back({f(rng), f(rng), f(rng)});
    s.s2.push_back({f(rng), f(rng), f(rng)});
  }
  return s;
}

TEST(Blendshapes, AreAffineCombinationsWithTheBase) {
  const Shapes s = shapes();
  const std::vector<std::span<const glm::vec3>> list = {s.s1, s.s2};
  const std::vector<double> w = {0.25, 0.5};
  EXPECT_DOUBLE_EQ(base_weight(w), 0.25);
  std::vector<glm::vec3> out(s.base.size());
  apply_blendshapes(s.base, list, w, out);
  for (std::size_t i = 0; i < out.size(); ++i) expect_near(out[i], 0.25f * s.base[i] + 0.25f * s.s1[i] + 0.5f * s.s2[i], kFloat);
  // Weight 1 on one shape is that shape; all zero is the base.
  apply_blendshapes(s.base, list, std::vector<double>{0.0, 1.0}, out);
  for (std::size_t i = 0; i < out.size(); ++i) expect_near(out[i], s.s2[i], kFloat);
  apply_blendshapes(s.base, list, std::vector<double>{0.0, 0.0}, out);
  EXPECT_EQ(out, s.base);
}

TEST(Blendshapes, WeightsOutsideZeroOneExtrapolate) {
  const Shapes s = shapes();
  const std::vector<std::span<const glm::vec3>> list = {s.s1};
  std::vector<glm::vec3> two(s.base.size()), mirror(s.base.size());
  apply_blendshapes(s.base, list, std::vector<double>{2.0}, two);
  apply_blendshapes(s.base, list, std::vector<double>{-1.0}, mirror);
  for (std::size_t i = 0; i < two.size(); ++i) {
    expect_near(two[i] - s.base[i], 2.0f * (s.s1[i] - s.base[i]), 4 * kFloat);  // doubled offset
    expect_near(mirror[i] - s.base[i], s.base[i] - s.s1[i], 4 * kFloat);       // mirrored through the base
  }
}

TEST(MorphTargets, DeltasEqualBlendshapesAndWorkInPlace) {
  const Shapes s = shapes();
  std::vector<glm::vec3> d1, d2;
  for (std::size_t i = 0; i < s.base.size(); ++i) {
    d1.push_back(s.s1[i] - s.base[i]);
    d2.push_back(s.s2[i] - s.base[i]);
  }
  const std::vector<double> w = {0.7, -0.2};
  const std::vector<std::span<const glm::vec3>> shapes_list = {s.s1, s.s2}, deltas = {d1, d2};
  std::vector<glm::vec3> a(s.base.size()), b = s.base;
  apply_blendshapes(s.base, shapes_list, w, a);
  apply_morph_deltas(b, deltas, w, b);  // in place
  for (std::size_t i = 0; i < a.size(); ++i) expect_near(a[i], b[i], 4 * kFloat);
  // A shape of the wrong length, and surplus weights, are ignored.
  const std::vector<glm::vec3> short_shape(3, glm::vec3(9.0f));
  const std::vector<std::span<const glm::vec3>> bad = {short_shape};
  std::vector<glm::vec3> c(s.base.size());
  apply_morph_deltas(s.base, bad, std::vector<double>{1.0, 5.0}, c);
  EXPECT_EQ(c, s.base);
}

TEST(MorphTargets, NormalsAreRenormalised) {
  const std::vector<glm::vec3> base = {{0, 0, 1}, {1, 0, 0}}, delta = {{1, 0, -1}, {-1, 0, 0}};
  const std::vector<std::span<const glm::vec3>> deltas = {delta};
  std::vector<glm::vec3> out(2);
  apply_morph_normal_deltas(base, deltas, std::vector<double>{0.5}, out);
  expect_near(out[0], glm::normalize(glm::vec3(0.5f, 0.0f, 0.5f)), kFloat);
  expect_near(out[1], {1, 0, 0}, kFloat);  // (0.5, 0, 0) renormalised
  apply_morph_normal_deltas(base, deltas, std::vector<double>{1.0}, out);
  expect_near(out[1], {1, 0, 0}, kFloat);  // zero result keeps the base normal
  const std::vector<glm::vec3> shape = {{1, 0, 0}, {0, 1, 0}};
  const std::vector<std::span<const glm::vec3>> shapes_list = {shape};
  apply_blendshape_normals(base, shapes_list, std::vector<double>{0.5}, out);
  expect_near(out[0], glm::normalize(glm::vec3(1, 0, 1)), kFloat);
  expect_near(out[1], glm::normalize(glm::vec3(1, 1, 0)), kFloat);
}

TEST(WeightTrack, InterpolatesEachComponentBySplineAndClamps) {
  const WeightTrack w({{0.0, {0.0, 1.0}}, {1.0, {1.0, 0.0}}, {3.0, {0.0, 0.5}}});
  EXPECT_EQ(w.count(), 2u);
  EXPECT_TRUE(w.animated());
  EXPECT_EQ(w.value(1.0), (std::vector<double>{1.0, 0.0}));  // passes through the keys
  EXPECT_EQ(w.value(-5.0), (std::vector<double>{0.0, 1.0}));  // clamped before
  EXPECT_EQ(w.value(9.0), (std::vector<double>{0.0, 0.5}));   // and after
  // Between keys: the per-component ScalarTrack (Catmull-Rom tangents for uneven times).
  const std::vector<glm::dvec2> k0 = {{0.0, 0.0}, {1.0, 1.0}, {3.0, 0.0}};
  EXPECT_DOUBLE_EQ(w.value(2.2)[0], ScalarTrack(k0).value(2.2));
  // Tangent at the middle key: (0 - 0) / (3 - 0) = 0, so the value peaks there smoothly (a
  // spline, not linear interpolation, which would give 0.5 at t = 0.5).
  EXPECT_GT(w.value(0.5)[0], 0.5);
  // A key of another length is skipped.
  const WeightTrack bad({{0.0, {0.0, 1.0}}, {1.0, {1.0}}, {2.0, {1.0, 1.0}}});
  EXPECT_EQ(bad.keys().size(), 2u);
  EXPECT_TRUE(WeightTrack().value(1.0).empty());
}

}  // namespace
}  // namespace animation
