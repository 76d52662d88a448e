// Loader cases the sample models do not cover: strips, fans, sparse accessors, several scenes,
// animated lights; and triangle counts of every sample model computed from its accessors.
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/gltf_preflight.h"
#include "scenes/scene_animator.h"

#include <glm/geometric.hpp>
#include "tests/gltf_bytes.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string_view>

namespace scenes {
namespace {

namespace fs = std::filesystem;

using test_support::append;
using test_support::base64;

class Primitives : public test_support::ScratchDirTest {
 protected:
  Primitives() : ScratchDirTest("prim") {}
  fs::path write(const std::string& name, const std::string& json) const {
    std::ofstream(dir_ / name) << json;
    return dir_ / name;
  }
};

TEST_F(Primitives, StripsFansAndSparseAccessors) {
  // Four positions of a unit square (z = 0), then a sparse override lifting vertex 3 to z = 2.
  std::vector<unsigned char> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});  // 48 bytes
  append<std::uint16_t>(b, {3, 0});                        // sparse index (+ padding)
  append<float>(b, {1, 1, 2});                             // sparse value
  const std::string uri = "data:application/octet-stream;base64," + base64(b);
  const std::string json = R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + uri + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 2}, {"buffer": 0, "byteOffset": 52, "byteLength": 12}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 2],
       "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 2}}}],
    "meshes": [{"name": "strip", "primitives": [{"attributes": {"POSITION": 0}, "mode": 5}]},
               {"name": "fan", "primitives": [{"attributes": {"POSITION": 0}, "mode": 6}]},
               {"name": "sparse", "primitives": [{"attributes": {"POSITION": 1}, "mode": 5}]}],
    "nodes": [{"mesh": 0}, {"mesh": 1, "translation": [5, 0, 0]}, {"mesh": 2, "translation": [10, 0, 0]}],
    "scenes": [{"nodes": [0, 1, 2]}], "scene": 0})";
  const GltfScene g = load_gltf(write("prims.gltf", json));
  ASSERT_EQ(g.desc.meshes.size(), 3u);
  // Strip 0 1 2 3: triangles (0 1 2) and (2 1 3) (every other one flipped to keep the winding).
  EXPECT_EQ(g.desc.meshes[0].triangles, (std::vector<glm::uvec3>{{0, 1, 2}, {2, 1, 3}}));
  // Fan 0 1 2 3: (0 1 2) and (0 2 3).
  EXPECT_EQ(g.desc.meshes[1].triangles, (std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}}));
  for (std::size_t k = 0; k < 1; ++k) {
    const renderer::Mesh& m = g.desc.meshes[k];
    for (const glm::uvec3& t : m.triangles) {
      const glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
      EXPECT_GT(n.z, 0.0f);  // the strip keeps one winding (+z) although every other triangle is reversed
    }
  }
  EXPECT_EQ(g.desc.meshes[2].positions[3], glm::vec3(11, 1, 2));  // sparse value, translated
  EXPECT_EQ(g.desc.meshes[2].positions[2], glm::vec3(10, 1, 0));  // untouched ones stay
}

TEST_F(Primitives, ScenesArePickedByNameOrIndex) {
  std::vector<unsigned char> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  const std::string json = R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + base64(b) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}, {"mesh": 0, "translation": [0, 0, 7]}, {"mesh": 0, "translation": [0, 0, 9]}],
    "scenes": [{"name": "one", "nodes": [0]}, {"name": "two", "nodes": [1, 2]}], "scene": 0})";
  const fs::path f = write("scenes.gltf", json);
  EXPECT_EQ(load_gltf(f).desc.triangle_count(), 1u);  // the default scene
  GltfOptions by_name;
  by_name.scene = "two";
  const GltfScene two = load_gltf(f, by_name);
  EXPECT_EQ(two.desc.triangle_count(), 2u);
  EXPECT_NEAR(two.bounds_max.z, 9.0, 1e-12);
  GltfOptions by_index;
  by_index.scene = "1";
  EXPECT_EQ(load_gltf(f, by_index).desc.triangle_count(), 2u);
  by_index.scene = "2";
  EXPECT_THROW(load_gltf(f, by_index), InputError);
}

TEST_F(Primitives, LightsOnAnimatedNodesMove) {
  std::vector<unsigned char> b;
  append<float>(b, {0, 2});                // key times
  append<float>(b, {0, 0, 0, 4, 0, 0});    // translations
  const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 10}]}},
    "buffers": [{"byteLength": 32, "uri": "data:application/octet-stream;base64,)" + base64(b) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [2]},
                  {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}],
    "nodes": [{"name": "lamp", "translation": [0, 3, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
    "animations": [{"name": "slide", "samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}],
    "scenes": [{"nodes": [0]}], "scene": 0})";
  const GltfScene g = load_gltf(write("lamp.gltf", json));
  ASSERT_EQ(g.desc.lights.size(), 1u);
  ASSERT_EQ(g.motion.lights.size(), 1u);
  const SceneAnimator anim(g.desc, g.motion, g.cameras);
  renderer::SceneDesc d = g.desc;
  anim.evaluate(1.0, d);
  EXPECT_LT(glm::distance(d.lights[0].position, glm::vec3(2, 0, 0)), 1e-6f);  // the channel replaces the rest translation
  anim.evaluate(5.0, d);
  EXPECT_LT(glm::distance(d.lights[0].position, glm::vec3(4, 0, 0)), 1e-6f);  // held after the last key
}

// Triangles of every sample model from its accessors: per primitive, indices (or POSITION)
// count / 3 for TRIANGLES and count - 2 for strips and fans, times the uses of the mesh by the
// default scene's nodes. The counts are read from the JSON itself (tinygltf refuses Draco files,
// whose index accessors have no bufferView).
TEST(GltfSamples, TriangleCountsMatchTheAccessors) {
  const fs::path root = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf";
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string_view text = ext == ".glb" ? glb_json_chunk(bytes, entry.path().string()) : std::string_view(bytes);
    const nlohmann::json m = nlohmann::json::parse(text);
    std::size_t want = 0;
    std::function<void(std::size_t)> walk = [&](std::size_t n) {
      const nlohmann::json& node = m["nodes"][n];
      if (node.contains("mesh")) {
        for (const nlohmann::json& p : m["meshes"][node["mesh"].get<std::size_t>()]["primitives"]) {
          const std::size_t acc = p.contains("indices") ? p["indices"].get<std::size_t>() : p["attributes"]["POSITION"].get<std::size_t>();
          const std::size_t count = m["accessors"][acc]["count"].get<std::size_t>();
          const int mode = p.value("mode", 4);
          if (mode == 4) want += count / 3;
          else if (mode == 5 || mode == 6) want += count >= 2 ? count - 2 : 0;
        }
      }
      for (const nlohmann::json& c : node.value("children", nlohmann::json::array())) walk(c.get<std::size_t>());
    };
    const std::size_t scene = m.value("scene", std::size_t{0});
    for (const nlohmann::json& n : m["scenes"][scene]["nodes"]) walk(n.get<std::size_t>());
    EXPECT_EQ(load_gltf(entry.path()).desc.triangle_count(), want);
    ++checked;
  }
  EXPECT_GE(checked, 19);
}

}  // namespace
}  // namespace scenes
