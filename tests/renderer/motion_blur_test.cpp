// Motion blur (RenderSettings::camera_at, SceneDesc::motion_steps): a camera moving parallel to
// a vertical edge blurs it into the ramp its travel during the shutter predicts, and so does
// an edge moving past a still camera (an instance and a deforming mesh with Embree time
// steps); a still camera through the shutter gives the picture without motion blur, bit for
// bit; frames stay bit-identical for any thread count.
#include "renderer/integrator.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

namespace renderer {
namespace {

constexpr int kW = 128, kH = 16;
constexpr double kFov = 0.5235987755982988;  // 30 degrees
constexpr float kDepth = 10.0f;
const double kPixelsPerMetre = 0.5 * kH / std::tan(0.5 * kFov) / kDepth;  // at the edge's depth

// Radiance 1 for x >= 0 on the plane z = -kDepth (a quad far wider than the view), else black.
Mesh half_plane(float x_shift = 0.0f) {
  Mesh m;
  const float z = -kDepth;
  m.positions = {{x_shift, -50, z}, {x_shift + 100, -50, z}, {x_shift + 100, 50, z}, {x_shift, 50, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  return m;
}

SceneDesc black_world() {
  SceneDesc d;
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun.irradiance = glm::vec3(0.0f);
  d.materials.push_back({.base_color = glm::vec3(0.0f), .emissive = glm::vec3(1.0f)});
  return d;
}

Camera camera_at_x(double x) { return Camera({x, 0.0, 0.0}, glm::dquat(1, 0, 0, 0), kFov, kW, kH); }

// Edge width: sum over a row of v (1 - v), averaged over rows (pixels). A step blurred by a
// kernel whose CDF is F gives the integral of F (1 - F).
double edge_width(const Image& img) {
  double sum = 0.0;
  for (const auto& p : img.pixels) sum += static_cast<double>(p.r) * (1.0 - p.r);
  return sum / kH;
}

// The same for a step blurred by a box of width w pixels, then by the 1-pixel box of the pixel.
double expected_width(double w) {
  const int n = 20000;
  const double lo = -0.5 * w - 1.0, hi = 0.5 * w + 1.0, dx = (hi - lo) / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = lo + (i + 0.5) * dx;
    // F(x) = (1/w) int_{x-w/2}^{x+w/2} clamp(t + 1/2, 0, 1) dt: the step through the pixel box, averaged over the motion.
    auto ramp_integral = [](double t) {  // integral of clamp(u + 1/2, 0, 1) du from -inf (shifted) to t
      if (t < -0.5) return 0.0;
      if (t < 0.5) return 0.5 * (t + 0.5) * (t + 0.5);
      return 0.5 + (t - 0.5);
    };
    const double f = (ramp_integral(x + 0.5 * w) - ramp_integral(x - 0.5 * w)) / w;
    sum += f * (1.0 - f) * dx;
  }
  return sum;
}

const RenderSettings kPreview{.integrator = Integrator::kPreview, .spp = 256};

TEST(MotionBlur, AMovingCameraBlursAnEdgeIntoTheRampItsTravelPredicts) {
  SceneDesc d = black_world();
  d.meshes.push_back(half_plane());
  const RayScene scene(d);
  const double shift_px = 24.0, travel = shift_px / kPixelsPerMetre;  // metres the camera moves while open
  RenderSettings s = kPreview;
  s.camera_at = [&](float t) { return camera_at_x(travel * (t - 0.5)); };
  const double blurred = edge_width(render_frame(scene, camera_at_x(0.0), s));
  const double sharp = edge_width(render_frame(scene, camera_at_x(0.0), kPreview));
  EXPECT_LT(sharp, 0.01);  // the edge falls on a pixel boundary: no pixel is partly covered
  EXPECT_NEAR(blurred, expected_width(shift_px), 0.03 * expected_width(shift_px));
}

TEST(MotionBlur, AStillCameraThroughTheShutterIsBitIdenticalToNoMotionBlur) {
  SceneDesc d;  // the default sky and sun
  d.materials.push_back({.base_color = glm::vec3(0.7f), .metallic = 0.5f, .roughness = 0.4f, .specular = 1.0f});
  Mesh floor = half_plane(-50.0f);
  for (glm::vec3& p : floor.positions) p = glm::vec3(p.x, -2.0f, p.y - 10.0f);
  floor.normals.assign(4, glm::vec3(0, 1, 0));
  d.meshes.push_back(floor);
  const RayScene scene(d);
  for (Integrator integ : {Integrator::kPreview, Integrator::kDirect, Integrator::kPath}) {
    RenderSettings plain{.integrator = integ, .spp = 4};
    RenderSettings shutter = plain;
    shutter.camera_at = [](float) { return camera_at_x(0.0); };
    const Image a = render_frame(scene, camera_at_x(0.0), plain), b = render_frame(scene, camera_at_x(0.0), shutter);
    EXPECT_EQ(a.pixels, b.pixels) << static_cast<int>(integ);
  }
}

// A still camera, and the edge carried `shift_px` pixels across the shutter by `moving`.
double moving_edge_width(bool instance, double shift_px) {
  SceneDesc d = black_world();
  d.motion_steps = 3;
  Mesh m = half_plane();
  m.dynamic = true;
  if (instance) {
    m.prototype = true;
    d.meshes.push_back(m);
    d.instances.push_back({.mesh = 0, .transform = glm::mat4(1.0f), .dynamic = true});
  } else {
    d.meshes.push_back(m);
  }
  RayScene scene(d);
  const float travel = static_cast<float>(shift_px / kPixelsPerMetre);
  std::vector<glm::mat4> steps;
  std::vector<std::vector<glm::vec3>> positions;
  for (int k = 0; k < 3; ++k) {
    const float x = travel * (0.5f * static_cast<float>(k) - 0.5f);
    steps.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(x, 0.0f, 0.0f)));
    positions.push_back(half_plane(x).positions);
  }
  if (instance) {
    scene.set_instance_motion(0, steps);
  } else {
    scene.set_mesh_motion(0, positions);
  }
  scene.commit();
  RenderSettings s = kPreview;
  s.camera_at = [](float) { return camera_at_x(0.0); };
  return edge_width(render_frame(scene, camera_at_x(0.0), s));
}

TEST(MotionBlur, MovingGeometryBlursByEmbreeTimeSteps) {
  const double want = expected_width(16.0);
  EXPECT_NEAR(moving_edge_width(true, 16.0), want, 0.03 * want);
  EXPECT_NEAR(moving_edge_width(false, 16.0), want, 0.03 * want);
}

TEST(MotionBlur, FramesAreBitIdenticalForAnyThreadCount) {
  SceneDesc d = black_world();
  d.meshes.push_back(half_plane());
  const RayScene scene(d);
  for (Integrator integ : {Integrator::kDirect, Integrator::kPath}) {
    RenderSettings s{.integrator = integ, .spp = 8};
    s.camera_at = [](float t) { return camera_at_x(3.0 * (t - 0.5)); };
    Image one, many;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = render_frame(scene, camera_at_x(0.0), s);
    }
    many = render_frame(scene, camera_at_x(0.0), s);
    EXPECT_EQ(one.pixels, many.pixels);
  }
}

}  // namespace
}  // namespace renderer
