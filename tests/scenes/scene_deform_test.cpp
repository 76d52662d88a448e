// Deformers and blends applied to a loaded scene (SceneAnimator), and the export command's data.
#include "animation/deform.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "scenes/builtin_scenes.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <filesystem>

namespace scenes {
namespace {

std::string tower_shot(const std::string& deform) {
  return R"({"scene": {"builtin": "tower"}, "camera": {"path": {"type": "linear", "points": [[0, 10, 40], [1, 10, 40]]},
             "timing": {"duration": 2}}, "deform": )" + deform + "}";
}

TEST(SceneDeform, AnimatedDeformersUpdateTheirTargetsEveryFrameAndLeaveTheRestAlone) {
  const Shot shot = parse_shot(tower_shot(R"([{"type": "twist", "target": "tower", "angle_deg": [[0, 0], [2, 90]]}])"), "s.json", "/");
  SceneAnimator anim;
  renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
  const renderer::SceneDesc original = rest;
  anim.set_deformers(shot.deform, rest, shot.source);
  anim.mark_dynamic(rest);
  EXPECT_TRUE(anim.animated());
  EXPECT_EQ(anim.deformed_meshes(), 2u);  // tower/concrete and tower/glass, not the ground
  for (const renderer::Mesh& m : rest.meshes) EXPECT_EQ(m.dynamic, m.name.rfind("tower/", 0) == 0) << m.name;
  // The box is the target's rest bounds over both meshes; every vertex moves as the formula says.
  std::vector<glm::vec3> pts;
  for (const renderer::Mesh& m : original.meshes)
    if (m.name.rfind("tower/", 0) == 0) pts.insert(pts.end(), m.positions.begin(), m.positions.end());
  const animation::Box box = animation::bounds_of(std::span<const glm::vec3>(pts));
  renderer::SceneDesc at = rest;
  anim.evaluate(1.3, at);
  const animation::Deformation twist(shot.deform[0].spec, box, 1.3);
  for (std::size_t i = 0; i < rest.meshes.size(); ++i) {
    const renderer::Mesh& a = original.meshes[i];
    const renderer::Mesh& b = at.meshes[i];
    for (std::size_t k = 0; k < a.positions.size(); k += 97) {
      const glm::dvec3 want = rest.meshes[i].dynamic ? twist.apply(glm::dvec3(a.positions[k])) : glm::dvec3(a.positions[k]);
      EXPECT_LT(glm::distance(glm::dvec3(b.positions[k]), want), 1e-4) << a.name << " " << k;
      EXPECT_NEAR(glm::length(b.normals[k]), 1.0f, 1e-5f);
    }
  }
  // The top of the tower turned by the keyed angle at t = 1.3 s (58.5 degrees at w = +1); a
  // wall normal turns with it about the axis (seen from above: the twist's shear also tilts it
  // a little out of the horizontal, which the cofactor normal keeps).
  const renderer::Mesh& glass0 = original.meshes[2];
  const renderer::Mesh& glass1 = at.meshes[2];
  std::size_t top = 0;
  for (std::size_t k = 0; k < glass0.positions.size(); ++k)
    if (glass0.positions[k].y > glass0.positions[top].y) top = k;
  const glm::dvec2 n0 = glm::normalize(glm::dvec2(glass0.normals[top].x, glass0.normals[top].z));
  const glm::dvec2 n1 = glm::normalize(glm::dvec2(glass1.normals[top].x, glass1.normals[top].z));
  const double turned = std::acos(std::clamp(glm::dot(n0, n1), -1.0, 1.0));
  EXPECT_GT(std::abs(glass1.normals[top].y), 1e-3f);  // tilted by the shear
  const double w_top = (2.0 * glass0.positions[top].y - (box.min.y + box.max.y)) / (box.max.y - box.min.y);
  EXPECT_NEAR(turned, (w_top + 1.0) * 0.5 * glm::radians(58.5), 1e-4);
}

TEST(SceneDeform, DeformedFramesAreTheSameWhateverTheFrameOrder) {
  const Shot shot = parse_shot(tower_shot(R"([{"type": "twist", "target": "tower", "angle_deg": [[0, 0], [2, 180]]},
                                              {"type": "bend", "target": "tower", "angle_deg": [[0, 0], [2, 60]]}])"), "s.json", "/");
  SceneAnimator anim;
  renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
  anim.set_deformers(shot.deform, rest, shot.source);
  anim.mark_dynamic(rest);
  const renderer::Camera cam({0, 12, 40}, glm::dquat(1, 0, 0, 0), 0.8, 40, 30);
  renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
  s.aovs.depth = true;
  auto frame = [&](renderer::RayScene& scene, double t) {
    anim.apply(t, scene);
    return renderer::render_frame(scene, cam, s);
  };
  renderer::RayScene a(rest);
  std::vector<renderer::Image> seq;
  for (double t : {0.2, 0.4, 0.6, 1.9}) seq.push_back(frame(a, t));  // refits, then a rebuild
  renderer::RayScene b(rest);
  const renderer::Image direct = frame(b, 1.9);
  EXPECT_EQ(seq.back().pixels, direct.pixels);
  EXPECT_EQ(seq.back().depth, direct.depth);
  EXPECT_NE(seq.front().depth, seq.back().depth);
}

