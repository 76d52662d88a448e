// The thin lens (camera.h): a point on the plane of focus stays sharp; one at twice the focus
// distance spreads into the circle of confusion the thin-lens formula gives.
#include "renderer/camera.h"
#include "renderer/integrator.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace renderer {
namespace {

constexpr double kFov = 0.5235987755982988;  // 30 degrees
constexpr int kSize = 64;

// An emissive square of side `side` metres facing the camera at depth z on the view axis,
// in a black world; rendered through a lens of radius r focused at s.
Image render_square(double z, double side, double r, double s, int spp = 2048) {
  SceneDesc d;
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun.irradiance = glm::vec3(0.0f);
  d.materials.push_back({.base_color = glm::vec3(0.0f), .emissive = glm::vec3(1.0f)});
  const float h = static_cast<float>(side / 2), zf = static_cast<float>(-z);
  Mesh m;
  m.positions = {{-h, -h, zf}, {h, -h, zf}, {h, h, zf}, {-h, h, zf}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.meshes.push_back(m);
  const RayScene scene(d);
  Camera cam(glm::dvec3(0.0), glm::dquat(1, 0, 0, 0), kFov, kSize, kSize);
  cam.set_lens(r, s);
  return render_frame(scene, cam, {.integrator = Integrator::kPreview, .spp = spp});
}

// Variance of the image's energy along x, in pixels^2, and its centre.
double variance_x(const Image& img, double* centre = nullptr) {
  double sum = 0.0, sx = 0.0, sxx = 0.0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double v = img.pixels[static_cast<std::size_t>(y * img.width + x)].r, px = x + 0.5;
      sum += v, sx += v * px, sxx += v * px * px;
    }
  const double mean = sx / sum;
  if (centre) *centre = mean;
  return sxx / sum - mean * mean;
}

double pixels_per_unit() { return 0.5 * kSize / std::tan(0.5 * kFov); }  // image-plane units at depth 1

TEST(Lens, APointOnThePlaneOfFocusStaysSharp) {
  const double s = 5.0, side = 1.0 / pixels_per_unit() * s;  // a 1-pixel square at 5 m
  double centre = 0.0;
  const double var = variance_x(render_square(s, side, 0.25, s), &centre);
  EXPECT_NEAR(centre, 0.5 * kSize, 0.05);
  // As sharp as through a pinhole (the square straddles two pixel columns: variance 1/4).
  EXPECT_NEAR(var, variance_x(render_square(s, side, 0.0, s)), 0.01);
  EXPECT_LT(var, 0.26);
}

TEST(Lens, APointAtTwiceTheFocusDistanceSpreadsIntoTheCircleOfConfusion) {
  const double s = 5.0, z = 2.0 * s, r = 0.25;
  const double coc_radius_px = r * std::abs(1.0 / s - 1.0 / z) * pixels_per_unit();  // 4.7 px
  const double side_px = 2.0, side = side_px / pixels_per_unit() * z;
  const double var = variance_x(render_square(z, side, r, s));
  // A uniform disc of radius rho has variance rho^2 / 4 along x; the square and the pixel
  // box add side^2 / 12 and 1 / 12.
  const double rho = 2.0 * std::sqrt(var - side_px * side_px / 12.0 - 1.0 / 12.0);
  EXPECT_NEAR(rho, coc_radius_px, 0.03 * coc_radius_px);
  // And the pinhole leaves it a square.
  EXPECT_LT(variance_x(render_square(z, side, 0.0, s, 64)), side_px * side_px / 12.0 + 1.0 / 12.0 + 0.05);
}

TEST(Lens, RaysFromTheWholeApertureMeetOnThePlaneOfFocus) {
  Camera cam(glm::dvec3(1, 2, 3), glm::dquat(1, 0, 0, 0), kFov, kSize, kSize);
  cam.set_lens(0.1, 7.0);
  const glm::vec3 pin = cam.direction(10.3f, 40.7f);
  const glm::vec3 focus = glm::vec3(1, 2, 3) + pin * (7.0f / -pin.z);  // depth 7 along -z
  for (float u : {0.05f, 0.5f, 0.93f}) {
    glm::vec3 o, d;
    cam.ray(10.3f, 40.7f, u, 1.0f - u, o, d);
    EXPECT_LE(glm::distance(o, glm::vec3(1, 2, 3)), 0.1f + 1e-6f);
    EXPECT_NEAR(o.z, 3.0f, 1e-6f);  // the lens lies in the camera's xy plane
    const glm::vec3 hit = o + d * ((focus.z - o.z) / d.z);
    EXPECT_LT(glm::distance(hit, focus), 1e-4f);
  }
  cam.set_lens(-1.0, 7.0);  // invalid: a pinhole
  EXPECT_EQ(cam.aperture_radius(), 0.0);
}

}  // namespace
}  // namespace renderer
