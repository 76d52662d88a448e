#include "renderer/camera.h"

#include "renderer/exr_writer.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace renderer {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

TEST(Camera, KnownPoseMapsKnownPointsToExpectedPixels) {
  // At the origin looking down -z, 90 degree vertical fov, 200 x 100 (aspect 2).
  const Camera cam({0, 0, 0}, glm::dquat(1, 0, 0, 0), kHalfPi, 200, 100);
  auto px = cam.project({0, 0, -1});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x, 100.0, 1e-9);
  EXPECT_NEAR(px->y, 50.0, 1e-9);
  // x = 1 at depth 1 is half way to the right edge (half width = tan(45) * aspect = 2).
  px = cam.project({1, 0, -1});
  EXPECT_NEAR(px->x, 150.0, 1e-9);
  // y = 1 at depth 1 is the top edge.
  px = cam.project({0, 1, -1});
  EXPECT_NEAR(px->y, 0.0, 1e-9);
  EXPECT_FALSE(cam.project({0, 0, 1}));  // behind

  // Moved and turned: at (10, 2, 0) looking along +x (rotated +90 degrees about y).
  const glm::dquat yaw = glm::angleAxis(-kHalfPi, glm::dvec3(0, 1, 0));
  const Camera turned({10, 2, 0}, yaw, kHalfPi, 200, 100);
  px = turned.project({15, 2, 0});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x, 100.0, 1e-9);
  EXPECT_NEAR(px->y, 50.0, 1e-9);
  px = turned.project({15, 2, 5});  // +z is to the right when looking along +x
  EXPECT_NEAR(px->x, 150.0, 1e-9);
}

TEST(Camera, DirectionAndProjectAreInverse) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Camera cam({1, 2, 3}, glm::normalize(glm::dquat(0.9, 0.1, -0.3, 0.2)), 0.8, 320, 180);
  for (int i = 0; i < 200; ++i) {
    const float x = static_cast<float>(u(rng) * 320), y = static_cast<float>(u(rng) * 180);
    const glm::vec3 d = cam.direction(x, y);
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-6f);
    const glm::dvec3 world = glm::dvec3(1, 2, 3) + 7.0 * glm::dvec3(d);
    const auto px = cam.project(world);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x, x, 1e-3);
    EXPECT_NEAR(px->y, y, 1e-3);
  }
}

TEST(Camera, ExrMatricesAgreeWithProjection) {
  const Camera cam({4, 5, -6}, glm::normalize(glm::dquat(0.7, 0.2, 0.6, -0.1)), 0.9, 640, 360);
  float ndc[4][4], w2c[4][4];
  exr_world_to_ndc(cam.ndc_from_world(), ndc);
  exr_world_to_camera(cam.camera_from_world(), w2c);
  const glm::dvec3 p = glm::dvec3(4, 5, -6) + 10.0 * glm::dvec3(cam.direction(100.0f, 250.0f));
  // Row vector times matrix, then divide by w (OpenEXR's convention).
  double v[4] = {0, 0, 0, 0}, c[4] = {0, 0, 0, 0};
  const double in[4] = {p.x, p.y, p.z, 1.0};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) v[j] += in[i] * ndc[i][j], c[j] += in[i] * w2c[i][j];
  EXPECT_NEAR(v[0] / v[3] * 640.0, 100.0, 1e-2);
  EXPECT_NEAR(v[1] / v[3] * 360.0, 250.0, 1e-2);
  EXPECT_NEAR(c[2], 10.0 * glm::dot(glm::dvec3(cam.direction(100.0f, 250.0f)),
                                    glm::dvec3(cam.direction(320.0f, 180.0f))), 1e-3);  // +z forward
}

TEST(Camera, OrthographicRaysAreParallelAndStartOnTheImagePlane) {
  const glm::dquat q = glm::normalize(glm::dquat(0.8, -0.2, 0.5, 0.1));
  const Camera cam = Camera::orthographic({1, 2, 3}, q, 4.0, 200, 100);  // 4 m tall, 8 m wide
  ASSERT_TRUE(cam.is_orthographic());
  EXPECT_FLOAT_EQ(cam.pixel_size(), 0.04f);
  EXPECT_EQ(cam.pixel_angle(), 0.0f);
  const glm::dvec3 fwd = q * glm::dvec3(0, 0, -1), right = q * glm::dvec3(1, 0, 0), up = q * glm::dvec3(0, 1, 0);
  // The image centre is the camera position; the top-left corner is 4 m left and 2 m up.
  EXPECT_LT(glm::distance(glm::dvec3(cam.origin(100.0f, 50.0f)), glm::dvec3(1, 2, 3)), 1e-5);
  EXPECT_LT(glm::distance(glm::dvec3(cam.origin(0.0f, 0.0f)), glm::dvec3(1, 2, 3) - 4.0 * right + 2.0 * up), 1e-5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const float x = static_cast<float>(u(rng) * 200), y = static_cast<float>(u(rng) * 100);
    EXPECT_LT(glm::distance(glm::dvec3(cam.direction(x, y)), fwd), 1e-6);
    // Every point along the ray projects back to the same pixel, at any depth.
    for (double t : {0.5, 5.0, 50.0}) {
      const auto px = cam.project(glm::dvec3(cam.origin(x, y)) + t * fwd);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x, x, 2e-3);
      EXPECT_NEAR(px->y, y, 2e-3);
    }
  }
  EXPECT_FALSE(cam.project(glm::dvec3(1, 2, 3) - fwd));  // behind the image plane
  // The EXR worldToNDC matrix (affine, w = 1) agrees with project().
  float ndc[4][4];
  exr_world_to_ndc(cam.ndc_from_world(), ndc);
  const glm::dvec3 p = glm::dvec3(cam.origin(30.0f, 70.0f)) + 9.0 * fwd;
  double v[4] = {0, 0, 0, 0};
  const double in[4] = {p.x, p.y, p.z, 1.0};
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 4; ++k) v[j] += in[k] * ndc[k][j];
  EXPECT_NEAR(v[3], 1.0, 1e-6);
  EXPECT_NEAR(v[0] / v[3] * 200.0, 30.0, 1e-2);
  EXPECT_NEAR(v[1] / v[3] * 100.0, 70.0, 1e-2);
}

}  // namespace
}  // namespace renderer
