// glTF skins: vertices posed by joints, checked against values computed here from the files'
// accessors (tests/gltf_reference.h for the node transforms), on the skinned sample models and
// a small file written here (two joint sets, a scaled joint hierarchy, morph then skin).
#include "animation/deform.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"

#include "tests/gltf_bytes.h"
#include "tests/gltf_reference.h"
#include "tests/scratch.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <gtest/gtest.h>

#include <fstream>

namespace scenes {
namespace {

namespace fs = std::filesystem;

fs::path sample(const std::string& rel) { return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel; }

// Accessor values of any component type as doubles (normalised integers mapped to [0, 1]).
std::vector<double> values(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const tinygltf::BufferView& bv = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const auto n = static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  const auto size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
  const std::size_t stride = bv.byteStride ? bv.byteStride : n * size;
  const unsigned char* base = m.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
  std::vector<double> out;
  for (std::size_t i = 0; i < a.count; ++i) {
    for (std::size_t c = 0; c < n; ++c) {
      const unsigned char* p = base + i * stride + c * size;
      double v = 0;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        float f;
        std::memcpy(&f, p, 4);
        v = f;
      } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
        v = *p / (a.normalized ? 255.0 : 1.0);
      } else {
        std::uint16_t u;
        std::memcpy(&u, p, 2);
        v = u / (a.normalized ? 65535.0 : 1.0);
      }
      out.push_back(v);
    }
  }
  return out;
}

// Where glTF puts vertex k of a skinned primitive at time t: sum_i w_i J_i IBM_i p (weights of
// every set, normalised), and the normal by the inverse transpose of that matrix.
struct Posed {
  std::vector<glm::dvec3> positions, normals;
};
Posed expected_pose(const tinygltf::Model& m, const tinygltf::Node& node, const tinygltf::Primitive& prim, const std::vector<glm::dmat4>& world,
                    const std::vector<double>& morph_weights) {
  const tinygltf::Skin& skin = m.skins[static_cast<std::size_t>(node.skin)];
  std::vector<glm::dmat4> joint(skin.joints.size());
  const std::vector<double> ibm = skin.inverseBindMatrices >= 0 ? values(m, skin.inverseBindMatrices) : std::vector<double>();
  for (std::size_t j = 0; j < joint.size(); ++j) {
    glm::dmat4 b(1.0);
    if (!ibm.empty()) b = glm::make_mat4(ibm.data() + 16 * j);
    joint[j] = world[static_cast<std::size_t>(skin.joints[j])] * b;
  }
  std::vector<double> pos = values(m, prim.attributes.at("POSITION"));
  for (std::size_t t = 0; t < prim.targets.size() && t < morph_weights.size(); ++t) {
    const std::vector<double> d = values(m, prim.targets[t].at("POSITION"));
    for (std::size_t k = 0; k < pos.size(); ++k) pos[k] += morph_weights[t] * d[k];
  }
  const std::vector<double> nrm = prim.attributes.count("NORMAL") ? values(m, prim.attributes.at("NORMAL")) : std::vector<double>();
  const std::size_t nv = pos.size() / 3;
  std::vector<glm::dmat4> skinmat(nv, glm::dmat4(0.0));
  std::vector<double> sum(nv, 0.0);
  for (int set = 0; prim.attributes.count("JOINTS_" + std::to_string(set)); ++set) {
    const std::vector<double> j = values(m, prim.attributes.at("JOINTS_" + std::to_string(set)));
    const std::vector<double> w = values(m, prim.attributes.at("WEIGHTS_" + std::to_string(set)));
    for (std::size_t k = 0; k < nv; ++k)
      for (std::size_t c = 0; c < 4; ++c) {
        skinmat[k] += w[4 * k + c] * joint[static_cast<std::size_t>(j[4 * k + c])];
        sum[k] += w[4 * k + c];
      }
  }
  Posed out;
  for (std::size_t k = 0; k < nv; ++k) {
    const glm::dmat4 s = skinmat[k] / sum[k];
    out.positions.push_back(glm::dvec3(s * glm::dvec4(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2], 1.0)));
    if (!nrm.empty()) {
      out.normals.push_back(glm::normalize(glm::inverseTranspose(glm::dmat3(s)) * glm::dvec3(nrm[3 * k], nrm[3 * k + 1], nrm[3 * k + 2])));
    }
  }
  return out;
}

