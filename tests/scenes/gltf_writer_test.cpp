#include "scenes/gltf_writer.h"

#include "renderer/error.h"
#include "scenes/builtin_scenes.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/mesh_builder.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include "tests/scenes/pattern_check.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

namespace scenes {
namespace {

namespace fs = std::filesystem;

constexpr double kPos = 1e-6;

fs::path sample(const std::string& rel) { return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel; }

class GltfWriter : public test_support::ScratchDirTest {
 protected:
  GltfWriter() : ScratchDirTest("gltfw") {}
};

// A small scene: a box and an icosphere in world space, a prototype placed twice (once
// mirrored), a textured material with a uv transform, an emissive one, a point and a spot light.
renderer::SceneDesc small_scene() {
  renderer::SceneDesc d;
  renderer::Material plain;
  plain.base_color = {0.2f, 0.4f, 0.6f};
  plain.metallic = 0.25f;
  plain.roughness = 0.75f;
  d.materials.push_back(plain);
  renderer::Material glow;
  glow.base_color = {0.9f, 0.1f, 0.1f};
  glow.emissive = {4.0f, 2.0f, 1.0f};
  glow.alpha_mode = renderer::Material::Alpha::kMask;
  glow.alpha_cutoff = 0.3f;
  glow.base_alpha = 0.8f;
  d.materials.push_back(glow);
  renderer::Material textured;
  textured.base_color = {1.0f, 1.0f, 1.0f};
  textured.base_color_map.texture = 0;
  const double rot = 0.3;
  const glm::dmat3 T(1, 0, 0, 0, 1, 0, 0.25, -0.5, 1);
  const glm::dmat3 R(std::cos(rot), -std::sin(rot), 0, std::sin(rot), std::cos(rot), 0, 0, 0, 1);
  const glm::dmat3 S(2.0, 0, 0, 0, 0.5, 0, 0, 0, 1);
  textured.base_color_map.transform = glm::mat3(T * R * S);
  textured.occlusion_map.texture = 0;  // the same texture as data: a second, linear image
  textured.occlusion_strength = 0.5f;
  textured.alpha_mode = renderer::Material::Alpha::kBlend;
  d.materials.push_back(textured);
  std::mt19937 rng(4);
  std::vector<std::uint8_t> bytes(5 * 3 * 4);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng() & 0xff);
  d.textures.push_back(renderer::Texture::from_8bit(5, 3, 4, bytes, true, renderer::Wrap::kClamp, renderer::Wrap::kMirror));

  renderer::Mesh box;
  box.name = "box";
  add_box(box, {-1, 0, -1}, {1, 2, 1}, true);
  box.material = 0;
  d.meshes.push_back(box);
  renderer::Mesh ball;
  ball.name = "ball";
  add_icosphere(ball, {3, 1, 0}, 0.5f, 1);
  ball.material = 1;
  ball.uv0.resize(ball.positions.size());
  for (std::size_t i = 0; i < ball.positions.size(); ++i) ball.uv0[i] = glm::vec2(ball.positions[i].x, ball.positions[i].z);
  ball.tangents.assign(ball.positions.size(), glm::vec4(1, 0, 0, -1));
  d.meshes.push_back(ball);
  renderer::Mesh proto;
  proto.name = "proto";
  add_cylinder(proto, {0, 0, 0}, 0.3f, 1.0f, 8);
  proto.material = 2;
  proto.prototype = true;
  proto.uv0.assign(proto.positions.size(), glm::vec2(0.5f, 0.25f));
  d.meshes.push_back(proto);
  d.instances.push_back({2, glm::mat4(glm::translate(glm::dmat4(1.0), {5, 0, 0}) * glm::rotate(glm::dmat4(1.0), 0.7, {0, 1, 0}))});
  d.instances.push_back({2, glm::mat4(glm::translate(glm::dmat4(1.0), {-5, 0, 2}) * glm::scale(glm::dmat4(1.0), {-1, 2, 1}))});

