// What the loader reads from real assets beyond geometry (vertex colours, sidedness), and the
// one warning per file for each thing it leaves out.
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include "tests/gltf_bytes.h"
#include "tests/gltf_reference.h"
#include "tests/scratch.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <numbers>

namespace scenes {
namespace {

namespace fs = std::filesystem;

fs::path sample(const std::string& rel) { return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel; }

std::size_t count_containing(const std::vector<std::string>& warnings, const std::string& part) {
  return static_cast<std::size_t>(std::count_if(warnings.begin(), warnings.end(), [&](const std::string& w) { return w.find(part) != std::string::npos; }));
}

class Coverage : public test_support::ScratchDirTest {
 protected:
  Coverage() : ScratchDirTest("coverage") {}
  // A unit quad in the x-y plane facing +z, with `attributes` and `materials` spliced in.
  fs::path quad(const std::string& extra_attributes, const std::string& materials, const std::string& more = "") const {
    std::vector<unsigned char> b;
    test_support::append<float>(b, {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});  // 0: positions
    test_support::append<std::uint16_t>(b, {0, 1, 2, 0, 2, 3});               // 48: indices
    test_support::append<std::uint8_t>(b, {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0});  // 60: red COLOR_0, normalised ubyte VEC3
    const std::string json = R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + test_support::data_uri(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}, {"buffer": 0, "byteOffset": 60, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
                    {"bufferView": 2, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0)" + extra_attributes + R"(}, "indices": 1, "material": 0}]}],
      "materials": )" + materials + R"(,
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0)" + more + "}";
    std::ofstream(dir_ / "quad.gltf") << json;
    return dir_ / "quad.gltf";
  }
  // The quad rendered head-on from +z (or from behind), albedo AOV on.
  static renderer::Image look(const GltfScene& g, bool from_front) {
    const renderer::RayScene scene(g.desc);
    const glm::dquat q = from_front ? glm::dquat(1, 0, 0, 0) : glm::angleAxis(std::numbers::pi, glm::dvec3(0, 1, 0));
    renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
    s.aovs.albedo = true;
    return renderer::render_frame(scene, renderer::Camera({0, 0, from_front ? 3.0 : -3.0}, q, 0.3, 8, 8), s);
  }
};

TEST_F(Coverage, ARedColour0QuadIsRedInTheAlbedoAov) {
  const GltfScene g = load_gltf(quad(R"(, "COLOR_0": 2)", R"([{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}])"));
  ASSERT_EQ(g.desc.meshes[0].colors.size(), 4u);
  const renderer::Image img = look(g, true);
  for (const glm::vec3& a : img.albedo) EXPECT_LT(glm::distance(a, glm::vec3(1, 0, 0)), 1e-6f);
  for (const glm::vec4& p : img.pixels) EXPECT_EQ(p.g, 0.0f);
}

TEST_F(Coverage, BoxVertexColorsCarriesItsColours) {
  const GltfScene g = load_gltf(sample("BoxVertexColors/BoxVertexColors.glb"));
  ASSERT_FALSE(g.desc.meshes.empty());
  const std::vector<glm::vec4>& c = g.desc.meshes[0].colors;
  ASSERT_EQ(c.size(), g.desc.meshes[0].positions.size());
  EXPECT_NE(*std::min_element(c.begin(), c.end(), [](auto a, auto b) { return a.r < b.r; }),
            *std::max_element(c.begin(), c.end(), [](auto a, auto b) { return a.r < b.r; }));
}

TEST_F(Coverage, SingleSidedMaterialsAreCulledFromBehindAndDoubleSidedOnesAreNot) {
  const GltfScene one = load_gltf(quad("", R"([{"doubleSided": false}])"));
  EXPECT_FALSE(one.desc.materials[0].double_sided);
  const GltfScene two = load_gltf(quad("", R"([{"doubleSided": true}])"));
  EXPECT_TRUE(two.desc.materials[0].double_sided);
  EXPECT_FALSE(two.desc.materials.back().double_sided);  // glTF's default material is single-sided
  for (const glm::vec4& p : look(one, true).pixels) EXPECT_EQ(p.a, 1.0f);
  for (const glm::vec4& p : look(one, false).pixels) EXPECT_EQ(p.a, 0.0f);  // culled: background
  for (const glm::vec4& p : look(two, false).pixels) EXPECT_EQ(p.a, 1.0f);
}