// Compares every skinned mesh of `g` (posed at t by SceneAnimator::evaluate) with the values
// computed from `model`; returns the largest distance any vertex moved from its rest pose.
double check_pose(const tinygltf::Model& model, const GltfScene& g, double t) {
  const SceneAnimator anim(g.desc, g.motion, g.cameras);
  renderer::SceneDesc d = g.desc;
  anim.evaluate(t, d);
  std::vector<std::vector<double>> weights;
  const std::vector<glm::dmat4> world = test_support::expected_world(model, t, &weights);
  const double diag = glm::length(g.bounds_max - g.bounds_min);
  std::map<int, std::size_t> next_primitive;  // node -> primitives seen
  double moved = 0.0;
  for (const GltfMotion::Skin& k : g.motion.skins) {
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(k.node)];
    const tinygltf::Primitive& prim = model.meshes[static_cast<std::size_t>(node.mesh)].primitives[next_primitive[k.node]++];
    const Posed want = expected_pose(model, node, prim, world, weights[static_cast<std::size_t>(k.node)]);
    const renderer::Mesh& got = d.meshes[k.mesh];
    EXPECT_EQ(got.positions.size(), want.positions.size());
    for (std::size_t v = 0; v < want.positions.size() && v < got.positions.size(); ++v) {
      EXPECT_LT(glm::distance(glm::dvec3(got.positions[v]), want.positions[v]), 2e-5 * diag) << "t " << t << " vertex " << v;
      if (!want.normals.empty()) {
        EXPECT_GT(glm::dot(glm::dvec3(got.normals[v]), want.normals[v]), 1.0 - 1e-6) << "t " << t << " vertex " << v;
      }
      moved = std::max(moved, glm::distance(glm::dvec3(got.positions[v]), glm::dvec3(g.desc.meshes[k.mesh].positions[v])));
    }
  }
  return moved;
}

class SkinConformance : public ::testing::TestWithParam<const char*> {};

TEST_P(SkinConformance, SkinnedVerticesMatchTheSpecificationAtSampleTimes) {
  const fs::path file = sample(GetParam());
  const tinygltf::Model model = test_support::read_model(file);
  const GltfScene g = load_gltf(file);
  ASSERT_FALSE(g.motion.skins.empty());
  for (const GltfMotion::Skin& k : g.motion.skins) EXPECT_TRUE(k.animated);
  double moved = 0.0;
  for (double f : {0.0, 0.13, 0.5, 0.77, 1.0}) moved = std::max(moved, check_pose(model, g, g.motion.start + f * (g.motion.end - g.motion.start)));
  // Not the bind pose: the joints' animation moves the vertices by a good part of the model.
  EXPECT_GT(moved, 0.05 * glm::length(g.bounds_max - g.bounds_min));
}

INSTANTIATE_TEST_SUITE_P(SampleModels, SkinConformance,
                         ::testing::Values("RiggedSimple/RiggedSimple.glb", "SimpleSkin/SimpleSkin.gltf", "CesiumMan/CesiumMan.glb"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return fs::path(p.param).stem().string(); });

