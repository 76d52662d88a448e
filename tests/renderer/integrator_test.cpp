#include "renderer/integrator.h"

#include "tests/renderer/floor_scene.h"

#include "animation/camera_rig.h"
#include "scenes/builtin_scenes.h"
#include "scenes/shot.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace renderer {
namespace {

using test_support::down_camera;
using test_support::floor_scene;
using test_support::mean_rgb;


TEST(Integrator, ConstantSkyLightsAnOpenFloorToAlbedoTimesSky) {
  SceneDesc d = floor_scene({0.5f, 0.25f, 0.8f});
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky = {.zenith = glm::vec3(1.5f), .horizon = glm::vec3(1.5f), .ground = glm::vec3(1.5f)};
  const RayScene scene(d);
  const Image img = render_frame(scene, down_camera(48, 32), {.spp = 2});
  const glm::dvec3 m = mean_rgb(img);
  EXPECT_NEAR(m.x, 0.75, 1e-4);
  EXPECT_NEAR(m.y, 0.375, 1e-4);
  EXPECT_NEAR(m.z, 1.2, 1e-4);
  for (const auto& p : img.pixels) EXPECT_EQ(p.a, 1.0f);  // full coverage
}

TEST(Integrator, SunLightsAFloorByLambertsCosineLaw) {
  SceneDesc d = floor_scene(glm::vec3(0.6f));
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  const float elevation = 0.6f;  // radians above the horizon
  d.sun = {.direction = {std::cos(elevation), std::sin(elevation), 0.0f}, .irradiance = glm::vec3(2.0f),
           .angular_radius_rad = 0.001f};
  const RayScene scene(d);
  const Image img = render_frame(scene, down_camera(32, 32), {.spp = 4});
  const double expected = 0.6 * 2.0 * std::sin(0.6) / std::numbers::pi;
  EXPECT_NEAR(mean_rgb(img).x, expected, 1e-3 * expected);
}

TEST(Integrator, ShadowsDarkenWhatTheSunCannotSee) {
  SceneDesc d = floor_scene(glm::vec3(0.6f));
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun = {.direction = {0, 1, 0}, .irradiance = glm::vec3(2.0f), .angular_radius_rad = 0.001f};
  // A roof at y = 1 over x < 0 casts a shadow on the left half.
  Mesh roof;
  roof.name = "roof";
  roof.positions = {{-100, 1, -100}, {0, 1, -100}, {0, 1, 100}, {-100, 1, 100}};
  roof.triangles = {{0, 2, 1}, {0, 3, 2}};
  d.meshes.push_back(roof);
  const RayScene scene(d);
  // Camera under the roof's level (at y = 0.5) looking down: the left half is shadowed floor.
  const glm::dquat down = glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  const Image img = render_frame(scene, Camera({0, 0.5, 0}, down, 0.6, 32, 16), {.spp = 1});
  EXPECT_EQ(img.at(2, 8).r, 0.0f);
  EXPECT_GT(img.at(29, 8).r, 0.3f);
}

TEST(Integrator, MissesSeeTheSkyWithZeroAlpha) {
  SceneDesc d;
  d.materials.push_back({});
  const RayScene scene(d);
  const Camera up({0, 0, 0}, glm::angleAxis(std::numbers::pi / 2, glm::dvec3(1, 0, 0)), 0.5, 8, 8);
  const Image img = render_frame(scene, up, {.spp = 1});
  for (const auto& p : img.pixels) {
    EXPECT_EQ(p.a, 0.0f);
    EXPECT_GT(p.b, 0.1f);
  }
}

// The same frame of the default fly-through, rendered with 1 thread and with all threads,
// and on two separately built BVHs, is bit-identical.
TEST(Integrator, FramesAreBitIdenticalForAnyThreadCount) {
  const scenes::Shot shot = scenes::default_shot();
  const SceneDesc desc = scenes::builtin_scene(shot.scene.builtin);
  const animation::CameraRig rig(shot.camera);
  const animation::Pose pose = rig.pose(shot.frame_time(50));
  const Camera cam(pose.position, pose.orientation, pose.fov_y_rad, 160, 90);
  const RenderSettings settings{.spp = 2, .frame = 50};

  Image one, all;
  tbb::task_arena single(1);
  single.execute([&] {
    const RayScene scene(desc, "threads=1");
    one = render_frame(scene, cam, settings);
  });
  const RayScene scene(desc);
  all = render_frame(scene, cam, settings);
  ASSERT_EQ(one.pixels.size(), all.pixels.size());
  EXPECT_EQ(std::memcmp(one.pixels.data(), all.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  // And the frame is not trivially constant.
  EXPECT_NE(one.pixels.front(), one.pixels[one.pixels.size() / 2]);
}

TEST(Integrator, AovsOfAFloorAtAKnownDistance) {
  const SceneDesc d = floor_scene(glm::vec3(0.25f, 0.5f, 0.75f));
  const RayScene scene(d);
  // 2 m above the floor looking straight down: depth along the view axis is 2 everywhere.
  RenderSettings s{.spp = 3};
  s.aovs = {.depth = true, .normal = true, .albedo = true, .id = true};
  const Image img = render_frame(scene, down_camera(24, 16), s);
  ASSERT_EQ(img.depth.size(), img.pixels.size());
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    EXPECT_NEAR(img.depth[i], 2.0f, 2e-6f);  // float ray arithmetic: within a few ulps
    EXPECT_EQ(img.normal[i], glm::vec3(0, 1, 0));
    EXPECT_NEAR(img.albedo[i].g, 0.5f, 1e-6f);
    EXPECT_EQ(img.object_id[i], 1.0f);
    EXPECT_EQ(img.material_id[i], 1.0f);
  }
  // Looking at the sky: no hit anywhere.
  const Camera up({0, 1, 0}, glm::angleAxis(std::numbers::pi / 2, glm::dvec3(1, 0, 0)), 0.5, 8, 8);
  const Image sky = render_frame(scene, up, s);
  for (std::size_t i = 0; i < sky.pixels.size(); ++i) {
    EXPECT_TRUE(std::isinf(sky.depth[i]));
    EXPECT_EQ(sky.object_id[i], 0.0f);
    EXPECT_EQ(sky.normal[i], glm::vec3(0.0f));
  }
  // Without AOVs nothing extra is allocated.
  EXPECT_TRUE(render_frame(scene, up, {.spp = 1}).depth.empty());
}

TEST(Integrator, OrthographicCamerasSeeObjectsAtTheSameSizeAtAnyDistance) {
  // A 2 m wide white square facing +z, seen by orthographic cameras 6 m tall at 5 m and 50 m:
  // it covers 2 / 6 of the image height either way, and depth is the distance along the axis.
  SceneDesc d;
  d.materials.push_back({.base_color = glm::vec3(1.0f)});
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.meshes.push_back(m);
  d.sky.type = Sky::Type::kConstant;
  d.sky.constant = glm::vec3(0.0f);
  d.sun.irradiance = glm::vec3(0.0f);
  const RayScene scene(d);
  RenderSettings s{.integrator = Integrator::kPreview, .spp = 1};
  s.aovs.depth = true;
  for (double distance : {5.0, 50.0}) {
    const Camera cam = Camera::orthographic({0, 0, distance}, glm::dquat(1, 0, 0, 0), 6.0, 60, 60);
    const Image img = render_frame(scene, cam, s);
    int covered = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      if (!std::isinf(img.depth[i])) {
        ++covered;
        EXPECT_NEAR(img.depth[i], distance, 1e-5 * distance);
      }
    }
    EXPECT_EQ(covered, 20 * 20) << "distance " << distance;  // 2 m = 20 pixels of 0.1 m
  }
}

TEST(Integrator, PreviewIsAHeadlightWithoutSecondaryRays) {
  const SceneDesc d = floor_scene(glm::vec3(0.5f));
  const RayScene scene(d);
  FrameStats stats;
  const Image img = render_frame(scene, down_camera(9, 9), {.integrator = Integrator::kPreview, .spp = 2}, &stats);
  EXPECT_EQ(stats.shadow_rays + stats.sky_rays, 0u);
  // Centre pixel: the view is along the normal, shade = albedo x (0.15 + 0.85).
  EXPECT_NEAR(img.at(4, 4).r, 0.5f, 2e-3f);
  EXPECT_LT(img.at(0, 0).r, img.at(4, 4).r);  // grazing towards the corners
}

TEST(Integrator, PunctualLightsFollowTheInverseSquareLawAndSpotCones) {
  SceneDesc d = floor_scene(glm::vec3(0.5f));
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  Light point;
  point.position = {0.0f, 4.0f, 0.0f};
  point.intensity = glm::vec3(8.0f);  // candela
  d.lights = {point};
  const glm::dquat down = glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  const Camera cam({0, 2, 0}, down, 0.05, 9, 9);  // a narrow view of the spot under the light
  {
    const RayScene scene(d);
    const Image img = render_frame(scene, cam, {.spp = 1});
    // Radiance = albedo / pi x I / d^2 with d = 4 m, normal incidence.
    EXPECT_NEAR(img.at(4, 4).r, 0.5 / std::numbers::pi * 8.0 / 16.0, 1e-4);
  }
  Light spot = point;
  spot.type = Light::Type::kSpot;
  spot.direction = {1.0f, -1.0f, 0.0f};  // points away: the floor below is outside its 45-degree cone
  spot.outer_cone = 0.3f;
  spot.inner_cone = 0.2f;
  d.lights = {spot};
  {
    const RayScene scene(d);
    EXPECT_EQ(render_frame(scene, cam, {.spp = 1}).at(4, 4).r, 0.0f);
  }
  spot.direction = {0.0f, -1.0f, 0.0f};  // straight down: full intensity inside the inner cone
  d.lights = {spot};
  const RayScene scene(d);
  EXPECT_NEAR(render_frame(scene, cam, {.spp = 1}).at(4, 4).r, 0.5 / std::numbers::pi * 8.0 / 16.0, 1e-4);
}

// White furnace: white Lambert surfaces under a uniform white sky reflect exactly what they
// receive, so every pixel of a converged path-traced image is 1, whatever the geometry.
TEST(Integrator, AlphaMaskAndBlendLetRaysThrough) {
  auto scene_with = [](Material::Alpha mode, float alpha) {
    SceneDesc d = floor_scene(glm::vec3(0.5f));
    Material glass;
    glass.alpha_mode = mode;
    glass.base_alpha = alpha;
    d.materials.push_back(glass);
    Mesh upper;
    upper.name = "upper";
    upper.positions = {{-50, 1, -50}, {50, 1, -50}, {50, 1, 50}, {-50, 1, 50}};
    upper.triangles = {{0, 2, 1}, {0, 3, 2}};
    upper.material = 1;
    d.meshes.push_back(upper);
    return d;
  };
  RenderSettings s{.integrator = Integrator::kPreview, .spp = 1};
  s.aovs.id = true;
  const Camera cam({0, 2, 0}, glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0)), 0.6, 32, 32);
  auto upper_fraction = [&](const SceneDesc& d) {
    const RayScene scene(d);
    const Image img = render_frame(scene, cam, s);
    double n = 0;
    for (float id : img.object_id) n += id == 2.0f;
    return n / static_cast<double>(img.object_id.size());
  };
  EXPECT_EQ(upper_fraction(scene_with(Material::Alpha::kMask, 0.2f)), 0.0);  // below the cutoff: invisible
  EXPECT_EQ(upper_fraction(scene_with(Material::Alpha::kMask, 0.8f)), 1.0);
  EXPECT_EQ(upper_fraction(scene_with(Material::Alpha::kOpaque, 0.0f)), 1.0);
  const double blend = upper_fraction(scene_with(Material::Alpha::kBlend, 0.3f));
  EXPECT_NEAR(blend, 0.3, 0.06);
  EXPECT_EQ(blend, upper_fraction(scene_with(Material::Alpha::kBlend, 0.3f)));  // deterministic
}

