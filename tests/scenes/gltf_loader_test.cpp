#include "scenes/gltf_loader.h"

#include "renderer/mesh_ops.h"

#include "scenes/error.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace scenes {
namespace {

namespace fs = std::filesystem;

// ../shared/gltf beside the project (see its README).
fs::path sample(const std::string& rel) { return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel; }

// Triangles reachable from the default scene with instancing counted, and the world bounding
// box diagonal, as listed in ../shared/gltf/README.md (computed there independently).
struct Expected {
  const char* file;
  std::size_t triangles;
  double diagonal;
};
const Expected kModels[] = {
    {"DamagedHelmet/DamagedHelmet.glb", 15452, 3.29},
    {"ToyCar/ToyCar.gltf", 108936, 0.108},
    {"MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb", 1040409, 0.011},
    {"CesiumMilkTruck/CesiumMilkTruck.glb", 3624, 6.21},
    {"InterpolationTest/InterpolationTest.glb", 110, 13.5},
    {"BoxAnimated/BoxAnimated.glb", 254, 1.73},
    {"AnimatedTriangle/AnimatedTriangle.gltf", 1, 1.41},
    {"AnimatedCube/AnimatedCube.gltf", 12, 3.46},
    {"SimpleMorph/SimpleMorph.gltf", 1, 1.8028},  // README: 1.12 without morphs; default weights apply
    {"AnimatedMorphCube/AnimatedMorphCube.glb", 12, 3.46},
    {"MorphPrimitivesTest/MorphPrimitivesTest.glb", 32, 1.41},
    {"MorphStressTest/MorphStressTest.glb", 2412, 4.17},
    {"Cameras/Cameras.gltf", 2, 1.41},
    {"LightsPunctualLamp/LightsPunctualLamp.gltf", 6000, 2.29},
    {"SimpleDolly/simple-dolly.gltf", 1154, 56.6},
    {"ShadowsSpot/shadows-spot.gltf", 1108, 15.0},
    {"Box/Box.glb", 12, 1.73},
    {"Duck/Duck.glb", 4212, 2.54},
    {"BoxTextured/BoxTextured.glb", 12, 1.73},
};

TEST(GltfLoader, EverySampleModelLoadsWithTheDocumentedTriangleCountAndSize) {
  for (const Expected& e : kModels) {
    SCOPED_TRACE(e.file);
    GltfScene g;
    ASSERT_NO_THROW(g = load_gltf(sample(e.file)));
    EXPECT_EQ(g.desc.triangle_count(), e.triangles);
    const double diag = glm::length(g.bounds_max - g.bounds_min);
    EXPECT_NEAR(diag, e.diagonal, 0.006 * e.diagonal + 0.005);
    for (const auto& m : g.desc.meshes) {
      ASSERT_LT(m.material, g.desc.materials.size());
      EXPECT_TRUE(m.normals.empty() || m.normals.size() == m.positions.size());
      for (const auto& t : m.triangles) ASSERT_LT(std::max({t.x, t.y, t.z}), m.positions.size());
      for (const auto& n : m.normals) ASSERT_TRUE(std::isfinite(n.x + n.y + n.z));
    }
  }
}

TEST(GltfLoader, BoxHasUnitExtentAndOutwardNormals) {
  const GltfScene g = load_gltf(sample("Box/Box.glb"));
  EXPECT_NEAR(g.bounds_max.x - g.bounds_min.x, 1.0, 1e-6);
  EXPECT_NEAR(g.bounds_max.y - g.bounds_min.y, 1.0, 1e-6);
  const glm::dvec3 centre = 0.5 * (g.bounds_min + g.bounds_max);
  for (const auto& m : g.desc.meshes) {
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      EXPECT_GT(glm::dot(glm::dvec3(m.normals[i]), glm::dvec3(m.positions[i]) - centre), 0.0);
    }
  }
}

TEST(GltfLoader, CamerasAreListedWithTheirTransforms) {
  const GltfScene g = load_gltf(sample("Cameras/Cameras.gltf"));
  ASSERT_EQ(g.cameras.size(), 2u);
  int ortho = 0;
  for (const auto& c : g.cameras) {
    EXPECT_NEAR(glm::length(c.orientation), 1.0, 1e-9);
    ortho += !c.perspective;
  }
  EXPECT_EQ(ortho, 1);
}

