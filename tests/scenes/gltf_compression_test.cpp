// Compressed and quantised geometry: KHR_draco_mesh_compression (the sample models against their
// uncompressed or quantised versions), EXT_meshopt_compression (files encoded here with
// meshoptimizer's own encoders, .gltf and .glb), KHR_mesh_quantization (every component type the
// extension allows), and hostile compressed data (refused with the element named, never read).
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include "tests/gltf_bytes.h"
#include "tests/scratch.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace scenes {
namespace {

namespace fs = std::filesystem;

using test_support::append;
using test_support::data_uri;

fs::path sample(const std::string& rel) { return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / rel; }

// The InputError ("WHERE: WHAT") for loading `file`, or "" when it loads.
std::string refused_at(const fs::path& file) {
  try {
    load_gltf(file);
  } catch (const InputError& e) {
    return e.where() + ": " + e.message();
  }
  return "";
}

void pad4(std::vector<unsigned char>& b) {
  while (b.size() % 4 != 0) b.push_back(0);
}

// A GLB container of `json` and the binary chunk `bin`.
std::string glb(std::string json, std::vector<unsigned char> bin) {
  while (json.size() % 4 != 0) json += ' ';
  pad4(bin);
  std::string out = "glTF";
  auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534Au);
  out += json;
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(0x004E4942u);
  out.append(bin.begin(), bin.end());
  return out;
}

// ---- Sample models: compressed against uncompressed ------------------------------------------

// World-space triangle centroids of every drawn mesh (baked meshes and instances of prototypes).
std::vector<glm::dvec3> centroids(const GltfScene& g) {
  std::vector<glm::dvec3> out;
  auto add = [&](const renderer::Mesh& m, const glm::dmat4& t) {
    for (const glm::uvec3& tri : m.triangles) {
      glm::dvec3 c(0.0);
      for (int k = 0; k < 3; ++k) c += glm::dvec3(t * glm::dvec4(glm::dvec3(m.positions[tri[k]]), 1.0));
      out.push_back(c / 3.0);
    }
  };
  for (const renderer::Mesh& m : g.desc.meshes) {
    if (!m.prototype) add(m, glm::dmat4(1.0));
  }
  for (const renderer::Instance& i : g.desc.instances) add(g.desc.meshes[i.mesh], glm::dmat4(i.transform));
  return out;
}

