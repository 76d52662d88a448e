// Hostile glTF files: offsets and sizes chosen to wrap the loader's bounds arithmetic or to
// make tinygltf read outside a buffer. Each must be refused with the element named, never read.
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include "tests/gltf_bytes.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace scenes {
namespace {

namespace fs = std::filesystem;

class Hostile : public test_support::ScratchDirTest {
 protected:
  Hostile() : ScratchDirTest("hostile") {}

  // A one-triangle file whose bufferView, accessor and sparse fields are spliced in as given.
  fs::path triangle(const std::string& view_extra, const std::string& accessor_extra, const std::string& more = "") const {
    std::vector<unsigned char> b;
    test_support::append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    test_support::append<std::uint16_t>(b, {1, 0});
    test_support::append<float>(b, {2, 0, 0});
    const std::string json = R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": 52, "uri": ")" + test_support::data_uri(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36)" + view_extra + R"(}, {"buffer": 0, "byteOffset": 36, "byteLength": 4},
                      {"buffer": 0, "byteOffset": 40, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3")" + accessor_extra + R"(}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0)" + more + "}";
    std::ofstream(dir_ / "t.gltf") << json;
    return dir_ / "t.gltf";
  }
  // The triangle mesh under the given nodes and scenes JSON (e.g. R"([{"mesh": 0}])").
  fs::path with_nodes(const std::string& nodes, const std::string& scenes) const {
    std::vector<unsigned char> b;
    test_support::append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    const std::string json = R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": 36, "uri": ")" + test_support::data_uri(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": )" + nodes + (scenes.empty() ? "" : R"(, "scenes": )" + scenes + R"(, "scene": 0)") + "}";
    std::ofstream(dir_ / "n.gltf") << json;
    return dir_ / "n.gltf";
  }
  // The InputError's element ("where") for loading `file`, or "" when it loads.
  static std::string refused_at(const fs::path& file) {
    try {
      load_gltf(file);
    } catch (const InputError& e) {
      return e.where() + ": " + e.message();
    }
    return "";
  }
};

TEST_F(Hostile, TheUntouchedTriangleLoads) { EXPECT_EQ(refused_at(triangle("", "")), ""); }

TEST_F(Hostile, AnAccessorOffsetNear2To64DoesNotWrapTheBoundsCheck) {
  // 2^64 - 16: offset + span wraps to a small number in unchecked size_t arithmetic.
  EXPECT_NE(refused_at(triangle("", R"(, "byteOffset": 18446744073709551600)")).find("accessors[0]"), std::string::npos);
}

TEST_F(Hostile, ABufferViewOffsetNear2To64IsRefusedBeforeTinygltfUsesIt) {
  EXPECT_NE(refused_at(triangle(R"(, "byteOffset": 18446744073709551600)", "")).find("bufferViews[0]"), std::string::npos);
}

TEST_F(Hostile, ABufferViewPastItsBufferIsRefused) {
  EXPECT_NE(refused_at(triangle(R"(, "byteOffset": 40)", "")).find("bufferViews[0]: bytes 40 + 36 run past"), std::string::npos);
}

TEST_F(Hostile, NegativeOffsetsAreRefusedNotReadAsZero) {
  EXPECT_NE(refused_at(triangle("", R"(, "byteOffset": -12)")).find("accessors[0].byteOffset: must not be negative"), std::string::npos);
  const std::string sparse = R"(, "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                                 "values": {"bufferView": 2, "byteOffset": -64}})";
  EXPECT_NE(refused_at(triangle("", sparse)).find("accessors[0].sparse.values.byteOffset: must not be negative"), std::string::npos);
  const std::string sparse_idx = R"(, "sparse": {"count": 1, "indices": {"bufferView": 1, "byteOffset": -2, "componentType": 5123},
                                     "values": {"bufferView": 2}})";
  EXPECT_NE(refused_at(triangle("", sparse_idx)).find("accessors[0].sparse.indices.byteOffset"), std::string::npos);
}

TEST_F(Hostile, ASparseCountBeyondTheAccessorIsRefused) {
  const std::string sparse = R"(, "sparse": {"count": 4, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 2}})";
  EXPECT_NE(refused_at(triangle("", sparse)).find("accessors[0].sparse.count"), std::string::npos);
  const std::string fine = R"(, "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 2}})";
  EXPECT_EQ(refused_at(triangle("", fine)), "");
}