TEST(GltfLoader, DefaultMorphWeightsAreApplied) {
  // SimpleMorph: base apex (0.5, 0.5, 0), targets move it by (-1, 1, 0) and (1, 1, 0); the
  // default weights [0.5, 0.5] put it at (0.5, 1.5, 0).
  const GltfScene g = load_gltf(sample("SimpleMorph/SimpleMorph.gltf"));
  ASSERT_EQ(g.desc.meshes.size(), 1u);
  EXPECT_EQ(g.desc.meshes[0].positions[2], glm::vec3(0.5f, 1.5f, 0.0f));
  EXPECT_EQ(g.desc.meshes[0].positions[1], glm::vec3(1.0f, 0.0f, 0.0f));
}

TEST(GltfLoader, TexturedModelsCarryTheirBaseColourTextures) {
  const GltfScene g = load_gltf(sample("BoxTextured/BoxTextured.glb"));
  ASSERT_EQ(g.desc.textures.size(), 1u);
  EXPECT_GT(g.desc.textures[0].width(), 1);
  ASSERT_FALSE(g.desc.meshes.empty());
  EXPECT_EQ(g.desc.meshes[0].uv0.size(), g.desc.meshes[0].positions.size());
  EXPECT_EQ(g.desc.materials[g.desc.meshes[0].material].base_color_map.texture, 0);
  // The texture has the Cesium logo's green and blue, not just grey.
  bool green = false, blue = false;
  for (float u = 0.0f; u < 1.0f; u += 0.02f)
    for (float v = 0.0f; v < 1.0f; v += 0.02f) {
      const glm::vec4 c = g.desc.textures[0].sample({u, v}, 0.0f);
      green |= c.g > c.r + 0.1f && c.g > c.b;
      blue |= c.b > c.r + 0.2f;
    }
  EXPECT_TRUE(green);
  EXPECT_TRUE(blue);
  EXPECT_TRUE(g.warnings.empty());
}

TEST(GltfLoader, PunctualLightsAreLoadedAndReplaceTheSun) {
  const GltfScene lamp = load_gltf(sample("LightsPunctualLamp/LightsPunctualLamp.gltf"));
  EXPECT_EQ(lamp.desc.lights.size(), 5u);  // 5 coloured point lights
  for (const auto& l : lamp.desc.lights) EXPECT_EQ(l.type, renderer::Light::Type::kPoint);
  EXPECT_EQ(lamp.desc.sun.irradiance, glm::vec3(0.0f));
  const GltfScene spot = load_gltf(sample("ShadowsSpot/shadows-spot.gltf"));
  ASSERT_EQ(spot.desc.lights.size(), 1u);
  EXPECT_EQ(spot.desc.lights[0].type, renderer::Light::Type::kSpot);
  EXPECT_NEAR(spot.desc.lights[0].inner_cone, 0.353f, 1e-3f);
  EXPECT_NEAR(spot.desc.lights[0].outer_cone, 0.393f, 1e-3f);
  EXPECT_NEAR(spot.desc.lights[0].range, 25.0f, 1e-4f);
  EXPECT_NEAR(glm::length(spot.desc.lights[0].direction), 1.0f, 1e-6f);
}

TEST(GltfLoader, DamagedHelmetHasAllItsMaps) {
  const GltfScene g = load_gltf(sample("DamagedHelmet/DamagedHelmet.glb"));
  ASSERT_EQ(g.desc.meshes.size(), 1u);
  const renderer::Material& m = g.desc.materials[g.desc.meshes[0].material];
  EXPECT_GE(m.base_color_map.texture, 0);
  EXPECT_GE(m.metallic_roughness_map.texture, 0);
  EXPECT_GE(m.normal_map.texture, 0);
  EXPECT_GE(m.occlusion_map.texture, 0);
  EXPECT_GE(m.emissive_map.texture, 0);
  EXPECT_GT(m.emissive.x + m.emissive.y + m.emissive.z, 0.0f);
  EXPECT_EQ(m.specular, 1.0f);
  EXPECT_EQ(g.desc.textures.size(), 5u);  // each used once, in its own encoding
}