// The largest distance from a point of `a` to its nearest point of `b`.
double farthest_nearest(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double worst = 0.0;
  for (const glm::dvec3& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& q : b) best = std::min(best, glm::dot(p - q, p - q));
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

// Same triangle count, same world bounds and the same surface (each triangle's centroid has one
// of the other's nearby, both ways) to 1e-3 of the bounding-box diagonal: Draco and
// KHR_mesh_quantization store positions with 11 to 16 bits, and Draco reorders triangles.
void expect_same_surface(const fs::path& a_file, const fs::path& b_file) {
  SCOPED_TRACE(a_file.string() + " vs " + b_file.string());
  const GltfScene a = load_gltf(a_file), b = load_gltf(b_file);
  ASSERT_GT(a.desc.triangle_count(), 0u);
  EXPECT_EQ(a.desc.triangle_count(), b.desc.triangle_count());
  const double tol = 1e-3 * glm::length(a.bounds_max - a.bounds_min);
  EXPECT_LT(glm::length(a.bounds_min - b.bounds_min), tol);
  EXPECT_LT(glm::length(a.bounds_max - b.bounds_max), tol);
  const std::vector<glm::dvec3> ca = centroids(a), cb = centroids(b);
  EXPECT_LT(farthest_nearest(ca, cb), tol);
  EXPECT_LT(farthest_nearest(cb, ca), tol);
}

TEST(Compression, DracoAvocadoMatchesTheQuantizedAvocado) {
  expect_same_surface(sample("Avocado/draco/Avocado.gltf"), sample("Avocado/quantized/Avocado.gltf"));
}

TEST(Compression, DracoSkinnedModelsMatchTheirOriginalsAtRest) {
  // Skinned meshes compared as loaded (the bind pose, no skinning applied).
  expect_same_surface(sample("RiggedSimple/draco/RiggedSimple.gltf"), sample("RiggedSimple/RiggedSimple.glb"));
  expect_same_surface(sample("CesiumMan/draco/CesiumMan.gltf"), sample("CesiumMan/CesiumMan.glb"));
}

TEST(Compression, DracoGlbLoadsLikeItsGltf) {
  // The Draco Avocado repacked as a GLB (buffer 0 the binary chunk; no materials, whose images
  // are files beside the .gltf): its index accessor without a bufferView goes through the GLB
  // container's JSON rewrite.
  const fs::path src = sample("Avocado/draco/Avocado.gltf");
  std::ifstream in(src);
  nlohmann::json doc = nlohmann::json::parse(in);
  std::ifstream bin_in(sample("Avocado/draco/Avocado.bin"), std::ios::binary);
  const std::vector<unsigned char> bin((std::istreambuf_iterator<char>(bin_in)), std::istreambuf_iterator<char>());
  doc["buffers"][0].erase("uri");
  for (const char* key : {"images", "textures", "samplers", "materials"}) doc.erase(key);
  doc["meshes"][0]["primitives"][0].erase("material");
  const fs::path dir = test_support::fresh_dir("draco_glb");
  std::ofstream(dir / "Avocado.glb", std::ios::binary) << glb(doc.dump(), bin);
  expect_same_surface(dir / "Avocado.glb", src);
  fs::remove_all(dir);
}

TEST(Compression, DracoAttributesKeepTheirDeclaredTypes) {
  // Avocado: TEXCOORD_0, NORMAL and TANGENT decoded too (used for its normal map).
  const GltfScene g = load_gltf(sample("Avocado/draco/Avocado.gltf"));
  ASSERT_EQ(g.desc.meshes.size(), 1u);
  const renderer::Mesh& m = g.desc.meshes[0];
  EXPECT_EQ(m.positions.size(), 406u);
  EXPECT_EQ(m.normals.size(), m.positions.size());
  EXPECT_EQ(m.uv0.size(), m.positions.size());
  EXPECT_EQ(m.tangents.size(), m.positions.size());
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
  EXPECT_TRUE(g.warnings.empty()) << g.warnings.front();
}

// ---- Files built here -------------------------------------------------------------------------

class CompressionFile : public test_support::ScratchDirTest {
 protected:
  CompressionFile() : ScratchDirTest("compress") {}
  fs::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
};

// Compressed views: their data goes to buffer 0, their uncompressed layout to the placeholder
// buffer 1 (no uri), as gltfpack writes them.
struct MeshoptViews {
  std::vector<unsigned char> compressed;
  std::string json;              // the bufferViews, comma-separated
  std::size_t fallback = 0;      // bytes of the placeholder buffer so far
  int count = 0;

  int add(const std::vector<unsigned char>& encoded, std::size_t n, std::size_t stride, const std::string& mode,
          const std::string& filter = "NONE") {
    const bool attributes = mode == "ATTRIBUTES";
    json += std::string(count ? ", " : "") + R"({"buffer": 1, "byteOffset": )" + std::to_string(fallback) + R"(, "byteLength": )" +
            std::to_string(n * stride) + (attributes ? R"(, "byteStride": )" + std::to_string(stride) : "") +
            R"(, "extensions": {"EXT_meshopt_compression": {"buffer": 0, "byteOffset": )" + std::to_string(compressed.size()) +
            R"(, "byteLength": )" + std::to_string(encoded.size()) + R"(, "byteStride": )" + std::to_string(stride) +
            R"(, "count": )" + std::to_string(n) + R"(, "mode": ")" + mode + R"(", "filter": ")" + filter + R"("}}})";
    compressed.insert(compressed.end(), encoded.begin(), encoded.end());
    pad4(compressed);
    fallback += (n * stride + 3) / 4 * 4;
    return count++;
  }
};

std::vector<unsigned char> encode_vertices(const void* data, std::size_t n, std::size_t stride) {
  std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(n, stride));
  out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, n, stride));
  return out;
}

// A 4 x 3 grid of vertices (z a bump, normals tilted) and its 12 triangles.
struct Grid {
  std::vector<float> positions, normals;  // xyz, xyzw (w unused)
  std::vector<std::uint32_t> indices;
  Grid() {
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        const float z = 0.25f * static_cast<float>(x * (3 - x) + y);
        positions.insert(positions.end(), {0.5f * static_cast<float>(x), 0.75f * static_cast<float>(y), z});
        const glm::vec3 n = glm::normalize(glm::vec3(0.1f * static_cast<float>(x) - 0.15f, 0.2f * static_cast<float>(y) - 0.2f, 1.0f));
        normals.insert(normals.end(), {n.x, n.y, n.z, 0.0f});
      }
    for (std::uint32_t y = 0; y < 2; ++y)
      for (std::uint32_t x = 0; x < 3; ++x) {
        const std::uint32_t v = y * 4 + x;
        indices.insert(indices.end(), {v, v + 1, v + 5, v, v + 5, v + 4});
      }
  }
  std::size_t vertices() const { return positions.size() / 3; }
};

