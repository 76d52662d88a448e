// Conformance of glTF animation against values computed here, independently, from the files'
// accessors (tinygltf directly) with the glTF 2.0 Appendix C formulas.
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"
#include "tests/gltf_reference.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>

namespace scenes {
namespace {

std::filesystem::path sample(const std::string& rel) {
  return std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel;
}

using test_support::expected_world;
using test_support::floats;
using test_support::read_model;

class Conformance : public ::testing::TestWithParam<const char*> {};

TEST_P(Conformance, NodeTransformsAndWeightsMatchTheSpecificationAtSampleTimes) {
  const std::filesystem::path file = sample(GetParam());
  const tinygltf::Model model = read_model(file);
  const GltfScene g = load_gltf(file);
  ASSERT_TRUE(g.motion.animated());
  ASSERT_EQ(g.motion.animations.size(), model.animations.size());
  // Every key time, the midpoints between keys, and times outside the range.
  std::vector<double> times = {g.motion.start - 0.5, g.motion.end + 0.5};
  for (const tinygltf::Animation& a : model.animations)
    for (const tinygltf::AnimationSampler& s : a.samplers) {
      const std::vector<float> in = floats(model, s.input);
      for (std::size_t k = 0; k < in.size(); ++k) {
        times.push_back(in[k]);
        if (k + 1 < in.size()) times.push_back(0.5 * (in[k] + in[k + 1])), times.push_back(0.75 * in[k] + 0.25 * in[k + 1]);
      }
    }
  int checked = 0;
  for (double t : times) {
    std::vector<std::vector<double>> want_w, got_w;
    const std::vector<glm::dmat4> want = expected_world(model, t, &want_w);
    const std::vector<glm::dmat4> got = g.motion.world_transforms(t, &got_w);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ASSERT_NEAR(got[i][c][r], want[i][c][r], 1e-5 * (1.0 + std::abs(want[i][c][r]))) << "node " << i << " t " << t;
      ASSERT_EQ(got_w[i].size(), want_w[i].size()) << "node " << i;
      for (std::size_t k = 0; k < want_w[i].size(); ++k) ASSERT_NEAR(got_w[i][k], want_w[i][k], 1e-6) << "node " << i << " t " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(SampleModels, Conformance,
                         ::testing::Values("InterpolationTest/InterpolationTest.glb", "BoxAnimated/BoxAnimated.glb",
                                           "AnimatedMorphCube/AnimatedMorphCube.glb", "SimpleMorph/SimpleMorph.gltf",
                                           "MorphStressTest/MorphStressTest.glb", "AnimatedTriangle/AnimatedTriangle.gltf"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::filesystem::path(p.param).stem().string(); });

TEST(GltfAnimation, AnimationsAreSelectedByNameIndexAllOrNone) {
  const std::filesystem::path file = sample("InterpolationTest/InterpolationTest.glb");
  const tinygltf::Model model = read_model(file);
  ASSERT_GT(model.animations.size(), 1u);
  GltfOptions none;
  none.animation = "none";
  EXPECT_FALSE(load_gltf(file, none).motion.animated());
  GltfOptions one;
  one.animation = model.animations[1].name;
  const GltfScene g = load_gltf(file, one);
  ASSERT_EQ(g.motion.animations.size(), 1u);
  EXPECT_EQ(g.motion.animations[0], model.animations[1].name);
  one.animation = "1";
  EXPECT_EQ(load_gltf(file, one).motion.channels.size(), g.motion.channels.size());
  one.animation = "no such";
  try {
    load_gltf(file, one);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "animations");
    EXPECT_NE(std::string(e.what()).find(model.animations[0].name), std::string::npos);  // lists the names
  }
}

TEST(GltfAnimation, MorphedVerticesAreBasePlusWeightedTargets) {
  const std::filesystem::path file = sample("AnimatedMorphCube/AnimatedMorphCube.glb");
  const GltfScene g = load_gltf(file);
  ASSERT_FALSE(g.motion.morphs.empty());
  const SceneAnimator anim(g.desc, g.motion, g.cameras);
  for (double t : {0.0, 0.4, 1.3, 5.0}) {
    renderer::SceneDesc d = g.desc;
    anim.evaluate(t, d);
    std::vector<std::vector<double>> w;
    g.motion.world_transforms(t, &w);
    for (const GltfMotion::Morph& m : g.motion.morphs) {
      if (!m.animated) continue;
      const std::vector<double>& wn = w[static_cast<std::size_t>(m.node)];
      for (std::size_t k = 0; k < m.base_positions.size(); k += 7) {
        glm::dvec3 want(m.base_positions[k]);
        for (std::size_t i = 0; i < wn.size(); ++i) want += wn[i] * glm::dvec3(m.position_deltas[i][k]);
        EXPECT_LT(glm::distance(glm::dvec3(d.meshes[m.mesh].positions[k]), want), 1e-5) << t;
      }
    }
  }
}

// Renders a frame of an animated scene after bringing `scene` to time t.
renderer::Image frame_at(const SceneAnimator& anim, renderer::RayScene& scene, double t, const renderer::Camera& cam) {
  anim.apply(t, scene);
  renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
  s.aovs.depth = true;
  return renderer::render_frame(scene, cam, s);
}

TEST(GltfAnimation, UpdatedScenesRenderTheSameWhateverTheFrameOrder) {
  // BoxAnimated moves instances only; AnimatedMorphCube refits a morphing mesh, RiggedSimple a skinned one.
  for (const char* rel : {"BoxAnimated/BoxAnimated.glb", "AnimatedMorphCube/AnimatedMorphCube.glb", "RiggedSimple/RiggedSimple.glb"}) {
    SCOPED_TRACE(rel);
    GltfScene g = load_gltf(sample(rel));
    const SceneAnimator anim(g.desc, g.motion, g.cameras);
    anim.mark_dynamic(g.desc);
    const glm::dvec3 centre = 0.5 * (g.bounds_min + g.bounds_max);
    const double radius = glm::length(g.bounds_max - g.bounds_min);
    const glm::dvec3 eye = centre + glm::dvec3(0.6, 0.5, 1.0) * radius;
    const glm::dquat look = glm::quatLookAt(glm::normalize(centre - eye), glm::dvec3(0, 1, 0));
    const renderer::Camera cam(eye, look, 0.9, 48, 32);
    const double t0 = g.motion.start + 0.13 * (g.motion.end - g.motion.start), t1 = g.motion.start + 0.41 * (g.motion.end - g.motion.start);
    renderer::RayScene a(g.desc);
    const renderer::Image a0 = frame_at(anim, a, t0, cam);
    const renderer::Image a1 = frame_at(anim, a, t1, cam);
    const renderer::Image a0_again = frame_at(anim, a, t0, cam);
    renderer::RayScene b(g.desc);
    const renderer::Image b1 = frame_at(anim, b, t1, cam);
    std::size_t seen = 0;
    for (float z : a0.depth) seen += !std::isinf(z);
    EXPECT_GT(seen, a0.depth.size() / 20);
    EXPECT_NE(a0.depth, a1.depth);  // it moves
    EXPECT_EQ(a0.pixels, a0_again.pixels);
    EXPECT_EQ(a0.depth, a0_again.depth);
    EXPECT_EQ(a1.pixels, b1.pixels);  // a fresh scene brought straight to t1
    EXPECT_EQ(a1.depth, b1.depth);
    // The same as a static scene built from the evaluated state.
    renderer::SceneDesc evaluated = g.desc;
    anim.evaluate(t1, evaluated);
    for (auto& m : evaluated.meshes) m.dynamic = false;
    for (auto& i : evaluated.instances) i.dynamic = false;
    const renderer::RayScene still(evaluated);
    renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
    s.aovs.depth = true;
    const renderer::Image c1 = renderer::render_frame(still, cam, s);
    EXPECT_EQ(a1.depth, c1.depth);
  }
}

TEST(GltfAnimation, AnAnimatedCameraFollowsItsNodeAndSeesAnObjectMovingWithIt) {
  // SimpleDolly: an orthographic camera node and a cube translated by the same animation, so
  // the cube stays put in the picture while the world moves.
  const std::filesystem::path file = sample("SimpleDolly/simple-dolly.gltf");
  const std::string text = R"({"scene": {"gltf": ")" + file.string() + R"(", "use_camera": "Camera"},
                               "camera": {"timing": {"duration": 2}}, "output": {"fps": 4, "resolution": [40, 24]}})";
  Shot shot = parse_shot(text, "s.json", "/");
  std::vector<GltfCamera> cameras;
  SceneAnimator anim;
  renderer::SceneDesc desc = load_scene(shot.scene, &cameras, nullptr, &anim);
  ASSERT_TRUE(anim.animated());
  use_scene_camera(shot, cameras, &anim);
  ASSERT_TRUE(shot.camera.samples);
  EXPECT_EQ(shot.camera.samples->times.size(), static_cast<std::size_t>(shot.frame_count()));
  EXPECT_GT(shot.camera.ortho_height, 0.0);
  const animation::CameraRig rig(shot.camera);
  renderer::RayScene scene(desc);
  std::vector<renderer::Image> frames;
  for (int f : {0, 3, 6}) {
    const double t = shot.frame_time(f);
    const animation::Pose p = rig.pose(t);
    const std::optional<GltfCamera> c = anim.camera("Camera", t);
    ASSERT_TRUE(c);
    EXPECT_LT(glm::distance(p.position, c->position), 1e-9);
    anim.apply(t, scene);
    renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
    s.aovs.depth = s.aovs.id = true;
    frames.push_back(renderer::render_frame(scene, shot_camera(shot, p), s));
  }
  EXPECT_GT(glm::distance(rig.pose(0.0).position, rig.pose(shot.frame_time(6)).position), 0.1);  // the camera moved
  // The torus (an instance: object ids past the meshes) covers the same pixels at the same
  // depth in every frame; the static ground below does not keep its depth.
  const auto torus = [&](const renderer::Image& im, std::size_t i) { return im.object_id[i] > static_cast<float>(desc.meshes.size()); };
  std::size_t covered = 0, ground_changed = 0;
  for (std::size_t i = 0; i < frames[0].depth.size(); ++i) {
    for (const renderer::Image& later : {frames[1], frames[2]}) {
      ASSERT_EQ(torus(frames[0], i), torus(later, i)) << "pixel " << i;
      if (torus(frames[0], i)) {
        EXPECT_NEAR(later.depth[i], frames[0].depth[i], 1e-4f);
      }
    }
    covered += torus(frames[0], i);
    ground_changed += !torus(frames[0], i) && std::abs(frames[2].depth[i] - frames[0].depth[i]) > 1e-3f;
  }
  EXPECT_GT(covered, 20u);
  EXPECT_GT(ground_changed, 100u);
}

}  // namespace
}  // namespace scenes