TEST_F(Hostile, AnImageInABufferViewOutsideItsBufferIsNeverDecoded) {
  // tinygltf decodes bufferView images from buffer.data + byteOffset unchecked: the preflight
  // must refuse the view first.
  const std::string more = R"(, "images": [{"bufferView": 3, "mimeType": "image/png"}])";
  std::string file = triangle("", "", more);
  {
    std::ifstream in(file);
    std::string s((std::istreambuf_iterator<char>(in)), {});
    const std::string last = R"({"buffer": 0, "byteOffset": 40, "byteLength": 12}])";
    s.replace(s.find(last), last.size(), R"({"buffer": 0, "byteOffset": 40, "byteLength": 12}, {"buffer": 0, "byteOffset": 4000000, "byteLength": 100}])");
    std::ofstream(file) << s;
  }
  EXPECT_NE(refused_at(file).find("bufferViews[3]: bytes 4000000 + 100 run past"), std::string::npos);
  EXPECT_NE(refused_at(triangle("", "", R"(, "images": [{"bufferView": 7, "mimeType": "image/png"}])")).find("images[0].bufferView"), std::string::npos);
}

TEST_F(Hostile, TruncatedGlbContainersAreRefused) {
  auto glb = [&](const std::string& bytes) {
    std::ofstream(dir_ / "t.glb", std::ios::binary) << bytes;
    return refused_at(dir_ / "t.glb");
  };
  EXPECT_NE(glb("glTF").find("not a GLB"), std::string::npos);
  std::string header("glTF\x02\0\0\0\xff\xff\0\0\xff\xff\0\0JSON", 20);
  EXPECT_NE(glb(header).find("GLB header says"), std::string::npos);
  std::string chunk("glTF\x02\0\0\0\x18\0\0\0\xff\0\0\0JSON{}{}", 24);
  EXPECT_NE(glb(chunk).find("JSON chunk runs past"), std::string::npos);
}

}  // namespace
}  // namespace scenes

namespace scenes {
namespace {

// #17: the node graph must be the disjoint trees glTF requires, checked before any walk.
TEST_F(Hostile, SharedSubtreesCyclesAndDeepChainsAreRefusedBeforeAnyWalk) {
  // 40 levels, each listing its child twice: 2^40 paths if walked as a DAG.
  std::string dag = "[";
  for (int i = 0; i < 40; ++i) dag += R"({"children": [)" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]},";
  dag += R"({"mesh": 0}])";
  EXPECT_EQ(refused_at(with_nodes(dag, R"([{"nodes": [0]}])")),
            "nodes[0].children[1]: nodes[1] is already a child of nodes[0]; glTF requires the node hierarchy to be disjoint trees (one parent per node)");
  // Two parents of one node.
  EXPECT_EQ(refused_at(with_nodes(R"([{"children": [2]}, {"children": [2]}, {"mesh": 0}])", R"([{"nodes": [0, 1]}])")).substr(0, 59),
            "nodes[1].children[0]: nodes[2] is already a child of nodes[");
  // A cycle that no scene reaches is still a cycle.
  EXPECT_EQ(refused_at(with_nodes(R"([{"mesh": 0}, {"children": [2]}, {"children": [1]}])", R"([{"nodes": [0]}])")),
            "nodes[1]: is its own ancestor (a cycle in the node hierarchy)");
  EXPECT_EQ(refused_at(with_nodes(R"([{"children": [0], "mesh": 0}])", R"([{"nodes": [0]}])")),
            "nodes[0]: is its own ancestor (a cycle in the node hierarchy)");
  std::string chain = "[";
  for (int i = 0; i < 1500; ++i) chain += R"({"children": [)" + std::to_string(i + 1) + "]},";
  chain += R"({"mesh": 0}])";
  EXPECT_EQ(refused_at(with_nodes(chain, R"([{"nodes": [0]}])")), "nodes[1001]: node hierarchy deeper than 1000 levels");
  EXPECT_EQ(refused_at(with_nodes(R"([{"children": [7]}])", R"([{"nodes": [0]}])")), "nodes[0].children[0]: no such node 7");
}

TEST_F(Hostile, ASceneListsEachRootOnceAndAFileWithoutScenesDrawsEachNodeOnce) {
  EXPECT_EQ(refused_at(with_nodes(R"([{"children": [1]}, {"mesh": 0}])", R"([{"nodes": [0, 1]}])")),
            "scenes[0].nodes[1]: nodes[1] is a child of nodes[0]; a scene lists root nodes only");
  EXPECT_EQ(refused_at(with_nodes(R"([{"mesh": 0}])", R"([{"nodes": [0, 0]}])")), "scenes[0].nodes[1]: nodes[0] is listed twice");
  // No scenes: the roots are drawn, and their children once, through them (not again as roots).
  const GltfScene g = load_gltf(with_nodes(R"([{"children": [1], "translation": [5, 0, 0]}, {"mesh": 0}])", ""));
  EXPECT_EQ(g.desc.triangle_count(), 1u);
  EXPECT_FLOAT_EQ(g.bounds_min.x, 5.0f);
}

}  // namespace
}  // namespace scenes