class SkinFile : public test_support::ScratchDirTest {
 protected:
  SkinFile() : ScratchDirTest("skin") {}
  // Joints: hips (scale 2, at y = 1) and its child arm (x + 1), the arm turning 0 -> 90 degrees
  // about z over 1 s. Three vertices: on the hips only (set 0), half and half (sets 0 and 1),
  // on the arm only (set 1). A morph target lifts every vertex by z + 1, its weight 0 -> 1 over
  // 1 s. The mesh node sits at x = 100, which skinning ignores.
  fs::path write() const {
    std::vector<unsigned char> b;
    using test_support::append;
    append<float>(b, {0, 1, 0, 2, 1, 0, 4, 1, 0});              // 0: positions
    append<float>(b, {1, 0, 0, 1, 0, 0, 1, 0, 0});              // 36: normals
    append<std::uint8_t>(b, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});  // 72: joints 0
    append<float>(b, {1, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0, 0});  // 84: weights 0
    append<std::uint8_t>(b, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});  // 132: joints 1
    append<float>(b, {0, 0, 0, 0, 0.5f, 0, 0, 0, 1, 0, 0, 0});  // 144: weights 1
    const glm::mat4 hips = glm::translate(glm::dmat4(1.0), {0, 1, 0}) * glm::scale(glm::dmat4(1.0), {2, 2, 2});
    const glm::mat4 arm = hips * glm::mat4(glm::translate(glm::dmat4(1.0), {1, 0, 0}));
    for (const glm::mat4& bind : {hips, arm}) {                 // 192: inverse bind matrices
      const glm::mat4 ibm = glm::inverse(bind);
      for (int c = 0; c < 4; ++c) append<float>(b, {ibm[c][0], ibm[c][1], ibm[c][2], ibm[c][3]});
    }
    append<float>(b, {0, 0, 1, 0, 0, 1, 0, 0, 1});              // 320: morph target
    append<float>(b, {0, 1});                                   // 356: key times
    const float s = std::sqrt(0.5f);
    append<float>(b, {0, 0, 0, 1, 0, 0, s, s});                 // 364: rotations x y z w
    append<float>(b, {0, 1});                                   // 396: morph weights
    const std::string json = R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + test_support::data_uri(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": )" + std::to_string(b.size()) + R"(}],
      "accessors": [
        {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 1, 0], "max": [4, 1, 0]},
        {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 0, "byteOffset": 72, "componentType": 5121, "count": 3, "type": "VEC4"},
        {"bufferView": 0, "byteOffset": 84, "componentType": 5126, "count": 3, "type": "VEC4"},
        {"bufferView": 0, "byteOffset": 132, "componentType": 5121, "count": 3, "type": "VEC4"},
        {"bufferView": 0, "byteOffset": 144, "componentType": 5126, "count": 3, "type": "VEC4"},
        {"bufferView": 0, "byteOffset": 192, "componentType": 5126, "count": 2, "type": "MAT4"},
        {"bufferView": 0, "byteOffset": 320, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 1], "max": [0, 0, 1]},
        {"bufferView": 0, "byteOffset": 356, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
        {"bufferView": 0, "byteOffset": 364, "componentType": 5126, "count": 2, "type": "VEC4"},
        {"bufferView": 0, "byteOffset": 396, "componentType": 5126, "count": 2, "type": "SCALAR"}],
      "meshes": [{"name": "skinned", "weights": [0], "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 2, "WEIGHTS_0": 3,
                  "JOINTS_1": 4, "WEIGHTS_1": 5}, "targets": [{"POSITION": 7}]}]}],
      "skins": [{"joints": [0, 1], "inverseBindMatrices": 6, "skeleton": 0}],
      "nodes": [{"name": "hips", "translation": [0, 1, 0], "scale": [2, 2, 2], "children": [1]},
                {"name": "arm", "translation": [1, 0, 0]},
                {"name": "body", "mesh": 0, "skin": 0, "translation": [100, 0, 0]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}, {"sampler": 1, "target": {"node": 2, "path": "weights"}}],
                      "samplers": [{"input": 8, "output": 9}, {"input": 8, "output": 10}]}],
      "scenes": [{"nodes": [0, 2]}], "scene": 0})";
    std::ofstream(dir_ / "skin.gltf") << json;
    return dir_ / "skin.gltf";
  }
};