// The same boxes, once as two world-space meshes and once as two instances of one prototype,
// render the same depth, normals and coverage; instance hits report their own object ids.
TEST(Integrator, InstancesRenderLikeTheirFlattenedGeometry) {
  auto box = [](const glm::vec3& c, float h) {
    Mesh m;
    m.name = "box";
    const glm::vec3 lo = c - glm::vec3(0.5f, 0.0f, 0.5f), hi = c + glm::vec3(0.5f, h, 0.5f);
    m.positions = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                   {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}, {3, 7, 6}, {3, 6, 2}};
    return m;
  };
  SceneDesc flat = floor_scene(glm::vec3(0.5f));
  flat.meshes.push_back(box({-1.0f, 0.0f, -3.0f}, 1.0f));
  flat.meshes.push_back(box({1.0f, 0.0f, -3.0f}, 2.0f));  // scaled x2 in y
  SceneDesc inst = floor_scene(glm::vec3(0.5f));
  Mesh proto = box({0.0f, 0.0f, 0.0f}, 1.0f);
  proto.prototype = true;
  inst.meshes.push_back(proto);
  glm::mat4 a(1.0f), b(1.0f);
  a[3] = glm::vec4(-1.0f, 0.0f, -3.0f, 1.0f);
  b[1][1] = 2.0f;
  b[3] = glm::vec4(1.0f, 0.0f, -3.0f, 1.0f);
  inst.instances = {{1, a}, {1, b}};
  EXPECT_EQ(inst.triangle_count(), flat.triangle_count());
  RenderSettings s{.integrator = Integrator::kPreview, .spp = 1};
  s.aovs = {.depth = true, .normal = true, .id = true};
  const Camera cam({0, 1.5, 1}, glm::angleAxis(-0.3, glm::dvec3(1, 0, 0)), 0.9, 40, 30);
  const RayScene fs(flat), is(inst);
  const Image fi = render_frame(fs, cam, s), ii = render_frame(is, cam, s);
  int box_pixels = 0;
  for (std::size_t p = 0; p < fi.pixels.size(); ++p) {
    if (std::isinf(fi.depth[p])) {
      EXPECT_TRUE(std::isinf(ii.depth[p]));
    } else {
      EXPECT_NEAR(fi.depth[p], ii.depth[p], 1e-4f * (1.0f + fi.depth[p]));
    }
    EXPECT_LT(glm::length(fi.normal[p] - ii.normal[p]), 1e-4f);
    if (fi.object_id[p] == 2.0f) {
      EXPECT_EQ(ii.object_id[p], 3.0f);  // meshes.size() + 0 + 1
    }
    if (fi.object_id[p] == 3.0f) {
      EXPECT_EQ(ii.object_id[p], 4.0f);
    }
    box_pixels += fi.object_id[p] > 1.0f;
  }
  EXPECT_GT(box_pixels, 50);
}

TEST(Integrator, StatsCountEveryRay) {
  const SceneDesc d = floor_scene(glm::vec3(0.5f));
  const RayScene scene(d);
  FrameStats stats;
  render_frame(scene, down_camera(20, 10), {.spp = 3, .sky_samples = 2}, &stats);
  EXPECT_EQ(stats.camera_rays, 600u);
  EXPECT_EQ(stats.sky_rays, 1200u);
  EXPECT_EQ(stats.shadow_rays, 600u);  // default sun is above the floor
}

}  // namespace
}  // namespace renderer