// A meshopt file of the grid twice: mesh 0 with TRIANGLES-coded 32-bit indices, mesh 1 with
// INDICES-coded 16-bit ones; positions plain, normals through the OCTAHEDRAL filter (8-bit).
std::string meshopt_grid_json(const Grid& g, MeshoptViews& v) {
  const std::size_t nv = g.vertices();
  const int pos = v.add(encode_vertices(g.positions.data(), nv, 12), nv, 12, "ATTRIBUTES");
  std::vector<signed char> oct(nv * 4);
  meshopt_encodeFilterOct(oct.data(), nv, 4, 8, g.normals.data());
  const int nrm = v.add(encode_vertices(oct.data(), nv, 4), nv, 4, "ATTRIBUTES", "OCTAHEDRAL");
  std::vector<unsigned char> tri(meshopt_encodeIndexBufferBound(g.indices.size(), nv));
  tri.resize(meshopt_encodeIndexBuffer(tri.data(), tri.size(), g.indices.data(), g.indices.size()));
  const int idx32 = v.add(tri, g.indices.size(), 4, "TRIANGLES");
  const std::vector<std::uint16_t> idx16(g.indices.begin(), g.indices.end());
  std::vector<unsigned char> seq(meshopt_encodeIndexSequenceBound(idx16.size(), nv));
  seq.resize(meshopt_encodeIndexSequence(seq.data(), seq.size(), idx16.data(), idx16.size()));
  const int idx16v = v.add(seq, idx16.size(), 2, "INDICES");
  const std::string n = std::to_string(nv), ni = std::to_string(g.indices.size());
  return R"("bufferViews": [)" + v.json + R"(],
    "accessors": [{"bufferView": )" + std::to_string(pos) + R"(, "componentType": 5126, "count": )" + n + R"(, "type": "VEC3"},
                  {"bufferView": )" + std::to_string(nrm) + R"(, "componentType": 5120, "normalized": true, "count": )" + n + R"(, "type": "VEC3"},
                  {"bufferView": )" + std::to_string(idx32) + R"(, "componentType": 5125, "count": )" + ni + R"(, "type": "SCALAR"},
                  {"bufferView": )" + std::to_string(idx16v) + R"(, "componentType": 5123, "count": )" + ni + R"(, "type": "SCALAR"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]},
               {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 3}]}],
    "nodes": [{"mesh": 0}, {"mesh": 1}], "scenes": [{"nodes": [0, 1]}], "scene": 0)";
}

// The file's start: asset and extensions (the normals are BYTE: KHR_mesh_quantization).
std::string meshopt_header(bool required = true) {
  return std::string(R"({"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_meshopt_compression", "KHR_mesh_quantization"],
    "extensionsRequired": [)") + (required ? R"("EXT_meshopt_compression", )" : "") + R"("KHR_mesh_quantization"],
    )";
}

// A triangle's indices rotated to start at the smallest (the TRIANGLES codec may rotate them).
glm::uvec3 canonical(glm::uvec3 t) {
  while (t.x > t.y || t.x > t.z) t = glm::uvec3(t.y, t.z, t.x);
  return t;
}

void expect_grid(const GltfScene& s, const Grid& g) {
  ASSERT_EQ(s.desc.meshes.size(), 2u);
  for (const renderer::Mesh& m : s.desc.meshes) {
    ASSERT_EQ(m.positions.size(), g.vertices());
    for (std::size_t k = 0; k < g.vertices(); ++k) {
      EXPECT_EQ(m.positions[k], glm::vec3(g.positions[3 * k], g.positions[3 * k + 1], g.positions[3 * k + 2])) << "vertex " << k;
      // 8-bit octahedral: a few thousandths off the original direction.
      EXPECT_GT(glm::dot(m.normals[k], glm::vec3(g.normals[4 * k], g.normals[4 * k + 1], g.normals[4 * k + 2])), 0.998f) << "vertex " << k;
    }
    ASSERT_EQ(m.triangles.size(), g.indices.size() / 3);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const glm::uvec3 want(g.indices[3 * t], g.indices[3 * t + 1], g.indices[3 * t + 2]);
      EXPECT_EQ(canonical(m.triangles[t]), canonical(want)) << "triangle " << t;
    }
  }
}

TEST_F(CompressionFile, MeshoptGltfLoadsToTheOriginalPositionsAndTriangles) {
  const Grid g;
  MeshoptViews v;
  const std::string body = meshopt_grid_json(g, v);
  const std::string json = meshopt_header() + R"("buffers": [{"byteLength": )" + std::to_string(v.compressed.size()) + R"(, "uri": ")" +
                           data_uri(v.compressed) + R"("}, {"byteLength": )" + std::to_string(v.fallback) +
                           R"(, "extensions": {"EXT_meshopt_compression": {"fallback": true}}}],
    )" + body + "}";
  const GltfScene s = load_gltf(write("grid.gltf", json));
  expect_grid(s, g);
  EXPECT_TRUE(s.warnings.empty());
}