TEST(SceneDeform, ConstantDeformersAreAppliedOnceAndStayStatic) {
  const Shot shot = parse_shot(tower_shot(R"([{"type": "taper", "target": "tower/glass", "profile": "linear", "end_scale": 0.5}])"), "s.json", "/");
  SceneAnimator anim;
  renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
  const renderer::SceneDesc original = rest;
  anim.set_deformers(shot.deform, rest, shot.source);
  EXPECT_FALSE(anim.animated());
  EXPECT_EQ(anim.deformed_meshes(), 0u);
  EXPECT_NE(rest.meshes[2].positions, original.meshes[2].positions);  // tapered in place
  EXPECT_EQ(rest.meshes[1].positions, original.meshes[1].positions);  // tower/concrete untouched
}

TEST(SceneDeform, BadTargetsNameTheirJsonPointer) {
  const auto error_of = [](const std::string& text) {
    Shot shot = parse_shot(text, "s.json", "/");
    SceneAnimator anim;
    renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
    try {
      anim.set_deformers(shot.deform, rest, shot.source);
    } catch (const InputError& e) {
      return std::make_pair(e.where(), std::string(e.what()));
    }
    return std::make_pair(std::string(), std::string());
  };
  auto [where, what] = error_of(tower_shot(R"([{"type": "twist", "target": "towr", "angle_deg": 10}])"));
  EXPECT_EQ(where, "/deform/0/target");
  EXPECT_NE(what.find("tower/glass"), std::string::npos);  // lists what there is
  std::tie(where, what) = error_of(tower_shot(R"([{"type": "blend", "target": "ground", "shapes": [0], "weights": [1]}])"));
  EXPECT_EQ(where, "/deform/0/shapes");
  // An animated glTF node is an instance: not deformable, and the message says why.
  const std::filesystem::path box = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "BoxAnimated" / "BoxAnimated.glb";
  std::tie(where, what) = error_of(R"({"scene": {"gltf": ")" + box.string() + R"("}, "camera": {"path": {"type": "linear", "points": [[0, 0, 5], [1, 0, 5]]},
      "timing": {"duration": 1}}, "deform": [{"type": "twist", "target": "nodes[2]", "angle_deg": 10}]})");
  EXPECT_EQ(where, "/deform/0/target");
  EXPECT_NE(what.find("instanced or animated"), std::string::npos);
}

TEST(SceneDeform, BlendsAreAffineCombinationsOfTheBaseAndTheMorphTargets) {
  // SimpleMorph without its animation: a baked mesh with two targets.
  const std::filesystem::path file = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "SimpleMorph" / "SimpleMorph.gltf";
  const std::string text = R"({"scene": {"gltf": ")" + file.string() + R"(", "animation": "none"},
      "camera": {"path": {"type": "linear", "points": [[0, 0, 5], [1, 0, 5]]}, "timing": {"duration": 2}},
      "deform": [{"type": "blend", "target": "mesh0", "shapes": [0, 1], "weights": [[0, [0, 0]], [1, [1, 0]], [2, [0.5, 2]]]}]})";
  const Shot shot = parse_shot(text, "s.json", "/");
  SceneAnimator anim;
  renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
  anim.set_deformers(shot.deform, rest, shot.source);
  ASSERT_TRUE(anim.animated());
  // The apex: base (0.5, 0.5, 0), targets (-1, 1, 0) and (1, 1, 0) as deltas (see the loader test).
  for (const auto& [t, w0, w1] : {std::tuple{0.0, 0.0, 0.0}, std::tuple{1.0, 1.0, 0.0}, std::tuple{2.0, 0.5, 2.0}}) {
    renderer::SceneDesc d = rest;
    anim.evaluate(t, d);
    const glm::vec3 want = glm::vec3(0.5f, 0.5f, 0.0f) + static_cast<float>(w0) * glm::vec3(-1, 1, 0) + static_cast<float>(w1) * glm::vec3(1, 1, 0);
    EXPECT_LT(glm::distance(d.meshes[0].positions[2], want), 1e-5f) << t;  // w = 2 extrapolates
  }
}

}  // namespace
}  // namespace scenes
