#include "animation/rotation.h"
#include "tests/test_math.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace animation {
namespace {

using test_support::kTight;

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

namespace animation {
namespace {

TEST(Rotation, EulerRoundTripsInAllSixOrders) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> a(-3.1, 3.1), b(-1.5, 1.5);
  for (EulerOrder o : {EulerOrder::kXYZ, EulerOrder::kXZY, EulerOrder::kYXZ, EulerOrder::kYZX, EulerOrder::kZXY, EulerOrder::kZYX}) {
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 e(a(rng), b(rng), a(rng));
      const glm::dquat q = quat_from_euler(o, e);
      const glm::dvec3 back = euler_from_quat(o, q);
      EXPECT_LT(glm::length(back - e), 1e-9) << static_cast<int>(o);
      EXPECT_LT(rotation_distance(quat_from_euler(o, back), q), 1e-12);
    }
  }
  // The meaning of the order: kXYZ is Rx(a) Ry(b) Rz(c) applied to column vectors.
  const glm::dvec3 e(0.3, -0.7, 1.1);
  const glm::dmat3 m = glm::mat3_cast(quat_from_axis_angle({1, 0, 0}, e.x)) * glm::mat3_cast(quat_from_axis_angle({0, 1, 0}, e.y)) *
                       glm::mat3_cast(quat_from_axis_angle({0, 0, 1}, e.z));
  EXPECT_LT(rotation_distance(quat_from_matrix(m), quat_from_euler(EulerOrder::kXYZ, e)), 1e-12);
  EulerOrder parsed;
  EXPECT_TRUE(parse_euler_order("zyx", parsed));
  EXPECT_EQ(parsed, EulerOrder::kZYX);
  EXPECT_FALSE(parse_euler_order("xyx", parsed));
}

TEST(Rotation, MatrixQuaternionRoundTripUsesTheStableBranch) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    glm::dquat q = safe_normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
    if (i % 5 == 0) q = safe_normalize(glm::dquat(1e-9, n(rng), n(rng), n(rng)));  // near 180 degrees
    EXPECT_LT(rotation_distance(quat_from_matrix(matrix_from_quat(q)), q), 1e-12);
  }
}

TEST(Rotation, AveragingRotationMatricesIsNotARotation) {
  // The lecture's example: the mean of Rx(-90) and Rx(90) is singular, not the identity.
  const glm::dmat3 a = matrix_from_quat(quat_from_axis_angle({1, 0, 0}, -std::numbers::pi / 2));
  const glm::dmat3 b = matrix_from_quat(quat_from_axis_angle({1, 0, 0}, std::numbers::pi / 2));
  EXPECT_NEAR(glm::determinant(0.5 * (a + b)), 0.0, 1e-15);
  // slerp between them passes through the identity.
  EXPECT_LT(quat_angle(slerp(quat_from_matrix(a), quat_from_matrix(b), 0.5)), 1e-12);
}

TEST(Rotation, SlerpHasConstantAngularSpeedAndIsExactAtTinyAngles) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const glm::dquat a = safe_normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
    glm::dquat b = safe_normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
    if (glm::dot(a, b) < 0) b = -b;
    const double total = rotation_distance(a, b);
    for (double t = 0.0; t <= 1.0; t += 0.125) {
      EXPECT_NEAR(rotation_distance(a, slerp(a, b, t)), t * total, 1e-12);
    }
  }
  const glm::dquat a(1, 0, 0, 0);
  const glm::dquat tiny = quat_from_axis_angle({0, 0, 1}, 1e-10);
  EXPECT_NEAR(quat_angle(slerp(a, tiny, 0.5)), 0.5e-10, 1e-22);
  const glm::dquat same = slerp(a, a, 0.3);
  EXPECT_EQ(same.w, 1.0);
}

TEST(Rotation, SignRuleMakesEveryStepTheShortArc) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<glm::dquat> q;
  for (int i = 0; i < 50; ++i) q.push_back(safe_normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng))));
  const std::vector<glm::dquat> original = q;
  make_short_arcs(q);
  for (std::size_t i = 1; i < q.size(); ++i) {
    EXPECT_GE(glm::dot(q[i - 1], q[i]), 0.0);
    EXPECT_LT(rotation_distance(q[i], original[i]), 1e-12);  // the same rotations
  }
}

TEST(Rotation, LogExpAreInverse) {
  const glm::dquat q = safe_normalize(glm::dquat(0.3, 0.5, -0.2, 0.7));
  const glm::dquat back = quat_exp(quat_log(q));
  EXPECT_NEAR(back.w, q.w, 1e-14);
  EXPECT_NEAR(back.z, q.z, 1e-14);
  EXPECT_EQ(quat_log(glm::dquat(1, 0, 0, 0)).x, 0.0);
}

TEST(Rotation, HugeAndTinyVectorsAndQuaternionsNormaliseWithoutOverflow) {
  const glm::dvec3 want = glm::normalize(glm::dvec3(1, 2, 0));
  for (double scale : {1e300, 1e200, 1e-200, 1e-310}) {
    const glm::dvec3 u = unit_vector(glm::dvec3(1, 2, 0) * scale);
    EXPECT_NEAR(glm::distance(u, want), 0.0, 1e-15) << scale;
    EXPECT_NEAR(safe_length(glm::dvec3(3, 4, 0) * scale) / scale, 5.0, 1e-12) << scale;
    const glm::dquat q = safe_normalize(glm::dquat(1.0 * scale, 1.0 * scale, 0.0, 0.0));
    EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-15) << scale;
    EXPECT_NEAR(q.x, std::sqrt(0.5), 1e-15) << scale;
  }
  // Ordinary vectors keep glm's bits; zero and non-finite ones give zero / identity.
  EXPECT_EQ(unit_vector(glm::dvec3(0.3, -0.4, 2.0)), glm::normalize(glm::dvec3(0.3, -0.4, 2.0)));
  EXPECT_EQ(unit_vector(glm::dvec3(0.0)), glm::dvec3(0.0));
  EXPECT_EQ(unit_vector(glm::dvec3(INFINITY, 0, 0)), glm::dvec3(0.0));
  EXPECT_EQ(safe_normalize(glm::dquat(0, 0, 0, 0)), glm::dquat(1, 0, 0, 0));
  // look_rotation with a huge forward and up: the rotation they mean.
  const glm::dquat a = look_rotation({1, 0, 0}, {0, 1, 1}), b = look_rotation({1e300, 0, 0}, {0, 1e250, 1e250});
  EXPECT_LT(rotation_distance(a, b), 1e-12);
}

}  // namespace
}  // namespace animation