TEST_F(CompressionFile, MeshoptGlbWithAPlaceholderLargerThanItsBinaryChunkLoads) {
  // tinygltf alone fills a GLB's uri-less buffer 1 from the binary chunk and refuses the file
  // when the chunk is shorter, which a compressed file's chunk is.
  const Grid g;
  MeshoptViews v;
  const std::string body = meshopt_grid_json(g, v);
  ASSERT_LT(v.compressed.size(), v.fallback);
  const std::string json = meshopt_header() + R"("buffers": [{"byteLength": )" + std::to_string(v.compressed.size()) +
                           R"(}, {"byteLength": )" + std::to_string(v.fallback) + R"(}],
    )" + body + "}";
  expect_grid(load_gltf(write("grid.glb", glb(json, v.compressed))), g);
}

TEST_F(CompressionFile, MeshoptFileWithoutTheExtensionRequiredStillDecodes) {
  // A file may list the extension as used only; this loader still decodes the views (the
  // placeholder buffer has no data to fall back on).
  const Grid g;
  MeshoptViews v;
  const std::string body = meshopt_grid_json(g, v);
  const std::string json = meshopt_header(false) + R"("buffers": [{"byteLength": )" + std::to_string(v.compressed.size()) + R"(, "uri": ")" + data_uri(v.compressed) +
                           R"("}, {"byteLength": )" + std::to_string(v.fallback) + R"(}],
    )" + body + "}";
  expect_grid(load_gltf(write("grid.gltf", json)), g);
}

TEST_F(CompressionFile, MeshoptExponentialFilterDecodesAsMeshoptDoes) {
  // Positions through the EXPONENTIAL filter (15-bit mantissas), no indices: the loaded
  // positions are exactly meshoptimizer's own decoding, and near the originals.
  const Grid g;
  const std::size_t nv = g.vertices();
  std::vector<std::uint32_t> encoded(nv * 3);
  meshopt_encodeFilterExp(encoded.data(), nv, 12, 15, g.positions.data());
  std::vector<std::uint32_t> want = encoded;
  meshopt_decodeFilterExp(want.data(), nv, 12);
  MeshoptViews v;
  v.add(encode_vertices(encoded.data(), nv, 12), nv, 12, "ATTRIBUTES", "EXPONENTIAL");
  const std::string json = meshopt_header() + R"("buffers": [{"byteLength": )" + std::to_string(v.compressed.size()) + R"(, "uri": ")" +
                           data_uri(v.compressed) + R"("}, {"byteLength": )" + std::to_string(v.fallback) + R"(}],
    "bufferViews": [)" + v.json + R"(],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" + std::to_string(nv) + R"(, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  const GltfScene s = load_gltf(write("exp.gltf", json));
  ASSERT_EQ(s.desc.meshes.size(), 1u);
  ASSERT_EQ(s.desc.meshes[0].positions.size(), nv);
  for (std::size_t k = 0; k < nv; ++k) {
    float f[3];
    std::memcpy(f, want.data() + 3 * k, sizeof f);
    const glm::vec3 w(f[0], f[1], f[2]);
    EXPECT_EQ(s.desc.meshes[0].positions[k], w) << "vertex " << k;
    EXPECT_LT(glm::distance(w, glm::vec3(g.positions[3 * k], g.positions[3 * k + 1], g.positions[3 * k + 2])), 1e-3f) << "vertex " << k;
  }
  EXPECT_EQ(s.desc.meshes[0].triangles.size(), nv / 3);
}

// ---- KHR_mesh_quantization --------------------------------------------------------------------