  renderer::Light point;
  point.position = {1, 4, 2};
  point.intensity = {30, 20, 10};
  point.range = 12;
  d.lights.push_back(point);
  renderer::Light spot;
  spot.type = renderer::Light::Type::kSpot;
  spot.position = {0, 5, 0};
  spot.direction = glm::normalize(glm::vec3(0.2f, -1.0f, 0.1f));
  spot.intensity = {50, 50, 50};
  spot.inner_cone = 0.2f;
  spot.outer_cone = 0.5f;
  d.lights.push_back(spot);
  d.sun.irradiance = glm::vec3(0.0f);
  return d;
}

ExportCamera test_camera() {
  ExportCamera c;
  c.position = {2.0, 3.0, 9.0};
  c.orientation = glm::normalize(glm::dquat(0.95, -0.1, 0.2, 0.05));
  c.fov_y_rad = 0.7;
  c.aspect = 16.0 / 9.0;
  return c;
}

// The meshes as they are drawn, in the writer's order: world meshes, then instances baked.
std::vector<renderer::Mesh> drawn(const renderer::SceneDesc& d) {
  std::vector<renderer::Mesh> out;
  for (const auto& m : d.meshes) {
    if (!m.prototype) out.push_back(m);
  }
  for (const auto& inst : d.instances) {
    renderer::Mesh m = d.meshes[inst.mesh];
    const glm::dmat4 xf(inst.transform);
    const glm::dmat3 nm = glm::inverseTranspose(glm::dmat3(xf));
    for (auto& p : m.positions) p = glm::vec3(xf * glm::dvec4(glm::dvec3(p), 1.0));
    for (auto& n : m.normals) n = glm::vec3(glm::normalize(nm * glm::dvec3(n)));
    if (glm::determinant(glm::dmat3(xf)) < 0.0) {
      for (auto& t : m.triangles) std::swap(t.y, t.z);
    }
    out.push_back(m);
  }
  return out;
}

void expect_same_geometry(const renderer::SceneDesc& expected, const renderer::SceneDesc& got) {
  const std::vector<renderer::Mesh> want = drawn(expected);
  ASSERT_EQ(got.meshes.size(), want.size());
  EXPECT_TRUE(got.instances.empty());
  EXPECT_EQ(got.triangle_count(), expected.triangle_count());
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE("mesh " + std::to_string(i));
    const renderer::Mesh& a = want[i];
    const renderer::Mesh& b = got.meshes[i];
    ASSERT_EQ(b.positions.size(), a.positions.size());
    ASSERT_EQ(b.triangles.size(), a.triangles.size());
    EXPECT_EQ(b.triangles, a.triangles);
    EXPECT_EQ(b.material, a.material);
    for (std::size_t k = 0; k < a.positions.size(); ++k) {
      EXPECT_LT(glm::length(b.positions[k] - a.positions[k]), kPos * (1.0 + glm::length(a.positions[k])));
    }
    ASSERT_EQ(b.normals.size(), a.normals.size());
    for (std::size_t k = 0; k < a.normals.size(); ++k) EXPECT_LT(glm::length(b.normals[k] - a.normals[k]), 1e-6);
    ASSERT_EQ(b.uv0.size(), a.uv0.size());
    for (std::size_t k = 0; k < a.uv0.size(); ++k) EXPECT_EQ(b.uv0[k], a.uv0[k]);
  }
}

