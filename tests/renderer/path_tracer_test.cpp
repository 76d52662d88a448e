// Tests of the `path` integrator (renderer/path_tracer.h) through render_frame. Glass, layered
// materials and emitters have their own files (material_layers_test, emitters_test).
#include "renderer/path_tracer.h"

#include "animation/camera_rig.h"
#include "renderer/integrator.h"
#include "scenes/builtin_scenes.h"
#include "scenes/shot.h"
#include "tests/renderer/floor_scene.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>

namespace renderer {
namespace {

using test_support::floor_scene;

// A closed white world (white floor and box under a white sky, no sun): every path carries
// radiance 1, so the image is 1 everywhere up to noise (energy neither lost nor gained).
TEST(PathTracer, PassesTheWhiteFurnace) {
  SceneDesc d = floor_scene(glm::vec3(1.0f));
  Mesh box;
  box.name = "box";
  const glm::vec3 lo(-0.5f, 0.0f, -2.5f), hi(0.5f, 1.0f, -1.5f);
  box.positions = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                   {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  box.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}, {3, 7, 6}, {3, 6, 2}};
  d.meshes.push_back(box);
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky = {.zenith = glm::vec3(1.0f), .horizon = glm::vec3(1.0f), .ground = glm::vec3(1.0f)};
  const RayScene scene(d);
  // Looking at the box and the floor around it from above and in front.
  const Camera cam({0.0, 1.2, 1.0}, glm::angleAxis(-0.5, glm::dvec3(1, 0, 0)), 0.9, 48, 32);
  const Image img = render_frame(scene, cam, {.integrator = Integrator::kPath, .spp = 16, .max_bounces = 64});
  double mean = 0.0;
  for (const auto& p : img.pixels) mean += (p.r + p.g + p.b) / 3.0;
  mean /= static_cast<double>(img.pixels.size());
  EXPECT_NEAR(mean, 1.0, 0.01);
}

TEST(PathTracer, FramesAreBitIdenticalForAnyThreadCount) {
  const scenes::Shot shot = scenes::default_shot();
  const SceneDesc desc = scenes::builtin_scene(shot.scene.builtin);
  const animation::Pose pose = animation::CameraRig(shot.camera).pose(shot.frame_time(60));
  const Camera cam(pose.position, pose.orientation, pose.fov_y_rad, 96, 54);
  const RenderSettings settings{.integrator = Integrator::kPath, .spp = 2, .frame = 60, .max_bounces = 4};
  Image one;
  tbb::task_arena single(1);
  single.execute([&] {
    const RayScene scene(desc, "threads=1");
    one = render_frame(scene, cam, settings);
  });
  const RayScene scene(desc);
  const Image all = render_frame(scene, cam, settings);
  EXPECT_EQ(std::memcmp(one.pixels.data(), all.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
}

}  // namespace
}  // namespace renderer