TEST_F(CompressionFile, QuantizedTriangleDequantisesThroughItsNode) {
  // SHORT normalised positions, node scale 2 and translation (1, 2, 3); BYTE normalised
  // normals (stride 4); UNSIGNED_SHORT normalised texcoords.
  std::vector<unsigned char> b;
  append<std::int16_t>(b, {0, 0, 0, 0, 32767, 0, 0, 0, 0, -32767, 16384, 0});  // 3 x (xyz + pad)
  append<std::int8_t>(b, {0, 0, 127, 0, 127, 0, 0, 0, 0, -128, 0, 0});         // 3 x (xyz + pad)
  append<std::uint16_t>(b, {0, 0, 65535, 0, 32768, 65535});                      // 3 x uv
  const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_mesh_quantization"],
    "extensionsRequired": ["KHR_mesh_quantization"],
    "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + data_uri(b) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 24, "byteStride": 8}, {"buffer": 0, "byteOffset": 24, "byteLength": 12, "byteStride": 4},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 12, "byteStride": 4}],
    "accessors": [{"bufferView": 0, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC3"},
                  {"bufferView": 1, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3"},
                  {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC2"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}]}],
    "nodes": [{"mesh": 0, "translation": [1, 2, 3], "scale": [2, 2, 2]}], "scenes": [{"nodes": [0]}], "scene": 0})";
  const GltfScene g = load_gltf(write("q.gltf", json));
  ASSERT_EQ(g.desc.meshes.size(), 1u);
  const renderer::Mesh& m = g.desc.meshes[0];
  ASSERT_EQ(m.positions.size(), 3u);
  const glm::vec3 want_pos[3] = {{1, 2, 3}, {3, 2, 3}, {1, 0, 3 + 2 * 16384.0f / 32767.0f}};
  const glm::vec3 want_nrm[3] = {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};  // -128 clamps to -1
  const glm::vec2 want_uv[3] = {{0, 0}, {1, 0}, {32768.0f / 65535.0f, 1}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(glm::distance(m.positions[static_cast<std::size_t>(k)], want_pos[k]), 1e-6f) << k;
    EXPECT_LT(glm::distance(m.normals[static_cast<std::size_t>(k)], want_nrm[k]), 1e-6f) << k;
    EXPECT_LT(glm::distance(m.uv0[static_cast<std::size_t>(k)], want_uv[k]), 1e-7f) << k;
  }
  EXPECT_EQ(g.bounds_min, glm::dvec3(1, 0, 3));
}

// A component type the extension allows, and how a stored integer reads.
struct Quant {
  int type;
  bool normalized;
  double max;  // the type's largest value
  bool is_signed;
  std::size_t size;
  double read(double raw) const { return normalized ? std::max(raw / max, -1.0) : raw; }
};
const Quant kByte{5120, false, 127, true, 1}, kByteN{5120, true, 127, true, 1}, kUByte{5121, false, 255, false, 1},
    kUByteN{5121, true, 255, false, 1}, kShort{5122, false, 32767, true, 2}, kShortN{5122, true, 32767, true, 2},
    kUShort{5123, false, 65535, false, 2}, kUShortN{5123, true, 65535, false, 2};

// Appends `raw` (already integers of type q) as q's bytes, each element padded to 4 bytes.
void append_elements(std::vector<unsigned char>& b, const Quant& q, const std::vector<std::vector<int>>& raw) {
  for (const std::vector<int>& e : raw) {
    for (int v : e) {
      if (q.size == 1) append<std::int8_t>(b, {static_cast<std::int8_t>(static_cast<std::uint8_t>(v & 0xff))});
      else append<std::int16_t>(b, {static_cast<std::int16_t>(static_cast<std::uint16_t>(v & 0xffff))});
    }
    pad4(b);
  }
}

TEST_F(CompressionFile, EveryQuantizedComponentTypeIsRead) {
  // POSITION and TEXCOORD_n: all eight 8/16-bit types; NORMAL and TANGENT: BYTE and SHORT
  // normalised. File k pairs the k-th of each list.
  const Quant pos_types[] = {kShortN, kByte, kByteN, kUByte, kUByteN, kShort, kUShort, kUShortN};
  const Quant uv_types[] = {kUShortN, kByte, kByteN, kUByte, kUByteN, kShort, kShortN, kUShort};
  const Quant unit_types[] = {kByteN, kShortN};
  for (int k = 0; k < 8; ++k) {
    const Quant& pq = pos_types[k];
    const Quant& uq = uv_types[k];
    const Quant& nq = unit_types[k % 2];
    SCOPED_TRACE("file " + std::to_string(k));
    const int s = pq.is_signed ? -1 : 1;  // a negative coordinate where the type has one
    const std::vector<std::vector<int>> pos = {{0, 0, 0}, {100, 0, 20}, {0, 100 * s, 50}};
    const std::vector<std::vector<int>> uv = {{0, 0}, {100, 20}, {30, 110}};
    const int one = static_cast<int>(nq.max);
    const std::vector<std::vector<int>> nrm = {{0, 0, one}, {0, one, 0}, {-one, 0, 0}};
    const std::vector<std::vector<int>> tan = {{one, 0, 0, -one}, {one, 0, 0, -one}, {0, 0, one, one}};
    std::vector<unsigned char> b;
    append_elements(b, pq, pos);
    const std::size_t o1 = b.size();
    append_elements(b, nq, nrm);
    const std::size_t o2 = b.size();
    append_elements(b, nq, tan);
    const std::size_t o3 = b.size();
    append_elements(b, uq, uv);
    auto view = [&](std::size_t off, std::size_t end) {
      return R"({"buffer": 0, "byteOffset": )" + std::to_string(off) + R"(, "byteLength": )" + std::to_string(end - off) +
             R"(, "byteStride": )" + std::to_string((end - off) / 3) + "}";
    };
    auto accessor = [](int v, const Quant& q, const char* type) {
      return R"({"bufferView": )" + std::to_string(v) + R"(, "componentType": )" + std::to_string(q.type) + R"(, "normalized": )" +
             (q.normalized ? "true" : "false") + R"(, "count": 3, "type": ")" + type + R"("})";
    };
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_mesh_quantization"],
      "extensionsRequired": ["KHR_mesh_quantization"],
      "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + data_uri(b) + R"("}],
      "bufferViews": [)" + view(0, o1) + ", " + view(o1, o2) + ", " + view(o2, o3) + ", " + view(o3, b.size()) + R"(],
      "accessors": [)" + accessor(0, pq, "VEC3") + ", " + accessor(1, nq, "VEC3") + ", " + accessor(2, nq, "VEC4") + ", " +
                             accessor(3, uq, "VEC2") + R"(],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TANGENT": 2, "TEXCOORD_0": 3}}]}],
      "nodes": [{"mesh": 0, "translation": [1, 2, 3], "scale": [0.5, 0.5, 0.5]}], "scenes": [{"nodes": [0]}], "scene": 0})";
    const GltfScene g = load_gltf(write("q" + std::to_string(k) + ".gltf", json));
    ASSERT_EQ(g.desc.meshes.size(), 1u);
    const renderer::Mesh& m = g.desc.meshes[0];
    ASSERT_EQ(m.positions.size(), 3u);
    ASSERT_EQ(m.tangents.size(), 3u);
    const glm::vec3 want_nrm[3] = {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}};
    const glm::vec4 want_tan[3] = {{1, 0, 0, -1}, {1, 0, 0, -1}, {0, 0, 1, 1}};
    for (std::size_t v = 0; v < 3; ++v) {
      const glm::dvec3 p(pq.read(pos[v][0]), pq.read(pos[v][1]), pq.read(pos[v][2]));
      EXPECT_LT(glm::distance(glm::dvec3(m.positions[v]), glm::dvec3(1, 2, 3) + 0.5 * p), 1e-5) << "vertex " << v;
      EXPECT_LT(glm::distance(m.normals[v], want_nrm[v]), 1e-6f) << "vertex " << v;
      EXPECT_LT(glm::distance(m.tangents[v], want_tan[v]), 1e-6f) << "vertex " << v;
      EXPECT_LT(glm::distance(glm::dvec2(m.uv0[v]), glm::dvec2(uq.read(uv[v][0]), uq.read(uv[v][1]))), 1e-6) << "vertex " << v;
    }
  }
}

