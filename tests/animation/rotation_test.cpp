#include "animation/rotation.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace animation {
namespace {

constexpr double kTight = 1e-12;

void expect_orthonormal(const glm::dquat& q) {
  const glm::dvec3 x = q * glm::dvec3(1, 0, 0), y = q * glm::dvec3(0, 1, 0), z = q * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(glm::length(x), 1.0, kTight);
  EXPECT_NEAR(glm::length(y), 1.0, kTight);
  EXPECT_NEAR(glm::dot(x, y), 0.0, kTight);
  EXPECT_NEAR(glm::dot(y, z), 0.0, kTight);
  EXPECT_LT(glm::length(glm::cross(x, y) - z), kTight);  // right-handed
}

TEST(Rotation, LookRotationPointsMinusZAtForwardWithUpInPlane) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 f(c(rng), c(rng), c(rng));
    const glm::dvec3 up(c(rng) * 0.2, 1.0, c(rng) * 0.2);
    if (glm::length(glm::cross(glm::normalize(f), glm::normalize(up))) < 1e-3) continue;
    const glm::dquat q = look_rotation(f, up);
    expect_orthonormal(q);
    EXPECT_LT(glm::length(q * glm::dvec3(0, 0, -1) - glm::normalize(f)), kTight);
    // Camera right is perpendicular to the requested up: zero roll about it.
    EXPECT_NEAR(glm::dot(q * glm::dvec3(1, 0, 0), up), 0.0, 1e-12 * glm::length(up));
    EXPECT_GT(glm::dot(q * glm::dvec3(0, 1, 0), up), 0.0);
  }
}

TEST(Rotation, DegenerateInputGivesUnitQuaternions) {
  for (const glm::dvec3& f : {glm::dvec3(0, 1, 0), glm::dvec3(0, -3, 0), glm::dvec3(0, 0, 0)}) {
    for (const glm::dvec3& up : {glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 0)}) {
      const glm::dquat q = look_rotation(f, up);
      EXPECT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z));
      expect_orthonormal(q);
      if (glm::length(f) > 0) {
        EXPECT_LT(glm::length(q * glm::dvec3(0, 0, -1) - glm::normalize(f)), kTight);
      }
    }
  }
}

TEST(Rotation, GltfOrderConverterRoundTrips) {
  const glm::dquat q = glm::normalize(glm::dquat(0.3, -0.2, 0.9, 0.1));
  const auto xyzw = quat_to_xyzw(q);
  EXPECT_EQ(xyzw[3], q.w);
  EXPECT_EQ(xyzw[0], q.x);
  const glm::dquat back = quat_from_xyzw(xyzw);
  EXPECT_NEAR(back.w, q.w, kTight);
  EXPECT_NEAR(back.y, q.y, kTight);
  const glm::dquat id = quat_from_xyzw({0, 0, 0, 0});
  EXPECT_EQ(id.w, 1.0);
}

}  // namespace
}  // namespace animation