TEST_F(GltfWriter, SmallSceneLoadsBackWithTheSameGeometryMaterialsLightsAndCamera) {
  const renderer::SceneDesc d = small_scene();
  for (const char* name : {"scene.glb", "scene.gltf"}) {
    SCOPED_TRACE(name);
    const fs::path file = dir_ / name;
    write_gltf(file, d, test_camera(), nullptr);
    const GltfScene g = load_gltf(file);
    EXPECT_TRUE(g.warnings.empty());
    expect_same_geometry(d, g.desc);
    // Tangents of the ball (world space, identity) come back; the mesh without TANGENT gets none
    // unless it has a normal map.
    ASSERT_EQ(g.desc.meshes[1].tangents.size(), d.meshes[1].tangents.size());
    EXPECT_EQ(g.desc.meshes[1].tangents[0], glm::vec4(1, 0, 0, -1));

    // Materials (the loader appends glTF's default material at the end).
    ASSERT_EQ(g.desc.materials.size(), d.materials.size() + 1);
    for (std::size_t i = 0; i < d.materials.size(); ++i) {
      SCOPED_TRACE("material " + std::to_string(i));
      const renderer::Material& a = d.materials[i];
      const renderer::Material& b = g.desc.materials[i];
      EXPECT_LT(glm::length(b.base_color - a.base_color), 1e-6);
      EXPECT_NEAR(b.base_alpha, a.base_alpha, 1e-6);
      EXPECT_NEAR(b.metallic, a.metallic, 1e-6);
      EXPECT_NEAR(b.roughness, a.roughness, 1e-6);
      EXPECT_LT(glm::length(b.emissive - a.emissive), 1e-5);
      EXPECT_EQ(b.alpha_mode, a.alpha_mode);
      if (a.alpha_mode == renderer::Material::Alpha::kMask) {
        EXPECT_NEAR(b.alpha_cutoff, a.alpha_cutoff, 1e-6);
      }
    }
    // The texture: same texels after the 8-bit round trip, wrap modes, uv transform.
    const renderer::Material& tm = g.desc.materials[2];
    ASSERT_GE(tm.base_color_map.texture, 0);
    ASSERT_GE(tm.occlusion_map.texture, 0);
    EXPECT_NE(tm.base_color_map.texture, tm.occlusion_map.texture);  // sRGB and linear images
    EXPECT_NEAR(tm.occlusion_strength, 0.5f, 1e-6);
    for (int t : {tm.base_color_map.texture, tm.occlusion_map.texture}) {
      const renderer::Texture& tex = g.desc.textures[static_cast<std::size_t>(t)];
      ASSERT_EQ(tex.width(), 5);
      ASSERT_EQ(tex.height(), 3);
      EXPECT_EQ(tex.wrap_s(), renderer::Wrap::kClamp);
      EXPECT_EQ(tex.wrap_t(), renderer::Wrap::kMirror);
      const renderer::Texture& want = d.textures[0];
      // The occlusion image holds the same linear values, quantised linearly to 8 bits.
      const float tol = t == tm.base_color_map.texture ? 1e-6f : 0.5f / 255.0f + 1e-6f;
      for (int y = 0; y < want.height(); ++y)
        for (int x = 0; x < want.width(); ++x) EXPECT_LE(glm::length(tex.texel(x, y) - want.texel(x, y)), tol * 2) << x << "," << y;
    }
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(tm.base_color_map.transform[c][r], d.materials[2].base_color_map.transform[c][r], 1e-6);
    }
    EXPECT_EQ(tm.occlusion_map.transform, glm::mat3(1.0f));

    // Lights: intensity (colour x intensity), position, direction.
    ASSERT_EQ(g.desc.lights.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(g.desc.lights[i].type, d.lights[i].type);
      EXPECT_LT(glm::length(g.desc.lights[i].intensity - d.lights[i].intensity), 1e-4);
      EXPECT_LT(glm::length(g.desc.lights[i].position - d.lights[i].position), 1e-6);
    }
    EXPECT_NEAR(g.desc.lights[0].range, 12.0f, 1e-6);
    EXPECT_LT(glm::length(g.desc.lights[1].direction - d.lights[1].direction), 1e-6);
    EXPECT_NEAR(g.desc.lights[1].inner_cone, 0.2f, 1e-6);
    EXPECT_NEAR(g.desc.lights[1].outer_cone, 0.5f, 1e-6);

    // The camera node.
    ASSERT_EQ(g.cameras.size(), 1u);
    const GltfCamera& c = g.cameras[0];
    const ExportCamera want = test_camera();
    EXPECT_EQ(c.name, "camera");
    EXPECT_TRUE(c.perspective);
    EXPECT_NEAR(c.yfov_rad, want.fov_y_rad, 1e-12);
    EXPECT_LT(glm::length(c.position - want.position), 1e-12);
    EXPECT_GT(std::abs(glm::dot(c.orientation, want.orientation)), 1.0 - 1e-12);
  }
}