// ---- Hostile compressed data ------------------------------------------------------------------

class HostileCompression : public CompressionFile {
 protected:
  // A Draco primitive (the Avocado's accessors and POSITION id) whose extension bufferView is
  // views[1] = `draco`, spliced with `view_extra` (fields of that view) and `ext_extra` (fields
  // of the extension; a repeated key: the last one counts).
  fs::path draco_file(const std::vector<unsigned char>& draco, const std::string& view_extra = "", const std::string& ext_extra = "",
                      int index_count = 2046, int point_count = 406) const {
    std::vector<unsigned char> b(4, 0);
    b.insert(b.end(), draco.begin(), draco.end());
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_draco_mesh_compression"],
      "extensionsRequired": ["KHR_draco_mesh_compression"],
      "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + data_uri(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": )" + std::to_string(draco.size()) + view_extra + R"(}],
      "accessors": [{"componentType": 5123, "count": )" + std::to_string(index_count) + R"(, "type": "SCALAR"},
                    {"componentType": 5126, "count": )" + std::to_string(point_count) + R"(, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0,
        "extensions": {"KHR_draco_mesh_compression": {"bufferView": 1, "attributes": {"POSITION": 3})" + ext_extra + R"(}}}]}],
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
    return write("draco.gltf", json);
  }
  // One meshopt ATTRIBUTES view of three float positions (compressed_, and the triangle using
  // them); `ext_fields` are its extension object's (a repeated key: the last one counts).
  // `view_length`: the parent view's byteLength (36 for the three positions).
  fs::path meshopt_file(const std::string& ext_fields, const std::string& buffer1 = R"({"byteLength": 36})",
                        const std::string& more = "", std::uint64_t view_length = 36) const {
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_meshopt_compression"],
      "extensionsRequired": ["EXT_meshopt_compression"],
      "buffers": [{"byteLength": )" + std::to_string(compressed_.size()) + R"(, "uri": ")" + data_uri(compressed_) + R"("}, )" + buffer1 + R"(],
      "bufferViews": [{"buffer": 1, "byteLength": )" + std::to_string(view_length) + view_stride_ + R"(, "extensions": {"EXT_meshopt_compression": {)" + ext_fields + R"(}}}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0)" + more + "}";
    return write("meshopt.gltf", json);
  }
  std::string good_fields() const {
    return R"("buffer": 0, "byteLength": )" + std::to_string(compressed_.size()) + R"(, "byteStride": 12, "count": 3, "mode": "ATTRIBUTES")";
  }
  void SetUp() override {
    CompressionFile::SetUp();
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    compressed_ = encode_vertices(p, 3, 12);
  }
  std::vector<unsigned char> compressed_;
  std::string view_stride_ = R"(, "byteStride": 12)";  // the parent view's (index views have none)
};