TEST(GltfLoader, TangentsComeFromTheFileOrAreGeneratedForNormalMaps) {
  // LightsPunctualLamp has TANGENT attributes; generating them from its uvs should agree with
  // the file's (MikkTSpace, from the exporter) on almost every vertex.
  const GltfScene lamp = load_gltf(sample("LightsPunctualLamp/LightsPunctualLamp.gltf"));
  std::size_t vertices = 0, close = 0, same_hand = 0;
  for (const renderer::Mesh& m : lamp.desc.meshes) {
    ASSERT_EQ(m.tangents.size(), m.positions.size()) << m.name;
    renderer::Mesh regenerated = m;
    const renderer::Material& mat = lamp.desc.materials[m.material];
    if (mat.normal_map.texture < 0) continue;
    ASSERT_TRUE(renderer::generate_tangents(regenerated, mat.normal_map));
    for (std::size_t i = 0; i < m.tangents.size(); ++i) {
      EXPECT_NEAR(glm::length(glm::vec3(m.tangents[i])), 1.0f, 1e-4f);
      EXPECT_TRUE(m.tangents[i].w == 1.0f || m.tangents[i].w == -1.0f);
      ++vertices;
      close += glm::dot(glm::vec3(m.tangents[i]), glm::vec3(regenerated.tangents[i])) > std::cos(0.5f);  // within ~29 deg
      same_hand += m.tangents[i].w == regenerated.tangents[i].w;
    }
  }
  ASSERT_GT(vertices, 1000u);
  std::printf("generated vs file tangents: %.1f%% within 29 deg, %.1f%% same handedness (%zu vertices)\n",
              100.0 * close / vertices, 100.0 * same_hand / vertices, vertices);
  EXPECT_GT(static_cast<double>(close) / vertices, 0.9);
  EXPECT_GT(static_cast<double>(same_hand) / vertices, 0.95);
  // DamagedHelmet has a normal map and no TANGENT: tangents are generated, unit and
  // perpendicular to the normals.
  const GltfScene helmet = load_gltf(sample("DamagedHelmet/DamagedHelmet.glb"));
  for (const renderer::Mesh& m : helmet.desc.meshes) {
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    for (std::size_t i = 0; i < m.tangents.size(); ++i) {
      if (glm::length(m.normals[i]) == 0.0f) continue;
      EXPECT_NEAR(glm::length(glm::vec3(m.tangents[i])), 1.0f, 1e-4f);
      EXPECT_NEAR(glm::dot(glm::vec3(m.tangents[i]), m.normals[i]), 0.0f, 1e-4f);
    }
  }
}