TEST_F(GltfWriter, SunBecomesADirectionalLightAndOrthographicCamerasKeepTheirHeight) {
  renderer::SceneDesc d;
  d.materials.push_back({});
  renderer::Mesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1}, true);
  d.meshes.push_back(m);
  d.sun.direction = {0.0f, 1.0f, 1.0f};
  d.sun.irradiance = {3.0f, 2.0f, 1.0f};
  ExportCamera cam = test_camera();
  cam.ortho_height = 8.0;
  cam.name = "ortho";
  write_gltf(dir_ / "sun.glb", d, cam, nullptr);
  const GltfScene g = load_gltf(dir_ / "sun.glb");
  ASSERT_EQ(g.desc.lights.size(), 1u);
  EXPECT_EQ(g.desc.lights[0].type, renderer::Light::Type::kDirectional);
  EXPECT_LT(glm::length(g.desc.lights[0].intensity - d.sun.irradiance), 1e-5);
  // The light travels away from the sun.
  EXPECT_LT(glm::length(g.desc.lights[0].direction + glm::normalize(d.sun.direction)), 1e-6);
  ASSERT_EQ(g.cameras.size(), 1u);
  EXPECT_EQ(g.cameras[0].name, "ortho");
  EXPECT_FALSE(g.cameras[0].perspective);
  EXPECT_NEAR(g.cameras[0].ymag, 4.0, 1e-12);  // half the height
}

TEST_F(GltfWriter, ProceduralMaterialsBecomeOneTextureEachWithWorldSpaceUvs) {
  const renderer::SceneDesc city = builtin_scene("city");
  renderer::SceneDesc d;
  d.materials = {city.materials[0], city.materials[2], city.materials[1]};  // lane lines, windows, plain pavement
  renderer::Mesh ground, tower, kerb, annex;
  ground.name = "ground";
  add_box(ground, {-60, -1, -60}, {60, 0, 60});
  tower.name = "tower";
  add_box(tower, {3.3f, 0.18f, -7.9f}, {11.1f, 26.0f, -1.2f});
  tower.material = 1;
  add_box(kerb, {-5, 0, -5}, {-3, 0.2f, -3});
  kerb.material = 2;
  annex.name = "annex";  // no face on a whole metre, where the glass colour's hash (floor) flickers
  add_box(annex, {0, 0, 0}, {6, 12, 4});
  annex.material = 1;
  annex.prototype = true;
  d.meshes = {ground, tower, kerb, annex};
  d.instances.push_back({3, glm::mat4(glm::translate(glm::dmat4(1.0), {-20, 0.18, 10}) * glm::rotate(glm::dmat4(1.0), 0.5, {0, 1, 0}))});
  d.instances.push_back({3, glm::mat4(glm::translate(glm::dmat4(1.0), {25.3, 0.18, 20.45}) * glm::scale(glm::dmat4(1.0), {-1, 1, 1}))});
  write_gltf(dir_ / "patterns.glb", d, test_camera(), nullptr);

  // One sRGB PNG per baked material (REPEAT for the grid, CLAMP for the window atlas) on
  // TEXCOORD_0, with a white base colour factor; the plain material as it was.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (dir_ / "patterns.glb").string())) << err;
  ASSERT_EQ(model.materials.size(), 3u);
  ASSERT_EQ(model.images.size(), 2u);
  const int wraps[] = {TINYGLTF_TEXTURE_WRAP_REPEAT, TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE};
  for (int i = 0; i < 2; ++i) {
    const tinygltf::PbrMetallicRoughness& pbr = model.materials[static_cast<std::size_t>(i)].pbrMetallicRoughness;
    EXPECT_EQ(pbr.baseColorFactor, (std::vector<double>{1.0, 1.0, 1.0, 1.0}));
    ASSERT_EQ(pbr.baseColorTexture.index, i);
    EXPECT_EQ(pbr.baseColorTexture.texCoord, 0);
    const tinygltf::Sampler& smp = model.samplers[static_cast<std::size_t>(model.textures[static_cast<std::size_t>(i)].sampler)];
    EXPECT_EQ(smp.wrapS, wraps[i]);
    EXPECT_EQ(smp.wrapT, wraps[i]);
  }
  EXPECT_EQ(model.materials[2].pbrMetallicRoughness.baseColorTexture.index, -1);
  EXPECT_NEAR(model.materials[2].pbrMetallicRoughness.baseColorFactor[0], city.materials[1].base_color.r, 1e-7);

  // Read back, every baked mesh (instances in world space, one mirrored) shows the procedural
  // colours up to 8-bit sRGB steps.
  const GltfScene g = load_gltf(dir_ / "patterns.glb");
  ASSERT_EQ(g.desc.meshes.size(), 5u);  // ground, tower, kerb, annex#0, annex#1
  EXPECT_GT(g.desc.triangle_count(), d.triangle_count() + 12);  // window facades cut at their cells
  for (const renderer::Mesh& m : g.desc.meshes) {
    SCOPED_TRACE(m.name);
    if (m.material == 2) {
      EXPECT_TRUE(m.uv0.empty());
      continue;
    }
    const renderer::TextureRef& ref = g.desc.materials[m.material].base_color_map;
    ASSERT_GE(ref.texture, 0);
    ASSERT_EQ(m.uv0.size(), m.positions.size());
    const pattern_check::Agreement r =
        pattern_check::compare(d.materials[m.material], m, g.desc.textures[static_cast<std::size_t>(ref.texture)], 0, 0.3f, 0.01f);
    EXPECT_EQ(r.mismatches, 0) << r.first_mismatch;
    EXPECT_GT(r.compared, r.samples / 2);
  }
}