std::vector<unsigned char> avocado_draco_bytes() {
  // bufferViews[0] of the Draco Avocado: bytes 0 to 8722 of Avocado.bin.
  std::ifstream in(sample("Avocado/draco/Avocado.bin"), std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  b.resize(std::min<std::size_t>(b.size(), 8722));
  return b;
}

const std::string kDracoWhere = "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression";

TEST_F(HostileCompression, TheUntouchedFilesLoad) {
  EXPECT_EQ(refused_at(meshopt_file(good_fields())), "");
  const GltfScene g = load_gltf(draco_file(avocado_draco_bytes()));
  EXPECT_EQ(g.desc.triangle_count(), 682u);
  EXPECT_TRUE(g.warnings.empty());
}

TEST_F(HostileCompression, DracoCountsThatDisagreeWithTheAccessorsWarn) {
  // The decoded data is used; the accessors' counts are only what the file claimed.
  const GltfScene g = load_gltf(draco_file(avocado_draco_bytes(), "", "", 2000, 400));
  EXPECT_EQ(g.desc.triangle_count(), 682u);
  ASSERT_EQ(g.warnings.size(), 2u);
  EXPECT_NE(g.warnings[0].find(kDracoWhere + ": decoded 2046 indices, accessors[0] says 2000"), std::string::npos) << g.warnings[0];
  EXPECT_NE(g.warnings[1].find(kDracoWhere + ".attributes.POSITION: decoded 406 points, accessors[1] says 400"), std::string::npos) << g.warnings[1];
}

TEST_F(HostileCompression, ADracoBufferViewPastItsBufferIsRefused) {
  // The view itself past the buffer: the preflight names it.
  EXPECT_NE(refused_at(draco_file(avocado_draco_bytes(), R"(, "byteOffset": 4000)")).find("bufferViews[1]"), std::string::npos);
  // The extension naming a view that does not exist.
  const std::string r = refused_at(draco_file(avocado_draco_bytes(), "", R"(, "bufferView": 7)"));
  EXPECT_NE(r.find(kDracoWhere + ".bufferView"), std::string::npos) << r;
}

TEST_F(HostileCompression, GarbageAndTruncatedDracoDataIsRefused) {
  std::vector<unsigned char> garbage(600);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<unsigned char>((i * 2654435761u) >> 13);
  std::string r = refused_at(draco_file(garbage));
  EXPECT_NE(r.find(kDracoWhere + ": the Draco data does not decode"), std::string::npos) << r;
  // "DRACO" and a valid header, then cut short at various lengths: refused (or, were a prefix
  // complete, loaded), never a crash.
  const std::vector<unsigned char> whole = avocado_draco_bytes();
  for (std::size_t n : {5, 11, 40, 300, 2000, 6000, 8700}) {
    SCOPED_TRACE(n);
    r = refused_at(draco_file(std::vector<unsigned char>(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n))));
    EXPECT_NE(r.find(kDracoWhere), std::string::npos) << r;
  }
}

TEST_F(HostileCompression, ADracoAttributeIdThatDoesNotExistIsRefused) {
  const std::string r = refused_at(draco_file(avocado_draco_bytes(), "", R"(, "attributes": {"POSITION": 9})"));
  EXPECT_NE(r.find(kDracoWhere + ".attributes.POSITION: no Draco attribute has the unique id 9"), std::string::npos) << r;
}

const std::string kMeshoptWhere = "bufferViews[0].extensions.EXT_meshopt_compression";