TEST_F(Coverage, PbrExtensionFactorsAreRead) {
  const std::string materials = R"([{"extensions": {
      "KHR_materials_ior": {"ior": 1.33},
      "KHR_materials_transmission": {"transmissionFactor": 0.8},
      "KHR_materials_volume": {"thicknessFactor": 0.5, "attenuationColor": [0.5, 0.6, 0.7], "attenuationDistance": 2},
      "KHR_materials_clearcoat": {"clearcoatFactor": 0.9, "clearcoatRoughnessFactor": 0.2},
      "KHR_materials_sheen": {"sheenColorFactor": [0.3, 0.2, 0.1], "sheenRoughnessFactor": 0.4},
      "KHR_materials_specular": {"specularFactor": 0.7, "specularColorFactor": [1, 0.5, 0.25]}}},
    {"extensions": {"KHR_materials_ior": {"ior": 0}}}])";
  const GltfScene g = load_gltf(quad("", materials));
  const renderer::Material& m = g.desc.materials[0];
  EXPECT_FLOAT_EQ(m.ior, 1.33f);
  EXPECT_FLOAT_EQ(m.transmission, 0.8f);
  EXPECT_FLOAT_EQ(m.thickness, 0.5f);
  EXPECT_EQ(m.attenuation_color, glm::vec3(0.5f, 0.6f, 0.7f));
  EXPECT_FLOAT_EQ(m.attenuation_distance, 2.0f);
  EXPECT_FLOAT_EQ(m.clearcoat, 0.9f);
  EXPECT_FLOAT_EQ(m.clearcoat_roughness, 0.2f);
  EXPECT_EQ(m.sheen_color, glm::vec3(0.3f, 0.2f, 0.1f));
  EXPECT_FLOAT_EQ(m.sheen_roughness, 0.4f);
  EXPECT_FLOAT_EQ(m.specular, 0.7f);
  EXPECT_EQ(m.specular_color, glm::vec3(1.0f, 0.5f, 0.25f));
  EXPECT_GT(g.desc.materials[1].ior, 1e5f);  // ior 0: glTF's "infinitely reflective"
  EXPECT_EQ(g.desc.materials[1].transmission, 0.0f);
  // The lamp shade of LightsPunctualLamp is glass now.
  const GltfScene lamp = load_gltf(sample("LightsPunctualLamp/LightsPunctualLamp.gltf"));
  EXPECT_TRUE(std::any_of(lamp.desc.materials.begin(), lamp.desc.materials.end(), [](const renderer::Material& x) { return x.transmission > 0.0f; }));
}

TEST_F(Coverage, EveryUnimplementedThingIsOneWarningNamingIt) {
  const std::string materials = R"([{"extensions": {"KHR_materials_iridescence": {"iridescenceFactor": 1}}},
                                    {"extensions": {"KHR_materials_iridescence": {"iridescenceFactor": 0.5}}}])";
  const std::string more = R"(, "extensionsUsed": ["KHR_materials_iridescence", "EXT_made_up"])";
  const GltfScene g = load_gltf(quad(R"(, "TEXCOORD_4": 0, "_TEMPERATURE": 0, "JOINTS_0": 2, "WEIGHTS_0": 2)", materials, more));
  const auto& w = g.warnings;
  EXPECT_EQ(count_containing(w, "extension KHR_materials_iridescence is not implemented: iridescence is left out (materials[0] and 1 more)"), 1u);
  EXPECT_EQ(count_containing(w, "extension EXT_made_up is not implemented"), 1u);
  EXPECT_EQ(count_containing(w, "attribute TEXCOORD_4 is ignored (meshes[0].primitives[0])"), 1u);
  EXPECT_EQ(count_containing(w, "attribute _TEMPERATURE is ignored"), 1u);
  EXPECT_EQ(count_containing(w, "attribute JOINTS_0 is ignored (meshes[0].primitives[0]): no skinned node draws that mesh"), 1u);
  EXPECT_EQ(count_containing(w, "attribute POSITION"), 0u);
  // Required and not implemented stays an error.
  try {
    load_gltf(quad("", "[{}]", R"(, "extensionsUsed": ["EXT_made_up"], "extensionsRequired": ["EXT_made_up"])"));
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "extensionsRequired");
  }
}