TEST_F(GltfWriter, MaterialLayersPointsAndLinesRoundTrip) {
  renderer::SceneDesc d = small_scene();
  renderer::Material glass;
  glass.base_color = glm::vec3(0.9f, 0.95f, 1.0f);
  glass.roughness = 0.1f;
  glass.specular = 0.8f;
  glass.specular_color = glm::vec3(1.0f, 0.9f, 0.8f);
  glass.ior = 1.33f;
  glass.transmission = 0.9f;
  glass.thickness = 0.25f;
  glass.attenuation_color = glm::vec3(0.5f, 0.7f, 0.9f);
  glass.attenuation_distance = 3.0f;
  glass.clearcoat = 0.6f;
  glass.clearcoat_roughness = 0.2f;
  glass.sheen_color = glm::vec3(0.2f, 0.1f, 0.05f);
  glass.sheen_roughness = 0.7f;
  d.materials.push_back(glass);
  const auto glass_index = static_cast<std::uint32_t>(d.materials.size() - 1);
  d.meshes[0].material = glass_index;
  renderer::Mesh pts, lines;
  pts.kind = renderer::Mesh::Kind::kPoints;
  pts.name = "pts";
  pts.positions = {{0, 5, 0}, {1, 5, 0}};
  pts.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}};
  lines.kind = renderer::Mesh::Kind::kLines;
  lines.name = "lines";
  lines.positions = {{0, 6, 0}, {1, 6, 0}, {1, 7, 0}};
  lines.segments = {{0, 1}, {1, 2}};
  d.meshes.push_back(pts);
  d.meshes.push_back(lines);
  write_gltf(dir_ / "layers.glb", d, test_camera(), nullptr);
  const GltfScene back = load_gltf(dir_ / "layers.glb");
  const auto m = std::find_if(back.desc.materials.begin(), back.desc.materials.end(), [](const renderer::Material& x) { return x.transmission > 0.0f; });
  ASSERT_NE(m, back.desc.materials.end());
  EXPECT_FLOAT_EQ(m->ior, 1.33f);
  EXPECT_FLOAT_EQ(m->transmission, 0.9f);
  EXPECT_FLOAT_EQ(m->thickness, 0.25f);
  EXPECT_EQ(m->attenuation_color, glass.attenuation_color);
  EXPECT_FLOAT_EQ(m->attenuation_distance, 3.0f);
  EXPECT_FLOAT_EQ(m->clearcoat, 0.6f);
  EXPECT_FLOAT_EQ(m->clearcoat_roughness, 0.2f);
  EXPECT_EQ(m->sheen_color, glass.sheen_color);
  EXPECT_FLOAT_EQ(m->sheen_roughness, 0.7f);
  EXPECT_FLOAT_EQ(m->specular, 0.8f);
  EXPECT_EQ(m->specular_color, glass.specular_color);
  std::size_t points = 0, segments = 0;
  for (const renderer::Mesh& x : back.desc.meshes) {
    if (x.kind == renderer::Mesh::Kind::kPoints) {
      points += x.positions.size();
      EXPECT_EQ(x.colors, pts.colors);
    }
    if (x.kind == renderer::Mesh::Kind::kLines) segments += x.segments.size();
  }
  EXPECT_EQ(points, 2u);
  EXPECT_EQ(segments, 2u);
}