TEST_F(HostileCompression, AMeshoptSourceRangePastItsBufferIsRefused) {
  std::string r = refused_at(meshopt_file(good_fields() + R"(, "byteOffset": 8)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": bytes 8 + "), std::string::npos) << r;
  // 2^64 - 16: offset + length wraps around in unchecked arithmetic.
  r = refused_at(meshopt_file(good_fields() + R"(, "byteOffset": 18446744073709551600)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": bytes 18446744073709551600"), std::string::npos) << r;
  r = refused_at(meshopt_file(good_fields() + R"(, "byteOffset": -4)"));
  EXPECT_NE(r.find(kMeshoptWhere + ".byteOffset: must not be negative"), std::string::npos) << r;
  // The placeholder as the source: it has no data.
  r = refused_at(meshopt_file(good_fields() + R"(, "buffer": 1)"));
  EXPECT_NE(r.find("a placeholder without data"), std::string::npos) << r;
  r = refused_at(meshopt_file(good_fields() + R"(, "buffer": 5)"));
  EXPECT_NE(r.find(kMeshoptWhere + ".buffer: refers to no existing element"), std::string::npos) << r;
}

TEST_F(HostileCompression, AbsurdOrOverflowingMeshoptCountsAreRefusedBeforeAllocating) {
  // count x byteStride wraps around 2^64.
  std::string r = refused_at(meshopt_file(good_fields() + R"(, "count": 4611686018427387904, "byteStride": 8)"));
  EXPECT_NE(r.find(kMeshoptWhere + ".count: 4611686018427387904 exceeds the supported 134217728"), std::string::npos) << r;
  // 2^27 elements of 32 bytes (4 GiB): past the bound on decoded views.
  r = refused_at(meshopt_file(good_fields() + R"(, "count": 134217728, "byteStride": 32)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": decodes to 4294967296 bytes, more than the supported"), std::string::npos) << r;
  // 2^25 x 12 bytes = 384 MiB claimed from a stream of a few dozen bytes, the views agreeing.
  r = refused_at(meshopt_file(good_fields() + R"(, "count": 33554432)", R"({"byteLength": 402653184})", "", 402653184));
  EXPECT_NE(r.find(kMeshoptWhere + ": byteLength " + std::to_string(compressed_.size()) + " is too short to hold 33554432 ATTRIBUTES elements"),
            std::string::npos) << r;
  // A count that disagrees with the parent view's byteLength.
  r = refused_at(meshopt_file(good_fields() + R"(, "count": 4)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": count 4 x byteStride 12 = 48 bytes, but the bufferView's byteLength is 36"), std::string::npos) << r;
}

TEST_F(HostileCompression, MeshoptLayoutsTheDecodersCannotTakeAreRefusedNotAsserted) {
  // meshoptimizer asserts (aborts) on these strides; the loader must refuse them first.
  const std::pair<std::string, std::string> cases[] = {
      {R"(, "byteStride": 6, "count": 6)", ".byteStride: expected a multiple of 4"},
      {R"(, "byteStride": 0)", ".byteStride: expected a multiple of 4"},
      {R"(, "byteStride": 512)", ".byteStride: expected a multiple of 4"},
      {R"(, "mode": "TRIANGLES", "byteStride": 3, "count": 12)", ".byteStride: expected 2 or 4 for TRIANGLES"},
      {R"(, "mode": "TRIANGLES", "byteStride": 4, "count": 10)", ".count: must be a multiple of 3"},
      {R"(, "mode": "INDICES", "byteStride": 4, "count": 9, "filter": "OCTAHEDRAL")", ".filter: must be NONE for INDICES"},
      {R"(, "filter": "OCTAHEDRAL")", ".byteStride: expected 4 or 8 for the OCTAHEDRAL filter"},
      {R"(, "filter": "QUATERNION")", ".byteStride: expected 8 for the QUATERNION filter"},
      {R"(, "filter": "ZIP")", ".filter: expected NONE, OCTAHEDRAL"},
      {R"(, "mode": "POINTS")", ".mode: expected ATTRIBUTES, TRIANGLES or INDICES"},
  };
  for (const auto& [fields, want] : cases) {
    SCOPED_TRACE(fields);
    const std::string r = refused_at(meshopt_file(good_fields() + fields));
    EXPECT_NE(r.find(kMeshoptWhere + want), std::string::npos) << r;
  }
}

TEST_F(HostileCompression, GarbageMeshoptDataIsRefused) {
  // A vertex stream read as an index sequence: the header is wrong.
  view_stride_ = "";
  std::string r = refused_at(meshopt_file(good_fields() + R"(, "mode": "INDICES", "byteStride": 4, "count": 9)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": the compressed data does not decode"), std::string::npos) << r;
  // A vertex stream cut short (its tail lost).
  view_stride_ = R"(, "byteStride": 12)";
  r = refused_at(meshopt_file(good_fields() + R"(, "byteLength": 20)"));
  EXPECT_NE(r.find(kMeshoptWhere + ": the compressed data does not decode"), std::string::npos) << r;
  // Bytes that are no meshopt stream at all.
  compressed_.assign(compressed_.size(), 0x5a);
  r = refused_at(meshopt_file(good_fields()));
  EXPECT_NE(r.find(kMeshoptWhere + ": the compressed data does not decode"), std::string::npos) << r;
}

TEST_F(HostileCompression, AnImageInAPlaceholderBufferIsRefused) {
  // tinygltf decodes images from their buffer's data; a placeholder has none.
  const std::string r = refused_at(meshopt_file(good_fields(), R"({"byteLength": 36})",
                                                R"(, "images": [{"bufferView": 0, "mimeType": "image/png"}])"));
  EXPECT_NE(r.find("images[0].bufferView: lies in buffers[1], which has no uri"), std::string::npos) << r;
}

}  // namespace
}  // namespace scenes
