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
    const std::string last_view = R"({"buffer": 0, "byteOffset": 40, "byteLength": 12}])";
    s.replace(s.find(last_view), last_view.size(),
              R"({"buffer": 0, "byteOffset": 40, "byteLength": 12}, {"buffer": 0, "byteOffset": 4000000, "byteLength": 100}])");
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