TEST_F(GltfWriter, CameraAnimationHasOneLinearKeyPerSample) {
  const renderer::SceneDesc d = small_scene();
  CameraSamples s;
  for (int i = 0; i < 25; ++i) {
    const double t = i / 24.0;
    s.times.push_back(t);
    s.positions.push_back({std::cos(t), 2.0 * t, std::sin(t)});
    glm::dquat q = glm::angleAxis(3.0 * t, glm::normalize(glm::dvec3(0.1, 1.0, 0.2)));
    if (i % 2) q = -q;  // the same rotation; written sign-continuous
    s.orientations.push_back(q);
  }
  const fs::path file = dir_ / "anim.glb";
  write_gltf(file, d, test_camera(), &s);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, file.string())) << err;
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& a = model.animations[0];
  EXPECT_EQ(a.name, "camera");
  ASSERT_EQ(a.channels.size(), 2u);
  auto floats = [&](int accessor) {
    const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(accessor)];
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    EXPECT_EQ(acc.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const std::size_t n = acc.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)));
    std::vector<float> out(n);
    std::memcpy(out.data(), model.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + acc.byteOffset, n * sizeof(float));
    return out;
  };
  for (const tinygltf::AnimationChannel& ch : a.channels) {
    const tinygltf::AnimationSampler& smp = a.samplers[static_cast<std::size_t>(ch.sampler)];
    EXPECT_EQ(smp.interpolation, "LINEAR");
    EXPECT_EQ(model.nodes[static_cast<std::size_t>(ch.target_node)].name, "camera");
    EXPECT_GE(model.nodes[static_cast<std::size_t>(ch.target_node)].camera, 0);
    const std::vector<float> times = floats(smp.input);
    const tinygltf::Accessor& in = model.accessors[static_cast<std::size_t>(smp.input)];
    ASSERT_EQ(in.minValues.size(), 1u);
    EXPECT_DOUBLE_EQ(in.minValues[0], 0.0);
    EXPECT_DOUBLE_EQ(in.maxValues[0], 1.0);
    ASSERT_EQ(times.size(), 25u);
    for (std::size_t i = 0; i < 25; ++i) EXPECT_EQ(times[i], static_cast<float>(s.times[i]));
    const std::vector<float> out = floats(smp.output);
    if (ch.target_path == "translation") {
      ASSERT_EQ(out.size(), 75u);
      for (std::size_t i = 0; i < 25; ++i) {
        EXPECT_LT(glm::length(glm::dvec3(out[3 * i], out[3 * i + 1], out[3 * i + 2]) - s.positions[i]), 1e-6);
      }
    } else {
      ASSERT_EQ(ch.target_path, "rotation");
      ASSERT_EQ(out.size(), 100u);
      glm::dquat prev(1, 0, 0, 0);
      for (std::size_t i = 0; i < 25; ++i) {
        const glm::dquat q(out[4 * i + 3], out[4 * i], out[4 * i + 1], out[4 * i + 2]);  // glTF: x, y, z, w
        EXPECT_GT(std::abs(glm::dot(q, s.orientations[i])), 1.0 - 1e-6) << i;
        if (i > 0) {
          EXPECT_GT(glm::dot(q, prev), 0.0) << i;  // every step the short arc
        }
        prev = q;
      }
    }
  }
  // The still pose of the camera node is the one given.
  const GltfScene g = load_gltf(file);
  ASSERT_EQ(g.cameras.size(), 1u);
  EXPECT_LT(glm::length(g.cameras[0].position - test_camera().position), 1e-12);
}