TEST_F(Coverage, PointsAndLinesLoadAsTheirModesSayAndTheSampleModelsSayWhatTheyLeaveOut) {
  const tinygltf::Model raw = test_support::read_model(sample("MeshPrimitiveModes/MeshPrimitiveModes.gltf"));
  GltfOptions opt;
  opt.point_size_px = 5.0f;
  const GltfScene modes = load_gltf(sample("MeshPrimitiveModes/MeshPrimitiveModes.gltf"), opt);
  std::map<int, const renderer::Mesh*> by_mode;  // the mesh loaded for each primitive mode
  std::map<int, const tinygltf::Primitive*> source;
  for (std::size_t i = 0; i < raw.meshes.size(); ++i) {
    const std::string name = (raw.meshes[i].name.empty() ? "mesh" + std::to_string(i) : raw.meshes[i].name) + "/0";
    const int mode = raw.meshes[i].primitives[0].mode;
    source[mode] = &raw.meshes[i].primitives[0];
    for (const renderer::Mesh& m : modes.desc.meshes)
      if (m.name == name) by_mode[mode] = &m;
  }
  for (int mode = 0; mode <= 6; ++mode) {
    ASSERT_TRUE(by_mode.count(mode)) << mode;
    const tinygltf::Primitive& p = *source[mode];
    const std::size_t n = p.indices >= 0 ? raw.accessors[static_cast<std::size_t>(p.indices)].count : raw.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))].count;
    const renderer::Mesh& m = *by_mode[mode];
    switch (mode) {
      case 0: EXPECT_EQ(m.kind, renderer::Mesh::Kind::kPoints); EXPECT_EQ(m.positions.size(), n); EXPECT_EQ(m.width_px, 5.0f); break;
      case 1: EXPECT_EQ(m.kind, renderer::Mesh::Kind::kLines); EXPECT_EQ(m.segments.size(), n / 2); break;
      case 2: EXPECT_EQ(m.kind, renderer::Mesh::Kind::kLines); EXPECT_EQ(m.segments.size(), n); EXPECT_EQ(m.segments.back().y, m.segments.front().x); break;
      case 3: EXPECT_EQ(m.kind, renderer::Mesh::Kind::kLines); EXPECT_EQ(m.segments.size(), n - 1); break;
      default: EXPECT_EQ(m.kind, renderer::Mesh::Kind::kTriangles); break;
    }
  }
  EXPECT_EQ(count_containing(modes.warnings, "primitive mode"), 0u);
  // Drawn: a preview frame of the file shows every mesh.
  const renderer::RayScene scene(modes.desc);
  const glm::dvec3 centre = 0.5 * (modes.bounds_min + modes.bounds_max);
  const double size = glm::length(modes.bounds_max - modes.bounds_min);
  renderer::RenderSettings s{.integrator = renderer::Integrator::kPreview, .spp = 1};
  s.aovs.id = true;
  const renderer::Image img = renderer::render_frame(scene, renderer::Camera(centre + glm::dvec3(0, 0, size), glm::dquat(1, 0, 0, 0), 0.9, 96, 96), s);
  std::set<float> seen(img.object_id.begin(), img.object_id.end());
  EXPECT_EQ(seen.size(), modes.desc.meshes.size() + 1);  // every mesh, and the background
  const GltfScene glass = load_gltf(sample("TransmissionRoughnessTest/TransmissionRoughnessTest.glb"));
  EXPECT_EQ(count_containing(glass.warnings, "is not implemented"), 0u);
  for (const char* ext : {"KHR_materials_transmission", "KHR_materials_volume"}) {
    EXPECT_EQ(count_containing(glass.warnings, std::string("extension ") + ext + " is approximated"), 1u) << ext;
  }
  // A skinned model's JOINTS/WEIGHTS are read, not ignored.
  EXPECT_EQ(count_containing(load_gltf(sample("CesiumMan/CesiumMan.glb")).warnings, "JOINTS_0"), 0u);
}

}  // namespace
}  // namespace scenes