TEST_F(SkinFile, TwoJointSetsAScaledHierarchyAndMorphThenSkin) {
  const GltfScene g = load_gltf(write());
  ASSERT_EQ(g.motion.skins.size(), 1u);
  const renderer::Mesh& rest = g.desc.meshes[g.motion.skins[0].mesh];
  // At rest the joints are in their bind pose: the vertices as stored (the node's x = 100 ignored).
  EXPECT_EQ(rest.positions, (std::vector<glm::vec3>{{0, 1, 0}, {2, 1, 0}, {4, 1, 0}}));
  const SceneAnimator anim(g.desc, g.motion, g.cameras);
  renderer::SceneDesc d = g.desc;
  anim.evaluate(0.5, d);
  // At t = 0.5: weight 0.5 lifts z by 0.5; the arm is turned 45 degrees about z at its joint,
  // which sits at world (2, 1, 0) (hips at y = 1 scaled 2, arm 1 further along x).
  const glm::dvec3 pivot(2, 1, 0);
  const double c = std::sqrt(0.5);
  auto turn = [&](glm::dvec3 p) { const glm::dvec3 r = p - pivot; return pivot + glm::dvec3(c * r.x - c * r.y, c * r.x + c * r.y, r.z); };
  const std::vector<glm::dvec3> want = {{0, 1, 0.5}, 0.5 * glm::dvec3(2, 1, 0.5) + 0.5 * turn({2, 1, 0.5}), turn({4, 1, 0.5})};
  const renderer::Mesh& posed = d.meshes[g.motion.skins[0].mesh];
  for (std::size_t k = 0; k < 3; ++k) EXPECT_LT(glm::distance(glm::dvec3(posed.positions[k]), want[k]), 1e-6) << k;
  EXPECT_LT(glm::distance(glm::dvec3(posed.normals[2]), glm::dvec3(c, c, 0)), 1e-6);  // the arm's normal turned with it
  EXPECT_LT(glm::distance(glm::dvec3(posed.normals[0]), glm::dvec3(1, 0, 0)), 1e-6);  // the hips' did not
  // The same as the independent evaluation from the accessors.
  check_pose(test_support::read_model(dir_ / "skin.gltf"), g, 0.5);
}

TEST_F(SkinFile, DeformersApplyAfterSkinning) {
  const std::string text = R"({"scene": {"gltf": ")" + write().string() + R"("},
      "camera": {"path": {"type": "linear", "points": [[0, 1, 20], [1, 1, 20]]}, "timing": {"duration": 1}},
      "deform": [{"type": "twist", "target": "skinned", "axis": "x", "angle_deg": 40}]})";
  const Shot shot = parse_shot(text, "s.json", "/");
  SceneAnimator anim;
  renderer::SceneDesc rest = load_scene(shot.scene, nullptr, nullptr, &anim);
  renderer::SceneDesc plain = rest;
  SceneAnimator plain_anim;
  load_scene(shot.scene, nullptr, nullptr, &plain_anim);
  const std::vector<glm::vec3> pts = rest.meshes[0].positions;
  const animation::Box box = animation::bounds_of(std::span<const glm::vec3>(pts));
  anim.set_deformers(shot.deform, rest, shot.source);
  anim.mark_dynamic(rest);
  EXPECT_TRUE(rest.meshes[0].dynamic);
  renderer::SceneDesc at = rest, skinned_only = plain;
  anim.evaluate(0.5, at);
  plain_anim.evaluate(0.5, skinned_only);
  const animation::Deformation twist(shot.deform[0].spec, box, 0.5);
  for (std::size_t k = 0; k < 3; ++k) {
    const glm::dvec3 want = twist.apply(glm::dvec3(skinned_only.meshes[0].positions[k]));
    EXPECT_LT(glm::distance(glm::dvec3(at.meshes[0].positions[k]), want), 1e-5) << k;
  }
  EXPECT_GT(glm::distance(at.meshes[0].positions[2], skinned_only.meshes[0].positions[2]), 1e-3f);  // the twist did something
}

TEST_F(SkinFile, BadSkinsAreRefusedWithTheElementNamed) {
  const fs::path file = write();
  std::ifstream in(file);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    std::ofstream(dir_ / "bad.gltf") << s;
    try {
      load_gltf(dir_ / "bad.gltf");
    } catch (const InputError& e) {
      return e.where() + ": " + e.message();
    }
    return std::string("loaded");
  };
  EXPECT_NE(refused(R"("joints": [0, 1])", R"("joints": [0, 7])").find("skins[0].joints[1]: no such node"), std::string::npos);
  EXPECT_NE(refused(R"("joints": [0, 1])", R"("joints": [0])").find("JOINTS_1: joint 1 is not one of the skin's 1 joints"), std::string::npos);
  EXPECT_NE(refused(R"("JOINTS_1": 4, "WEIGHTS_1": 5)", R"("JOINTS_1": 4)").find("come in pairs"), std::string::npos);
  EXPECT_NE(refused(R"("skin": 0,)", R"("skin": 3,)").find("skins[3]: no such skin"), std::string::npos);
  EXPECT_NE(refused(R"("JOINTS_0": 2, "WEIGHTS_0": 3,)", "").find("JOINTS_0 and WEIGHTS_0"), std::string::npos);
}

}  // namespace
}  // namespace scenes