TEST_F(GltfWriter, SampleModelRoundTripsThroughTheWriter) {
  // Duck: a textured sample model (the instanced case is covered by the small scene above).
  const GltfScene duck = load_gltf(sample("Duck/Duck.glb"));
  ASSERT_FALSE(duck.desc.textures.empty());
  write_gltf(dir_ / "duck.glb", duck.desc, test_camera(), nullptr);
  const GltfScene back = load_gltf(dir_ / "duck.glb");
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(back.desc.triangle_count(), 4212u);
  expect_same_geometry(duck.desc, back.desc);
  EXPECT_LT(glm::length(back.bounds_min - duck.bounds_min), 1e-5);
  EXPECT_LT(glm::length(back.bounds_max - duck.bounds_max), 1e-5);
  ASSERT_EQ(back.desc.textures.size(), duck.desc.textures.size());
  for (std::size_t t = 0; t < duck.desc.textures.size(); ++t) {
    const renderer::Texture &a = duck.desc.textures[t], &b = back.desc.textures[t];
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    std::size_t differ = 0;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x) differ += glm::length(a.texel(x, y) - b.texel(x, y)) > 1e-6f;
    EXPECT_EQ(differ, 0u) << "texture " << t;  // 8-bit sRGB in, 8-bit sRGB out: exact
  }
  for (std::size_t i = 0; i + 1 < duck.desc.materials.size(); ++i) {
    EXPECT_LT(glm::length(back.desc.materials[i].base_color - duck.desc.materials[i].base_color), 1e-6);
    EXPECT_NEAR(back.desc.materials[i].roughness, duck.desc.materials[i].roughness, 1e-6);
    EXPECT_NEAR(back.desc.materials[i].metallic, duck.desc.materials[i].metallic, 1e-6);
  }
}

TEST_F(GltfWriter, BadArgumentsAreClearErrorsAndLeaveNoFile) {
  const renderer::SceneDesc d = small_scene();
  EXPECT_THROW(write_gltf(dir_ / "scene.obj", d, test_camera(), nullptr), InputError);
  CameraSamples s;
  s.times = {0.0, 0.5, 0.5};
  s.positions.assign(3, glm::dvec3(0.0));
  s.orientations.assign(3, glm::dquat(1, 0, 0, 0));
  try {
    write_gltf(dir_ / "bad.glb", d, test_camera(), &s);
    ADD_FAILURE() << "expected an error";
  } catch (const renderer::Error& e) {
    EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos) << e.what();
  }
  s.times = {0.0, 0.5};
  EXPECT_THROW(write_gltf(dir_ / "bad.glb", d, test_camera(), &s), renderer::Error);
  EXPECT_THROW(write_gltf(dir_ / "missing_dir" / "x.glb", d, test_camera(), nullptr), renderer::Error);
  EXPECT_TRUE(fs::is_empty(dir_));
}

// Optional: the Khronos glTF validator, when installed (a JavaScript library run with node):
// `npm i --no-save gltf-validator` in the repository root (node_modules/ is git-ignored), or
// anywhere else with FLYTHROUGH_GLTF_VALIDATOR set to the directory holding its node_modules.
// Fails on any error or warning the validator reports; skipped when it is not installed.
TEST_F(GltfWriter, OptionalKhronosValidatorReportsNoErrors) {
  const char* env = std::getenv("FLYTHROUGH_GLTF_VALIDATOR");
  const fs::path root = env ? fs::path(env) : fs::path(FLYTHROUGH_SOURCE_DIR);
  if (!fs::exists(root / "node_modules" / "gltf-validator") || std::system("node --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gltf-validator (npm) or node not installed; see the comment above this test";
  }
  CameraSamples s;
  for (int i = 0; i < 4; ++i) {
    s.times.push_back(i * 0.5);
    s.positions.push_back({i, 1.0, 5.0});
    s.orientations.push_back(glm::angleAxis(0.2 * i, glm::dvec3(0, 1, 0)));
  }
  const fs::path file = dir_ / "validate.glb";
  write_gltf(file, small_scene(), test_camera(), &s);
  const fs::path script = dir_ / "validate.js", report = dir_ / "report.txt";
  std::ofstream(script) << "const v = require('" << (root / "node_modules" / "gltf-validator").string() << "');\n"
                        << "const fs = require('fs');\n"
                        << "v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2]))).then(r => {\n"
                        << "  const m = r.issues.messages.filter(x => x.severity <= 1);\n"
                        << "  console.log(r.issues.numErrors + ' ' + r.issues.numWarnings + ' ' + JSON.stringify(m));\n"
                        << "  process.exit(r.issues.numErrors === 0 && r.issues.numWarnings === 0 ? 0 : 1);\n"
                        << "}).catch(e => { console.log(String(e)); process.exit(2); });\n";
  const std::string cmd = "node '" + script.string() + "' '" + file.string() + "' >'" + report.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << text;
}

}  // namespace
}  // namespace scenes