TEST(GltfLoader, AMissingTextureIsAWarningAndFallsBackToTheFactor) {
  const fs::path dir = fs::temp_directory_path() / ("flythrough_notex_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(sample("AnimatedCube/AnimatedCube.gltf"), dir / "cube.gltf", fs::copy_options::overwrite_existing);
  fs::copy_file(sample("AnimatedCube/AnimatedCube.bin"), dir / "AnimatedCube.bin", fs::copy_options::overwrite_existing);
  const GltfScene g = load_gltf(dir / "cube.gltf");  // the two PNGs are not there
  EXPECT_EQ(g.desc.triangle_count(), 12u);
  EXPECT_EQ(g.warnings.size(), 2u);
  for (const auto& w : g.warnings) EXPECT_NE(w.find("): missing; using the material's factor alone"), std::string::npos) << w;
  EXPECT_TRUE(g.desc.textures.empty());
  EXPECT_EQ(g.desc.materials[g.desc.meshes[0].material].base_color_map.texture, -1);
  fs::remove_all(dir);
}

TEST(GltfLoader, AnUndecodableImageIsAWarningThatSaysWhy) {
  // Images are decoded after parsing, in parallel; one whose bytes are not an image costs its
  // texture (with the decoder's reason), not the model; the other image still decodes.
  const fs::path dir = fs::temp_directory_path() / ("flythrough_badimg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(sample("AnimatedCube/AnimatedCube.gltf"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string png = "\"AnimatedCube_BaseColor.png\"";
  text.replace(text.find(png), png.size(), "\"data:image/png;base64,bm90IGFuIGltYWdlIGF0IGFsbA==\"");
  std::ofstream(dir / "cube.gltf") << text;
  fs::copy_file(sample("AnimatedCube/AnimatedCube.bin"), dir / "AnimatedCube.bin", fs::copy_options::overwrite_existing);
  fs::copy_file(sample("AnimatedCube/AnimatedCube_MetallicRoughness.png"), dir / "AnimatedCube_MetallicRoughness.png",
                fs::copy_options::overwrite_existing);
  const GltfScene g = load_gltf(dir / "cube.gltf");
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("images[0]"), std::string::npos) << g.warnings[0];
  EXPECT_NE(g.warnings[0].find("undecodable ("), std::string::npos) << g.warnings[0];
  EXPECT_EQ(g.desc.textures.size(), 1u);  // the metallic-roughness image
  EXPECT_EQ(g.desc.materials[g.desc.meshes[0].material].base_color_map.texture, -1);
  EXPECT_GE(g.desc.materials[g.desc.meshes[0].material].metallic_roughness_map.texture, 0);
  EXPECT_GE(g.times.decode_s, 0.0);
  EXPECT_LE(g.times.parse_s + g.times.decode_s + g.times.textures_s, g.times.total_s);
  fs::remove_all(dir);
}

TEST(GltfLoader, MeshesUsedTwiceBecomeEmbreeInstances) {
  const GltfScene g = load_gltf(sample("CesiumMilkTruck/CesiumMilkTruck.glb"));
  EXPECT_EQ(g.desc.triangle_count(), 3624u);  // drawn, instancing counted
  std::size_t stored = 0, prototypes = 0;
  for (const auto& m : g.desc.meshes) {
    stored += m.triangles.size();
    prototypes += m.prototype;
  }
  EXPECT_EQ(stored, 2856u);  // unique: the wheel mesh is stored once
  EXPECT_GE(prototypes, 1u);
  EXPECT_EQ(g.desc.instances.size(), 2 * prototypes);
  for (const auto& i : g.desc.instances) EXPECT_TRUE(g.desc.meshes[i.mesh].prototype);
}

TEST(GltfLoader, BadFilesAreClearErrors) {
  EXPECT_THROW(load_gltf(sample("Box/NoSuchFile.glb")), InputError);
  const fs::path dir = fs::temp_directory_path() / ("flythrough_gltf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "broken.gltf") << "{ \"asset\": {\"version\": \"2.0\"}, \"accessors\": [ ";
  EXPECT_THROW(load_gltf(dir / "broken.gltf"), InputError);
  std::ofstream(dir / "ext.gltf") << R"({"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_texture_basisu"],
                                          "extensionsUsed": ["KHR_texture_basisu"]})";
  try {
    load_gltf(dir / "ext.gltf");
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KHR_texture_basisu"), std::string::npos) << e.what();
  }
  // An accessor running past its buffer.
  std::ofstream(dir / "range.gltf") << R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 12, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  try {
    load_gltf(dir / "range.gltf");
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "accessors[0]") << e.what();
  }
  // A count far beyond the data is refused before anything is allocated.
  std::ofstream(dir / "count.gltf") << R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 12, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4000000000, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  try {
    load_gltf(dir / "count.gltf");
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "accessors[0]") << e.what();
  }
  // Absurd transforms: world coordinates beyond 1e12 m.
  std::ofstream(dir / "huge.gltf") << R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0, "scale": [1e30, 1e30, 1e30]}], "scenes": [{"nodes": [0]}], "scene": 0})";
  try {
    load_gltf(dir / "huge.gltf");
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "nodes") << e.what();
  }
  // Extensions this loader does not implement may not be required.
  std::ofstream(dir / "ior.gltf") << R"({"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_materials_iridescence"], "extensionsUsed": ["KHR_materials_iridescence"]})";
  EXPECT_THROW(load_gltf(dir / "ior.gltf"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace scenes
