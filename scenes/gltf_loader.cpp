#include "scenes/gltf_loader.h"

#include "renderer/mesh_ops.h"
#include "scenes/error.h"
#include "scenes/gltf_coverage.h"
#include "scenes/gltf_compression.h"
#include "scenes/gltf_preflight.h"
#include "portable/math.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <utility>

namespace scenes {
namespace {


// Largest accessor element count accepted (2^27, ~134M: far beyond any renderable mesh here).
constexpr std::size_t kMaxElements = std::size_t{1} << 27;

class Reader {
 public:
  Reader(const tinygltf::Model& m, std::string file) : m_(m), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw InputError(file_, where, what); }

  // Reads accessor `index` as `components` floats per element (normalised integers mapped to
  // [0, 1] / [-1, 1] as the spec says), sparse substitution included.
  std::vector<float> floats(int index, int components) const {
    const tinygltf::Accessor& a = accessor(index);
    const std::string where = "accessors[" + std::to_string(index) + "]";
    if (tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)) != components) {
      fail(where, "expected " + std::to_string(components) + " components per element");
    }
    if (a.count > kMaxElements) fail(where, "count " + std::to_string(a.count) + " exceeds the supported " + std::to_string(kMaxElements));
    // The data's extent is checked against its buffer before anything is allocated.
    const std::pair<const unsigned char*, std::size_t> src = a.bufferView >= 0 ? view(a, where) : std::pair<const unsigned char*, std::size_t>{nullptr, 0};
    std::vector<float> out(a.count * static_cast<std::size_t>(components), 0.0f);
    if (a.bufferView >= 0) {
      const auto [data, stride] = src;
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < components; ++c)
          out[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
              component(data + i * stride, a.componentType, c, a.normalized, where);
    }
    if (a.sparse.isSparse) {
      const std::vector<std::uint32_t> idx = sparse_indices(a, where);
      const tinygltf::BufferView& bv = buffer_view(a.sparse.values.bufferView, where + ".sparse.values");
      const std::size_t csize = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
      const std::size_t esize = csize * static_cast<std::size_t>(components);
      const unsigned char* base = buffer_bytes(bv, offset_of(a.sparse.values.byteOffset, where + ".sparse.values"), esize * idx.size(), where + ".sparse.values");
      for (std::size_t k = 0; k < idx.size(); ++k) {
        if (idx[k] >= a.count) fail(where + ".sparse.indices", "index " + std::to_string(idx[k]) + " past the accessor's count");
        for (int c = 0; c < components; ++c)
          out[idx[k] * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
              component(base + k * esize, a.componentType, c, a.normalized, where);
      }
    }
    for (float v : out) {
      if (!std::isfinite(v)) fail(where, "contains a non-finite value");
    }
    return out;
  }

  std::vector<std::uint32_t> indices(int index) const {
    const tinygltf::Accessor& a = accessor(index);
    const std::string where = "accessors[" + std::to_string(index) + "]";
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(where, "expected SCALAR indices");
    if (a.count > kMaxElements) fail(where, "count " + std::to_string(a.count) + " exceeds the supported " + std::to_string(kMaxElements));
    const std::pair<const unsigned char*, std::size_t> src = a.bufferView >= 0 ? view(a, where) : std::pair<const unsigned char*, std::size_t>{nullptr, 0};
    std::vector<std::uint32_t> out(a.count, 0);
    if (a.bufferView >= 0) {
      const auto [data, stride] = src;
      for (std::size_t i = 0; i < a.count; ++i) out[i] = uint_component(data + i * stride, a.componentType, where);
    }
    if (a.sparse.isSparse) {
      const std::vector<std::uint32_t> idx = sparse_indices(a, where);
      const tinygltf::BufferView& bv = buffer_view(a.sparse.values.bufferView, where + ".sparse.values");
      const std::size_t csize = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
      const unsigned char* base = buffer_bytes(bv, offset_of(a.sparse.values.byteOffset, where + ".sparse.values"), csize * idx.size(), where + ".sparse.values");
      for (std::size_t k = 0; k < idx.size(); ++k) {
        if (idx[k] >= a.count) fail(where + ".sparse.indices", "index past the accessor's count");
        out[idx[k]] = uint_component(base + k * csize, a.componentType, where);
      }
    }
    return out;
  }

  std::size_t count(int index) const { return accessor(index).count; }
  int components(int index) const { return tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor(index).type)); }

 private:
  const tinygltf::Accessor& accessor(int index) const {
    if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size()) {
      fail("accessors[" + std::to_string(index) + "]", "no such accessor");
    }
    return m_.accessors[static_cast<std::size_t>(index)];
  }
  const tinygltf::BufferView& buffer_view(int index, const std::string& where) const {
    if (index < 0 || static_cast<std::size_t>(index) >= m_.bufferViews.size()) fail(where, "refers to a missing bufferView");
    return m_.bufferViews[static_cast<std::size_t>(index)];
  }
  // Pointer to `length` bytes at `offset` inside a buffer view, range-checked.
  const unsigned char* buffer_bytes(const tinygltf::BufferView& bv, std::size_t offset, std::size_t length,
                                    const std::string& where) const {
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_.buffers.size()) fail(where, "refers to a missing buffer");
    const tinygltf::Buffer& b = m_.buffers[static_cast<std::size_t>(bv.buffer)];
    // Each comparison is written so that it cannot wrap around (offsets near 2^64 are data).
    if (bv.byteOffset > b.data.size() || bv.byteLength > b.data.size() - bv.byteOffset) {
      fail(where, "its bufferView runs past the end of buffers[" + std::to_string(bv.buffer) + "]");
    }
    if (offset > bv.byteLength || length > bv.byteLength - offset) fail(where, "runs past the end of its bufferView");
    return b.data.data() + bv.byteOffset + offset;
  }
  // A byte offset that the file gives as a signed integer (sparse accessors): negative is an error.
  std::size_t offset_of(int byte_offset, const std::string& where) const {
    if (byte_offset < 0) fail(where + ".byteOffset", "must not be negative, got " + std::to_string(byte_offset));
    return static_cast<std::size_t>(byte_offset);
  }
  std::pair<const unsigned char*, std::size_t> view(const tinygltf::Accessor& a, const std::string& where) const {
    const tinygltf::BufferView& bv = buffer_view(a.bufferView, where);
    const int stride = a.ByteStride(bv);
    if (stride <= 0) fail(where, "has an invalid byte stride");
    const std::size_t esize = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType))) *
                              static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
    const std::size_t span = a.count == 0 ? 0 : (a.count - 1) * static_cast<std::size_t>(stride) + esize;
    return {buffer_bytes(bv, a.byteOffset, span, where), static_cast<std::size_t>(stride)};
  }
  std::vector<std::uint32_t> sparse_indices(const tinygltf::Accessor& a, const std::string& where) const {
    const tinygltf::BufferView& bv = buffer_view(a.sparse.indices.bufferView, where + ".sparse.indices");
    if (a.sparse.count < 1 || static_cast<std::size_t>(a.sparse.count) > a.count) {
      fail(where + ".sparse.count", "expected 1 to the accessor's count (" + std::to_string(a.count) + "), got " + std::to_string(a.sparse.count));
    }
    const auto n = static_cast<std::size_t>(a.sparse.count);
    const std::size_t csize = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.sparse.indices.componentType)));
    const unsigned char* base = buffer_bytes(bv, offset_of(a.sparse.indices.byteOffset, where + ".sparse.indices"), csize * n, where + ".sparse.indices");
    std::vector<std::uint32_t> idx(n);
    for (std::size_t k = 0; k < n; ++k) idx[k] = uint_component(base + k * csize, a.sparse.indices.componentType, where);
    return idx;
  }
  template <typename T>
  static T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
  }
  float component(const unsigned char* p, int type, int c, bool normalized, const std::string& where) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p + 4 * c);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const float v = load<std::int8_t>(p + c);
        return normalized ? std::max(v / 127.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        const float v = load<std::uint8_t>(p + c);
        return normalized ? v / 255.0f : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        const float v = load<std::int16_t>(p + 2 * c);
        return normalized ? std::max(v / 32767.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        const float v = load<std::uint16_t>(p + 2 * c);
        return normalized ? v / 65535.0f : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return static_cast<float>(load<std::uint32_t>(p + 4 * c));
      default: fail(where, "has an unsupported componentType " + std::to_string(type));
    }
  }
  std::uint32_t uint_component(const unsigned char* p, int type, const std::string& where) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<std::uint8_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<std::uint16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(p);
      default: fail(where, "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    }
  }

  const tinygltf::Model& m_;
  std::string file_;
};

// The whole file; files of 4 GiB or more are refused (tinygltf's sizes are 32-bit).
std::string read_file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open for reading");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec || size >= (std::uintmax_t{1} << 32)) throw InputError(file.string(), "", ec ? "cannot read its size" : "larger than 4 GiB");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) throw InputError(file.string(), "", "cannot read");
  return bytes;
}

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glTF
  glm::dmat4 t(1.0);
  if (n.translation.size() == 3) t = glm::translate(t, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) {
    const glm::dquat q = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    t = t * glm::mat4_cast(q);
  }
  if (n.scale.size() == 3) t = glm::scale(t, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return t;
}

// Numbers, colours and texture references inside an extension object.
double number(const tinygltf::Value& v, const char* key, double fallback) {
  return v.Has(key) && v.Get(key).IsNumber() ? v.Get(key).GetNumberAsDouble() : fallback;
}
glm::vec3 colour(const tinygltf::Value& v, const char* key, glm::vec3 fallback) {
  if (!v.Has(key) || !v.Get(key).IsArray() || v.Get(key).ArrayLen() != 3) return fallback;
  const tinygltf::Value& a = v.Get(key);
  for (int c = 0; c < 3; ++c) fallback[c] = static_cast<float>(a.Get(c).IsNumber() ? a.Get(c).GetNumberAsDouble() : fallback[c]);
  return fallback;
}
std::optional<tinygltf::TextureInfo> texture_info(const tinygltf::Value& v, const char* key) {
  if (!v.Has(key) || !v.Get(key).IsObject()) return std::nullopt;
  const tinygltf::Value& t = v.Get(key);
  tinygltf::TextureInfo info;
  info.index = t.Has("index") && t.Get("index").IsInt() ? t.Get("index").GetNumberAsInt() : -1;
  info.texCoord = t.Has("texCoord") && t.Get("texCoord").IsInt() ? t.Get("texCoord").GetNumberAsInt() : 0;
  if (t.Has("extensions") && t.Get("extensions").IsObject()) {
    const tinygltf::Value& e = t.Get("extensions");
    for (const std::string& k : e.Keys()) info.extensions[k] = e.Get(k);
  }
  return info;
}

// The PBR extensions a material carries (transmission, ior, volume, clearcoat, sheen,
// specular), factors clamped to their ranges. `tex(info, srgb)` resolves a texture reference.
template <typename TexRef>
void read_pbr_extensions(const tinygltf::ExtensionMap& ext, renderer::Material& mat, TexRef&& tex) {
  auto map = [&](const tinygltf::Value& v, const char* key, bool srgb) {
    const std::optional<tinygltf::TextureInfo> info = texture_info(v, key);
    return info ? tex(*info, srgb) : renderer::TextureRef{};
  };
  auto unit = [](double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); };
  if (const auto e = ext.find("KHR_materials_ior"); e != ext.end()) {
    const double ior = number(e->second, "ior", 1.5);
    mat.ior = ior == 0.0 ? 1e6f : static_cast<float>(std::clamp(ior, 1.0, 10.0));  // glTF: 0 means infinitely reflective
  }
  if (const auto e = ext.find("KHR_materials_transmission"); e != ext.end()) {
    mat.transmission = unit(number(e->second, "transmissionFactor", 0.0));
    mat.transmission_map = map(e->second, "transmissionTexture", false);
  }
  if (const auto e = ext.find("KHR_materials_volume"); e != ext.end()) {
    mat.thickness = static_cast<float>(std::max(number(e->second, "thicknessFactor", 0.0), 0.0));
    mat.thickness_map = map(e->second, "thicknessTexture", false);
    mat.attenuation_color = glm::clamp(colour(e->second, "attenuationColor", glm::vec3(1.0f)), 0.0f, 1.0f);
    const double d = number(e->second, "attenuationDistance", 0.0);
    mat.attenuation_distance = d > 0.0 && std::isfinite(d) ? static_cast<float>(d) : 0.0f;
  }
  if (const auto e = ext.find("KHR_materials_clearcoat"); e != ext.end()) {
    mat.clearcoat = unit(number(e->second, "clearcoatFactor", 0.0));
    mat.clearcoat_map = map(e->second, "clearcoatTexture", false);
    mat.clearcoat_roughness = unit(number(e->second, "clearcoatRoughnessFactor", 0.0));
    mat.clearcoat_roughness_map = map(e->second, "clearcoatRoughnessTexture", false);
    mat.clearcoat_normal_map = map(e->second, "clearcoatNormalTexture", false);
  }
  if (const auto e = ext.find("KHR_materials_sheen"); e != ext.end()) {
    mat.sheen_color = glm::clamp(colour(e->second, "sheenColorFactor", glm::vec3(0.0f)), 0.0f, 1.0f);
    mat.sheen_color_map = map(e->second, "sheenColorTexture", true);
    mat.sheen_roughness = unit(number(e->second, "sheenRoughnessFactor", 0.0));
    mat.sheen_roughness_map = map(e->second, "sheenRoughnessTexture", false);
  }
  if (const auto e = ext.find("KHR_materials_specular"); e != ext.end()) {
    mat.specular = unit(number(e->second, "specularFactor", 1.0));
    mat.specular_map = map(e->second, "specularTexture", false);
    mat.specular_color = glm::clamp(colour(e->second, "specularColorFactor", glm::vec3(1.0f)), 0.0f, 10.0f);
    mat.specular_color_map = map(e->second, "specularColorTexture", true);
  }
}

// COLOR_0 as linear RGBA (VEC3: alpha 1; float or normalised unsigned byte / short, which
// floats() maps to [0, 1]).
std::vector<glm::vec4> read_colors(const Reader& r, int index, std::size_t nv, const std::string& pwhere, const std::string& file) {
  const std::string where = pwhere + ".attributes.COLOR_0";
  const int n = r.components(index);
  if (n != 3 && n != 4) throw InputError(file, where, "expected VEC3 or VEC4 colours");
  if (r.count(index) != nv) throw InputError(file, where, "count differs from POSITION's");
  const std::vector<float> c = r.floats(index, n);
  std::vector<glm::vec4> out(nv);
  for (std::size_t k = 0; k < nv; ++k) {
    const float* v = c.data() + k * static_cast<std::size_t>(n);
    out[k] = glm::clamp(glm::vec4(v[0], v[1], v[2], n == 4 ? v[3] : 1.0f), 0.0f, 1.0f);
  }
  return out;
}

// A skin's joints and inverse bind matrices (identity where the file gives none), checked.
struct SkinSpec {
  std::vector<int> joints;
  std::vector<glm::dmat4> inverse_bind;
};
SkinSpec read_skin(const Reader& r, const tinygltf::Model& model, int index, const std::string& file) {
  const std::string where = "skins[" + std::to_string(index) + "]";
  if (index < 0 || static_cast<std::size_t>(index) >= model.skins.size()) throw InputError(file, where, "no such skin");
  const tinygltf::Skin& skin = model.skins[static_cast<std::size_t>(index)];
  if (skin.joints.empty() || skin.joints.size() > 65535) throw InputError(file, where + ".joints", "expected 1 to 65535 joints");
  SkinSpec s;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const int n = skin.joints[j];
    if (n < 0 || static_cast<std::size_t>(n) >= model.nodes.size()) throw InputError(file, where + ".joints[" + std::to_string(j) + "]", "no such node");
    s.joints.push_back(n);
  }
  if (skin.skeleton >= 0 && static_cast<std::size_t>(skin.skeleton) >= model.nodes.size()) throw InputError(file, where + ".skeleton", "no such node");
  s.inverse_bind.assign(s.joints.size(), glm::dmat4(1.0));
  if (skin.inverseBindMatrices >= 0) {
    const std::vector<float> m = r.floats(skin.inverseBindMatrices, 16);
    if (m.size() < 16 * s.joints.size()) {
      throw InputError(file, where + ".inverseBindMatrices", "has " + std::to_string(m.size() / 16) + " matrices for " + std::to_string(s.joints.size()) + " joints");
    }
    for (std::size_t j = 0; j < s.joints.size(); ++j) s.inverse_bind[j] = glm::dmat4(glm::make_mat4(m.data() + 16 * j));  // column-major
  }
  return s;
}

// The joint influences of a skinned primitive: every JOINTS_n / WEIGHTS_n pair (n = 0, 1, ...).
animation::SkinWeights read_influences(const Reader& r, const tinygltf::Primitive& prim, std::size_t nv, std::size_t joint_count,
                                       const std::string& pwhere, const std::string& file) {
  std::vector<std::vector<std::uint32_t>> joints;
  std::vector<std::vector<float>> weights;
  for (int set = 0;; ++set) {
    const auto j_it = prim.attributes.find("JOINTS_" + std::to_string(set));
    const auto w_it = prim.attributes.find("WEIGHTS_" + std::to_string(set));
    if (j_it == prim.attributes.end() && w_it == prim.attributes.end()) break;
    const std::string jwhere = pwhere + ".attributes.JOINTS_" + std::to_string(set);
    if (j_it == prim.attributes.end() || w_it == prim.attributes.end()) throw InputError(file, jwhere, "JOINTS_n and WEIGHTS_n come in pairs");
    if (r.count(j_it->second) != nv || r.count(w_it->second) != nv) throw InputError(file, jwhere, "count differs from POSITION's");
    const std::vector<float> jf = r.floats(j_it->second, 4);
    std::vector<std::uint32_t> ji(jf.size());
    for (std::size_t k = 0; k < jf.size(); ++k) {
      if (!(jf[k] >= 0.0f) || jf[k] != std::floor(jf[k]) || jf[k] >= static_cast<float>(joint_count)) {
        char value[32];
        std::snprintf(value, sizeof value, "%g", static_cast<double>(jf[k]));
        throw InputError(file, jwhere, std::string("joint ") + value + " is not one of the skin's " + std::to_string(joint_count) + " joints");
      }
      ji[k] = static_cast<std::uint32_t>(jf[k]);
    }
    joints.push_back(std::move(ji));
    weights.push_back(r.floats(w_it->second, 4));
  }
  if (joints.empty()) throw InputError(file, pwhere + ".attributes", "a skinned mesh needs JOINTS_0 and WEIGHTS_0");
  return animation::SkinWeights::from_sets(nv, joints, weights);
}

// A POINTS / LINES / LINE_LOOP / LINE_STRIP primitive as a renderer mesh of points or
// segments, baked in world space by `world`.
renderer::Mesh strand_mesh(const Reader& r, const tinygltf::Primitive& prim, int mode, const glm::dmat4& world, const std::string& pwhere,
                           const std::string& file) {
  renderer::Mesh m;
  m.kind = mode == TINYGLTF_MODE_POINTS ? renderer::Mesh::Kind::kPoints : renderer::Mesh::Kind::kLines;
  const auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) throw InputError(file, pwhere + ".attributes", "missing POSITION");
  const std::vector<float> pos = r.floats(pos_it->second, 3);
  const std::size_t nv = pos.size() / 3;
  std::vector<std::uint32_t> idx;
  if (prim.indices >= 0) {
    idx = r.indices(prim.indices);
    for (std::uint32_t v : idx)
      if (v >= nv) throw InputError(file, "accessors[" + std::to_string(prim.indices) + "]", "index " + std::to_string(v) + " past the vertex count " + std::to_string(nv));
  } else {
    idx.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) idx[k] = static_cast<std::uint32_t>(k);
  }
  std::vector<glm::vec4> colors;
  if (const auto c_it = prim.attributes.find("COLOR_0"); c_it != prim.attributes.end()) colors = read_colors(r, c_it->second, nv, pwhere, file);
  // Points: the indexed vertices, in order. Lines: pairs, a strip, or a closed loop.
  if (mode == TINYGLTF_MODE_POINTS) {
    for (std::uint32_t v : idx) {
      m.positions.push_back(glm::vec3(world * glm::dvec4(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0)));
      if (!colors.empty()) m.colors.push_back(colors[v]);
    }
  }
  if (mode != TINYGLTF_MODE_POINTS) {
    for (std::size_t k = 0; k < nv; ++k) m.positions.push_back(glm::vec3(world * glm::dvec4(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2], 1.0)));
    m.colors = std::move(colors);
    const std::size_t n = idx.size();
    if (mode == TINYGLTF_MODE_LINE) {
      for (std::size_t k = 0; k + 1 < n; k += 2) m.segments.push_back({idx[k], idx[k + 1]});
    } else {
      for (std::size_t k = 0; k + 1 < n; ++k) m.segments.push_back({idx[k], idx[k + 1]});
      if (mode == TINYGLTF_MODE_LINE_LOOP && n > 2) m.segments.push_back({idx[n - 1], idx[0]});
    }
  }
  return m;
}

// Images are decoded after parsing, all at once in parallel: tinygltf hands each image's
// encoded bytes to keep_encoded (its image loader), decode_images then runs tinygltf's own
// decoder (stb_image, 8-bit RGBA) on each. A decoder failure is kept as the image's reason.
struct EncodedImages {
  struct Entry {
    std::vector<unsigned char> bytes;
    int width = 0, height = 0;  // what the file declares, 0: any
  };
  std::vector<Entry> images;  // by image index
  std::vector<std::string> errors;
};

bool keep_encoded(tinygltf::Image*, const int index, std::string*, std::string*, int width, int height, const unsigned char* bytes,
                  int size, void* user) {
  auto& e = *static_cast<EncodedImages*>(user);
  if (index < 0 || size < 0) return false;
  if (e.images.size() <= static_cast<std::size_t>(index)) e.images.resize(static_cast<std::size_t>(index) + 1);
  e.images[static_cast<std::size_t>(index)] = {std::vector<unsigned char>(bytes, bytes + size), width, height};
  return true;
}

void decode_images(tinygltf::Model& model, EncodedImages& e) {
  const std::size_t n = std::min(e.images.size(), model.images.size());
  e.errors.assign(model.images.size(), "");
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    EncodedImages::Entry& in = e.images[i];
    if (in.bytes.empty()) return;
    std::string err, warn;
    if (!tinygltf::LoadImageData(&model.images[i], static_cast<int>(i), &err, &warn, in.width, in.height, in.bytes.data(),
                                 static_cast<int>(in.bytes.size()), nullptr)) {
      model.images[i].image.clear();
      while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
      e.errors[i] = err.empty() ? "the decoder failed" : err;
    }
    in.bytes = {};
  });
}

// A glTF model's textures, built on first use, decoded as sRGB (colour) or linear (data), and
// shared between materials. The first texture of an image takes its decoded bytes over (no
// copy); a later one of the same image (other colour space or sampler) copies them from it.
// What cannot be used is one warning in out.warnings, and the material's factor alone applies.
class TextureCache {
 public:
  TextureCache(tinygltf::Model& model, const EncodedImages& encoded, GltfScene& out)
      : model_(model), encoded_(encoded), out_(out), image_texture_(model.images.size(), -1) {
    for (std::vector<int>& s : slot_) s.assign(model.textures.size(), -2);
  }

  // The index in out.desc.textures of textures[index] in that colour space; -1: none.
  int get(int index, bool srgb) {
    if (index < 0) return -1;
    if (static_cast<std::size_t>(index) >= model_.textures.size()) {
      out_.warnings.push_back("a material refers to textures[" + std::to_string(index) + "], which does not exist; using the material's factor alone");
      return -1;
    }
    int& slot = slot_[srgb ? 1 : 0][static_cast<std::size_t>(index)];
    if (slot == -2) slot = build(index, srgb);
    return slot;
  }

  // A texture reference: image, uv set and KHR_texture_transform (uv' = T(offset) R(rotation)
  // S(scale) uv; its texCoord overrides the reference's). R turns the uvs counter-clockwise in
  // glTF's v-down uv space, u' = cos u + sin v, v' = -sin u + cos v: what the sample model
  // TextureTransformTest, Blender and Babylon.js do (the extension's GLSL listing has the
  // transpose; KhronosGroup/glTF issue 1563).
  template <typename Info>
  renderer::TextureRef ref(const Info& info, bool srgb) {
    renderer::TextureRef ref;
    ref.texture = get(info.index, srgb);
    ref.uv = info.texCoord == 1 ? 1 : 0;
    if (info.texCoord > 1) out_.warnings.push_back("a texture uses TEXCOORD_" + std::to_string(info.texCoord) + "; only sets 0 and 1 are read, using 0");
    if (const auto tt = info.extensions.find("KHR_texture_transform"); tt != info.extensions.end() && tt->second.IsObject()) {
      const tinygltf::Value& v = tt->second;
      auto num = [](const tinygltf::Value& x, double d) { return x.IsNumber() ? x.GetNumberAsDouble() : d; };
      const double rot = v.Has("rotation") ? num(v.Get("rotation"), 0.0) : 0.0;
      glm::dvec2 off(0.0), sc(1.0);
      if (v.Has("offset") && v.Get("offset").IsArray() && v.Get("offset").ArrayLen() == 2) off = {num(v.Get("offset").Get(0), 0), num(v.Get("offset").Get(1), 0)};
      if (v.Has("scale") && v.Get("scale").IsArray() && v.Get("scale").ArrayLen() == 2) sc = {num(v.Get("scale").Get(0), 1), num(v.Get("scale").Get(1), 1)};
      if (v.Has("texCoord") && v.Get("texCoord").IsInt()) ref.uv = v.Get("texCoord").GetNumberAsInt() == 1 ? 1 : 0;
      const glm::dmat3 T(1, 0, 0, 0, 1, 0, off.x, off.y, 1);
      const glm::dmat3 R(portable::cos(rot), -portable::sin(rot), 0, portable::sin(rot), portable::cos(rot), 0, 0, 0, 1);
      const glm::dmat3 S(sc.x, 0, 0, 0, sc.y, 0, 0, 0, 1);
      ref.transform = glm::mat3(T * R * S);
    }
    return ref;
  }

 private:
  int build(int index, bool srgb) {
    const tinygltf::Texture& t = model_.textures[static_cast<std::size_t>(index)];
    if (t.source < 0 || static_cast<std::size_t>(t.source) >= model_.images.size()) {
      out_.warnings.push_back("textures[" + std::to_string(index) + "]: no image source; using the material's factor alone");
      return -1;
    }
    tinygltf::Image& img = model_.images[static_cast<std::size_t>(t.source)];
    int& first = image_texture_[static_cast<std::size_t>(t.source)];
    if (first < 0 && (img.image.empty() || img.width < 1 || img.height < 1 || img.bits != 8 || img.component < 1 || img.component > 4)) {
      const std::string& why = encoded_.errors[static_cast<std::size_t>(t.source)];
      out_.warnings.push_back("images[" + std::to_string(t.source) + "] (" + (img.uri.empty() ? img.name : img.uri) + "): " +
                              (why.empty() ? "missing" : "undecodable (" + why + ")") + "; using the material's factor alone");
      return -1;
    }
    const auto [ws, wt] = wraps(t);
    const auto t0 = std::chrono::steady_clock::now();
    renderer::Texture tex;
    if (first >= 0) {
      const std::span<const std::uint8_t> held = out_.desc.textures[static_cast<std::size_t>(first)].rgba8();
      tex = renderer::Texture::from_rgba8(img.width, img.height, std::vector<std::uint8_t>(held.begin(), held.end()), srgb, ws, wt);
    } else if (img.component == 4) {
      tex = renderer::Texture::from_rgba8(img.width, img.height, std::move(img.image), srgb, ws, wt);
    } else {
      tex = renderer::Texture::from_8bit(img.width, img.height, img.component, img.image, srgb, ws, wt);
      img.image = {};
    }
    out_.desc.textures.push_back(std::move(tex));
    out_.times.textures_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int built = static_cast<int>(out_.desc.textures.size()) - 1;
    if (first < 0) first = built;
    return built;
  }

  // The texture's sampler wrap modes (s, t); repeat without a sampler.
  std::pair<renderer::Wrap, renderer::Wrap> wraps(const tinygltf::Texture& t) const {
    auto wrap = [](int mode) {
      return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? renderer::Wrap::kClamp
             : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? renderer::Wrap::kMirror
                                                             : renderer::Wrap::kRepeat;
    };
    if (t.sampler < 0 || static_cast<std::size_t>(t.sampler) >= model_.samplers.size()) return {renderer::Wrap::kRepeat, renderer::Wrap::kRepeat};
    const tinygltf::Sampler& s = model_.samplers[static_cast<std::size_t>(t.sampler)];
    return {wrap(s.wrapS), wrap(s.wrapT)};
  }

  tinygltf::Model& model_;
  const EncodedImages& encoded_;
  GltfScene& out_;
  std::vector<int> slot_[2];          // per texture and colour space (linear, sRGB): -2 not yet built
  std::vector<int> image_texture_;    // per image: the first texture built from it, -1: none yet
};

// Poses a skinned mesh (object-space bind vertices in `m`) with joint matrices `matrices`.
void pose_skinned(renderer::Mesh& m, const GltfMotion::Skin& skin, const std::vector<glm::dmat4>& matrices) {
  animation::SkinnedVertices v;
  animation::skin(*skin.influences, matrices, skin.base_positions, skin.base_normals, skin.base_tangents, v);
  m.positions = std::move(v.positions);
  if (!v.normals.empty()) m.normals = std::move(v.normals);
  if (!v.tangents.empty()) m.tangents = std::move(v.tangents);
}

}  // namespace

void append_scene(renderer::SceneDesc& desc, renderer::SceneDesc g) {
  const auto base = static_cast<std::uint32_t>(desc.materials.size());
  const auto mesh_base = static_cast<std::uint32_t>(desc.meshes.size());
  for (renderer::Instance i : g.instances) {
    i.mesh += mesh_base;
    desc.instances.push_back(i);
  }
  const auto tex_base = static_cast<int>(desc.textures.size());
  desc.textures.insert(desc.textures.end(), g.textures.begin(), g.textures.end());
  desc.lights.insert(desc.lights.end(), g.lights.begin(), g.lights.end());
  for (renderer::Material m : g.materials) {
    for (renderer::TextureRef* ref : m.maps()) {
      if (ref->texture >= 0) ref->texture += tex_base;
    }
    desc.materials.push_back(m);
  }
  for (renderer::Mesh& m : g.meshes) {
    m.material += base;
    desc.meshes.push_back(std::move(m));
  }
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

namespace {

// Reads and checks the file, parses it with tinygltf, decodes its images (in parallel) and turns
// compressed primitives and views into plain ones: after this, the model's numbers can be
// trusted. Fills out's parse and decode times and its coverage warnings.
void read_model(const std::filesystem::path& file, tinygltf::Model& model, EncodedImages& encoded, GltfScene& out) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string name = file.string();
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const std::string ext = lower_extension(file);
  if (!std::filesystem::exists(file)) throw InputError(name, "", "no such file");
  if (!is_gltf_file(file)) throw InputError(name, "", "expected a .gltf or .glb file");
  // Read once; the JSON is checked (gltf_preflight.h) before tinygltf trusts its numbers.
  const std::string file_bytes = read_file_bytes(file);
  const bool glb = ext == ".glb";
  preflight_gltf(glb ? glb_json_chunk(file_bytes, name) : std::string_view(file_bytes), name);
  // Meshopt placeholder buffers and Draco index accessors get stand-ins tinygltf accepts (gltf_compression.h).
  const std::optional<LoadPatch> patch = patch_for_tinygltf(file_bytes, glb, name);
  const std::string& bytes = patch ? patch->bytes : file_bytes;
  const std::string base_dir = file.parent_path().string();
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);  // compression extensions are re-read exactly
  loader.SetImageLoader(&keep_encoded, &encoded);
  if (bytes.size() >= (std::size_t{1} << 32)) throw InputError(name, "", "larger than 4 GiB");
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned int>(bytes.size()), base_dir)
                      : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(name, "", "cannot load glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
  for (const std::string& req : model.extensionsRequired) {
    if (!extension_implemented(req)) throw InputError(name, "extensionsRequired", "unsupported required extension " + req);
  }
  const auto t_parsed = std::chrono::steady_clock::now();
  decode_images(model, encoded);
  const auto t_decoded = std::chrono::steady_clock::now();
  out.times.parse_s = std::chrono::duration<double>(t_parsed - t_start).count();
  out.times.decode_s = std::chrono::duration<double>(t_decoded - t_parsed).count();
  out.warnings = coverage_warnings(model);
  // Draco primitives and meshopt views become plain accessors and views before anything is read.
  decompress_gltf(model, patch ? *patch : LoadPatch{}, name, out.warnings);
}

// Materials: one per glTF material, then the default (its index returned) for primitives
// without one.
std::uint32_t read_materials(const tinygltf::Model& model, TextureCache& textures, GltfScene& out) {
  for (std::size_t mi = 0; mi < model.materials.size(); ++mi) {
    const tinygltf::Material& m = model.materials[mi];
    renderer::Material mat;
    const auto& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() >= 3) mat.base_color = glm::clamp(glm::vec3(static_cast<float>(f[0]), static_cast<float>(f[1]), static_cast<float>(f[2])), 0.0f, 1.0f);
    if (f.size() == 4) mat.base_alpha = static_cast<float>(std::clamp(f[3], 0.0, 1.0));
    mat.alpha_mode = m.alphaMode == "MASK" ? renderer::Material::Alpha::kMask
                     : m.alphaMode == "BLEND" ? renderer::Material::Alpha::kBlend
                                              : renderer::Material::Alpha::kOpaque;
    mat.alpha_cutoff = static_cast<float>(m.alphaCutoff);
    mat.double_sided = m.doubleSided;
    mat.metallic = static_cast<float>(std::clamp(m.pbrMetallicRoughness.metallicFactor, 0.0, 1.0));
    mat.roughness = static_cast<float>(std::clamp(m.pbrMetallicRoughness.roughnessFactor, 0.0, 1.0));
    mat.specular = 1.0f;  // glTF's dielectric: F0 = 0.04
    mat.base_color_map = textures.ref(m.pbrMetallicRoughness.baseColorTexture, true);
    mat.metallic_roughness_map = textures.ref(m.pbrMetallicRoughness.metallicRoughnessTexture, false);
    mat.normal_map = textures.ref(m.normalTexture, false);
    mat.normal_scale = static_cast<float>(m.normalTexture.scale);
    mat.occlusion_map = textures.ref(m.occlusionTexture, false);
    mat.occlusion_strength = static_cast<float>(std::clamp(m.occlusionTexture.strength, 0.0, 1.0));
    double strength = 1.0;
    if (const auto es = m.extensions.find("KHR_materials_emissive_strength"); es != m.extensions.end() && es->second.Has("emissiveStrength")) {
      strength = std::max(es->second.Get("emissiveStrength").GetNumberAsDouble(), 0.0);
    }
    if (m.emissiveFactor.size() == 3) {
      mat.emissive = glm::vec3(static_cast<float>(m.emissiveFactor[0] * strength), static_cast<float>(m.emissiveFactor[1] * strength),
                               static_cast<float>(m.emissiveFactor[2] * strength));
    }
    mat.emissive_map = textures.ref(m.emissiveTexture, true);
    read_pbr_extensions(m.extensions, mat, [&](const auto& info, bool srgb) { return textures.ref(info, srgb); });
    out.desc.materials.push_back(mat);
  }
  const auto default_material = static_cast<std::uint32_t>(out.desc.materials.size());
  out.desc.materials.push_back(renderer::Material{.base_color = glm::vec3(1.0f), .metallic = 1.0f, .roughness = 1.0f, .specular = 1.0f, .double_sided = false});
  return default_material;
}

// The deepest node hierarchy accepted (a root is depth 0).
constexpr int kMaxNodeDepth = 1000;

// Each node's parent (-1 for a root), after checking glTF 2.0's rule that the nodes form
// disjoint strict trees: every child index names a node, no node has two parents or is listed
// twice, no node is its own ancestor, and no chain is deeper than kMaxNodeDepth. Checked before
// anything walks the graph, so every walk visits each node once: no cycle can hang it and no
// shared subtree can multiply the instances (a DAG of 40 doubled levels would be 2^40 paths).
std::vector<int> node_parents(const tinygltf::Model& model, const std::string& name) {
  const std::size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<int>& children = model.nodes[i].children;
    for (std::size_t k = 0; k < children.size(); ++k) {
      const int c = children[k];
      const std::string where = "nodes[" + std::to_string(i) + "].children[" + std::to_string(k) + "]";
      if (c < 0 || static_cast<std::size_t>(c) >= n) throw InputError(name, where, "no such node " + std::to_string(c));
      int& p = parent[static_cast<std::size_t>(c)];
      if (p >= 0) {
        throw InputError(name, where, "nodes[" + std::to_string(c) + "] is already a child of nodes[" + std::to_string(p) +
                                          "]; glTF requires the node hierarchy to be disjoint trees (one parent per node)");
      }
      p = static_cast<int>(i);
    }
  }
  // Depth by walking up to a node of known depth; a walk that meets itself is a cycle.
  std::vector<int> depth(n, -1);
  std::vector<std::size_t> chain;
  for (std::size_t i = 0; i < n; ++i) {
    chain.clear();
    std::size_t at = i;
    while (depth[at] < 0 && parent[at] >= 0 && chain.size() <= n) {
      chain.push_back(at);
      at = static_cast<std::size_t>(parent[at]);
    }
    if (chain.size() > n) throw InputError(name, "nodes[" + std::to_string(i) + "]", "is its own ancestor (a cycle in the node hierarchy)");
    int d = depth[at] >= 0 ? depth[at] : 0;
    depth[at] = d;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      depth[*it] = ++d;
      if (d > kMaxNodeDepth) {
        throw InputError(name, "nodes[" + std::to_string(*it) + "]", "node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels");
      }
    }
  }
  return parent;
}

// The root nodes of the scene options.scene names (by name or number), else of the default
// scene; every root node when the file has no scenes. A scene must list roots, each once.
std::vector<int> scene_roots(const tinygltf::Model& model, const GltfOptions& options, const std::string& name) {
  const std::vector<int> parent = node_parents(model, name);
  int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (options.scene) {
    scene_index = -1;
    for (std::size_t i = 0; i < model.scenes.size(); ++i) {
      if (model.scenes[i].name == *options.scene || std::to_string(i) == *options.scene) scene_index = static_cast<int>(i);
    }
    if (scene_index < 0) throw InputError(name, "scenes", "no scene named or numbered \"" + *options.scene + "\"");
  }
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    if (static_cast<std::size_t>(scene_index) >= model.scenes.size()) throw InputError(name, "scene", "refers to a missing scene");
    roots = model.scenes[static_cast<std::size_t>(scene_index)].nodes;
  } else {
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
      if (parent[i] < 0) roots.push_back(static_cast<int>(i));  // no scenes: every root node
    }
  }
  std::vector<char> listed(model.nodes.size(), 0);
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const int r = roots[k];
    const std::string where = "scenes[" + std::to_string(scene_index) + "].nodes[" + std::to_string(k) + "]";
    if (r < 0 || static_cast<std::size_t>(r) >= model.nodes.size()) throw InputError(name, where, "no such node " + std::to_string(r));
    const std::string node = "nodes[" + std::to_string(r) + "]";
    if (parent[static_cast<std::size_t>(r)] >= 0) {
      throw InputError(name, where, node + " is a child of nodes[" + std::to_string(parent[static_cast<std::size_t>(r)]) + "]; a scene lists root nodes only");
    }
    if (listed[static_cast<std::size_t>(r)]++) throw InputError(name, where, node + " is listed twice");
  }
  return roots;
}

// World bounds (baked meshes as they are, prototypes through each of their instances), refusing
// coordinates beyond 1e12 m; the file's lights switch the default sun off; each warning once.
void finish_scene(GltfScene& out, const std::string& name) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const renderer::Mesh& m : out.desc.meshes) {
    if (m.prototype) continue;
    for (const glm::vec3& p : m.positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  }
  for (const renderer::Instance& inst : out.desc.instances) {
    const glm::dmat4 t(inst.transform);
    for (const glm::vec3& p : out.desc.meshes[inst.mesh].positions) {
      const glm::dvec3 w(t * glm::dvec4(glm::dvec3(p), 1.0));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
  }
  // Ray tracing in float needs sane coordinates: refuse scenes beyond +-1e12 m (a corrupt or
  // absurdly scaled transform) instead of handing Embree infinities.
  constexpr double kMaxCoordinate = 1e12;
  const glm::dvec3 reach = glm::max(glm::abs(lo), glm::abs(hi));
  if (lo.x <= hi.x && !(std::max({reach.x, reach.y, reach.z}) <= kMaxCoordinate)) {
    throw InputError(name, "nodes", "the scene reaches world coordinates beyond 1e12 m (a scale or translation out of range?)");
  }
  // The file's own lights replace the default sun (the sky stays as ambient light).
  if (!out.desc.lights.empty()) out.desc.sun.irradiance = glm::vec3(0.0f);
  if (lo.x <= hi.x) {
    out.bounds_min = lo;
    out.bounds_max = hi;
  }
  // Each warning once per file, in first-seen order.
  std::set<std::string> seen;
  std::erase_if(out.warnings, [&](const std::string& w) { return !seen.insert(w).second; });
}

// Every node's rest transform, morph weights and parent (the first node listing it as a child).
void read_rest_nodes(const tinygltf::Model& model, const GltfOptions& options, GltfMotion& motion) {
  motion.root = options.transform;
  motion.nodes.resize(model.nodes.size());
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const tinygltf::Node& n = model.nodes[i];
    GltfMotion::Node& m = motion.nodes[i];
    if (n.matrix.size() == 16) {
      m.has_matrix = true;
      m.matrix = glm::make_mat4(n.matrix.data());
    }
    if (n.translation.size() == 3) m.translation = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4) m.rotation = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    if (n.scale.size() == 3) m.scale = {n.scale[0], n.scale[1], n.scale[2]};
    if (!n.weights.empty()) m.weights = n.weights;
    else if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < model.meshes.size()) m.weights = model.meshes[static_cast<std::size_t>(n.mesh)].weights;
    for (int c : n.children) {
      if (c >= 0 && static_cast<std::size_t>(c) < model.nodes.size() && motion.nodes[static_cast<std::size_t>(c)].parent < 0 && c != static_cast<int>(i)) {
        motion.nodes[static_cast<std::size_t>(c)].parent = static_cast<int>(i);
      }
    }
  }
}

// The animations options.animation selects: "all" (the default), "none", or one by name or number.
std::vector<std::size_t> selected_animations(const tinygltf::Model& model, const GltfOptions& options, const std::string& name) {
  std::vector<std::size_t> selected;
  const std::string pick = options.animation.value_or("all");
  if (pick == "all") {
    for (std::size_t a = 0; a < model.animations.size(); ++a) selected.push_back(a);
  } else if (pick != "none") {
    std::string names;
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
      const std::string aname = model.animations[a].name.empty() ? "animations[" + std::to_string(a) + "]" : model.animations[a].name;
      names += (names.empty() ? "" : ", ") + aname;
      if (model.animations[a].name == pick || std::to_string(a) == pick) selected.push_back(a);
    }
    if (selected.empty()) throw InputError(name, "animations", "no animation named or numbered \"" + pick + "\"; the file has: " + (names.empty() ? "none" : names));
  }
  return selected;
}

// Channel ci of animation a, its keys checked; nullopt for a channel without a target node or
// with a target path this version does not animate (a warning).
std::optional<GltfMotion::Channel> read_channel(const tinygltf::Model& model, const Reader& r, std::size_t a, std::size_t ci, const std::string& name,
                                                std::vector<std::string>& warnings) {
  const tinygltf::Animation& anim = model.animations[a];
  const tinygltf::AnimationChannel& ch = anim.channels[ci];
  const std::string cwhere = "animations[" + std::to_string(a) + "].channels[" + std::to_string(ci) + "]";
  if (ch.target_node < 0) return std::nullopt;  // no target node: ignored, as the specification allows
  if (static_cast<std::size_t>(ch.target_node) >= model.nodes.size()) throw InputError(name, cwhere + ".target.node", "no such node");
  if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size()) throw InputError(name, cwhere + ".sampler", "no such sampler");
  const tinygltf::AnimationSampler& sm = anim.samplers[static_cast<std::size_t>(ch.sampler)];
  const std::string swhere = "animations[" + std::to_string(a) + "].samplers[" + std::to_string(ch.sampler) + "]";
  GltfMotion::Channel c;
  c.node = ch.target_node;
  int components = 3;
  if (ch.target_path == "translation") c.path = GltfMotion::Path::kTranslation;
  else if (ch.target_path == "rotation") c.path = GltfMotion::Path::kRotation, components = 4;
  else if (ch.target_path == "scale") c.path = GltfMotion::Path::kScale;
  else if (ch.target_path == "weights") {
    c.path = GltfMotion::Path::kWeights;
    const tinygltf::Node& tn = model.nodes[static_cast<std::size_t>(ch.target_node)];
    if (tn.mesh < 0 || static_cast<std::size_t>(tn.mesh) >= model.meshes.size() || model.meshes[static_cast<std::size_t>(tn.mesh)].primitives.empty()) {
      throw InputError(name, cwhere + ".target", "animates morph weights of a node without a mesh");
    }
    components = static_cast<int>(model.meshes[static_cast<std::size_t>(tn.mesh)].primitives[0].targets.size());
    if (components < 1 || components > 64) throw InputError(name, cwhere + ".target", "expected a mesh with 1 to 64 morph targets");
  } else {
    warnings.push_back(cwhere + ": target path \"" + ch.target_path + "\" is not animated by this version");
    return std::nullopt;
  }
  const animation::KeyInterpolation interp = sm.interpolation == "STEP"          ? animation::KeyInterpolation::kStep
                                             : sm.interpolation == "CUBICSPLINE" ? animation::KeyInterpolation::kCubicSpline
                                                                                 : animation::KeyInterpolation::kLinear;
  const std::vector<float> tin = r.floats(sm.input, 1);
  if (tin.empty()) throw InputError(name, swhere + ".input", "no key times");
  for (std::size_t k = 1; k < tin.size(); ++k) {
    if (!(tin[k] > tin[k - 1])) throw InputError(name, swhere + ".input", "key times must increase strictly (key " + std::to_string(k) + ")");
  }
  const std::vector<float> vout = r.floats(sm.output, c.path == GltfMotion::Path::kWeights ? 1 : components);
  const std::size_t per_key = static_cast<std::size_t>(components) * (interp == animation::KeyInterpolation::kCubicSpline ? 3 : 1);
  if (vout.size() != tin.size() * per_key) {
    throw InputError(name, swhere + ".output", "expected " + std::to_string(tin.size() * per_key) + " values for " + std::to_string(tin.size()) + " keys, got " + std::to_string(vout.size()));
  }
  c.curve = animation::KeyframeCurve(interp, std::vector<double>(tin.begin(), tin.end()), std::vector<double>(vout.begin(), vout.end()),
                                     components, c.path == GltfMotion::Path::kRotation);
  return c;
}

// The selected animations' channels into out.motion (names, time span), marking the nodes they
// move and morph.
void read_animations(const tinygltf::Model& model, const Reader& r, const GltfOptions& options, const std::string& name, GltfScene& out,
                     std::vector<char>& moves, std::vector<char>& morphs) {
  GltfMotion& motion = out.motion;
  bool any = false;
  for (std::size_t a : selected_animations(model, options, name)) {
    const tinygltf::Animation& anim = model.animations[a];
    motion.animations.push_back(anim.name.empty() ? "animations[" + std::to_string(a) + "]" : anim.name);
    for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
      std::optional<GltfMotion::Channel> c = read_channel(model, r, a, ci, name, out.warnings);
      if (!c) continue;
      motion.start = any ? std::min(motion.start, c->curve.start()) : c->curve.start();
      motion.end = any ? std::max(motion.end, c->curve.end()) : c->curve.end();
      any = true;
      (c->path == GltfMotion::Path::kWeights ? morphs : moves)[static_cast<std::size_t>(c->node)] = 1;
      motion.channels.push_back(std::move(*c));
    }
  }
}

// A node moves when it or an ancestor is animated (moves[j]).
std::vector<char> moving_nodes(const tinygltf::Model& model, const GltfMotion& motion, const std::vector<char>& moves) {
  std::vector<char> dynamic(model.nodes.size(), 0);
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    std::size_t guard = 0;
    for (int j = static_cast<int>(i); j >= 0 && guard++ <= model.nodes.size(); j = motion.nodes[static_cast<std::size_t>(j)].parent) {
      if (moves[static_cast<std::size_t>(j)]) {
        dynamic[i] = 1;
        break;
      }
    }
  }
  return dynamic;
}

// How many nodes of the scene (below `roots`) use each mesh unmorphed and unskinned (node_parents
// has refused bad references, cycles and too-deep hierarchies; they are skipped here regardless).
std::vector<int> mesh_use_counts(const tinygltf::Model& model, const std::vector<int>& roots) {
  std::vector<int> use_count(model.meshes.size(), 0);
  std::vector<std::pair<int, int>> todo;  // (node, depth)
  for (int root : roots) todo.push_back({root, 0});
  while (!todo.empty()) {
    const auto [ni, depth] = todo.back();
    todo.pop_back();
    if (ni < 0 || static_cast<std::size_t>(ni) >= model.nodes.size() || depth > 1000) continue;  // reported below
    const tinygltf::Node& n = model.nodes[static_cast<std::size_t>(ni)];
    if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < use_count.size() && n.weights.empty() && n.skin < 0) ++use_count[static_cast<std::size_t>(n.mesh)];
    for (int c : n.children) todo.push_back({c, depth + 1});
  }
  return use_count;
}

// The node's camera, if any, at the node's world transform (a moving node's camera is followed
// per frame through out.motion).
void add_camera(const tinygltf::Model& model, const tinygltf::Node& node, int ni, const glm::dmat4& world, bool node_dynamic, GltfScene& out) {
  if (node.camera >= 0 && static_cast<std::size_t>(node.camera) < model.cameras.size()) {
    const tinygltf::Camera& cam = model.cameras[static_cast<std::size_t>(node.camera)];
    GltfCamera c;
    c.name = !node.name.empty() ? node.name : !cam.name.empty() ? cam.name : "nodes[" + std::to_string(ni) + "]";
    c.position = glm::dvec3(world[3]);
    const glm::dmat3 rot(glm::normalize(glm::dvec3(world[0])), glm::normalize(glm::dvec3(world[1])), glm::normalize(glm::dvec3(world[2])));
    c.orientation = glm::normalize(glm::quat_cast(rot));
    c.perspective = cam.type != "orthographic";
    c.yfov_rad = cam.perspective.yfov > 0 ? cam.perspective.yfov : 0.8;
    c.ymag = cam.orthographic.ymag > 0 ? cam.orthographic.ymag : 1.0;
    if (node_dynamic) out.motion.cameras.push_back({static_cast<std::uint32_t>(out.cameras.size()), ni});
    out.cameras.push_back(c);
  }
}

// The node's KHR_lights_punctual light, if any, at the node's world transform.
void add_light(const tinygltf::Model& model, const tinygltf::Node& node, int ni, const glm::dmat4& world, bool node_dynamic, const std::string& name,
               GltfScene& out) {
  if (const auto le = node.extensions.find("KHR_lights_punctual"); le != node.extensions.end() && le->second.Has("light")) {
    const int li = le->second.Get("light").GetNumberAsInt();
    if (li < 0 || static_cast<std::size_t>(li) >= model.lights.size()) {
      throw InputError(name, "nodes[" + std::to_string(ni) + "].extensions.KHR_lights_punctual.light", "refers to a missing light");
    }
    const tinygltf::Light& src = model.lights[static_cast<std::size_t>(li)];
    renderer::Light l;
    l.type = src.type == "directional" ? renderer::Light::Type::kDirectional
             : src.type == "spot"      ? renderer::Light::Type::kSpot
                                       : renderer::Light::Type::kPoint;
    glm::vec3 colour(1.0f);
    if (src.color.size() == 3) colour = glm::vec3(static_cast<float>(src.color[0]), static_cast<float>(src.color[1]), static_cast<float>(src.color[2]));
    l.intensity = colour * static_cast<float>(std::max(src.intensity, 0.0));
    l.range = static_cast<float>(std::max(src.range, 0.0));
    l.position = glm::vec3(world[3]);
    l.direction = glm::vec3(glm::normalize(glm::dvec3(world * glm::dvec4(0.0, 0.0, -1.0, 0.0))));
    l.inner_cone = static_cast<float>(src.spot.innerConeAngle);
    l.outer_cone = static_cast<float>(src.spot.outerConeAngle);
    if (node_dynamic) out.motion.lights.push_back({static_cast<std::uint32_t>(out.desc.lights.size()), ni});
    out.desc.lights.push_back(l);
  }
}

// What add_strands needs besides the node.
struct StrandContext {
  std::uint32_t default_material = 0;
  bool node_dynamic = false;
  const GltfOptions& options;
};

// The points and lines primitives of the node's mesh (in range), baked in world space at rest.
void add_strands(const Reader& r, const tinygltf::Model& model, const tinygltf::Node& node, int ni, const glm::dmat4& world, const StrandContext& at,
                 const std::string& name, GltfScene& out) {
  const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const int mode = mesh.primitives[pi].mode;
    if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_LINE_STRIP) continue;
    const std::string pwhere = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(pi) + "]";
    if (mesh.primitives[pi].extensions.count("KHR_draco_mesh_compression")) {
      out.warnings.push_back(pwhere + ": Draco-compressed points and lines are not decoded; skipped");
      continue;
    }
    renderer::Mesh m = strand_mesh(r, mesh.primitives[pi], mode, world, pwhere, name);
    m.name = (mesh.name.empty() ? "mesh" + std::to_string(node.mesh) : mesh.name) + "/" + std::to_string(pi);
    m.node = node.name.empty() ? "nodes[" + std::to_string(ni) + "]" : node.name;
    m.width_px = m.kind == renderer::Mesh::Kind::kPoints ? at.options.point_size_px : at.options.line_width_px;
    const int mat = mesh.primitives[pi].material;
    m.material = mat >= 0 && static_cast<std::size_t>(mat) < model.materials.size() ? static_cast<std::uint32_t>(mat) : at.default_material;
    if (at.node_dynamic || node.skin >= 0) {
      out.warnings.push_back(pwhere + ": points and lines are drawn at the node's rest pose (animation and skins apply to triangles)");
    }
    if (!m.positions.empty()) out.desc.meshes.push_back(std::move(m));
  }
}

// A triangle primitive's vertex attributes as the accessors give them (counts checked against
// POSITION's): positions and normals (3 floats each), tangents (4), two uv sets (2), COLOR_0.
struct VertexData {
  std::vector<float> pos, nrm, tan, uv[2];
  std::vector<glm::vec4> colors;
};

VertexData read_vertices(const Reader& r, const tinygltf::Primitive& prim, const std::string& pwhere, const std::string& name) {
  const auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) throw InputError(name, pwhere + ".attributes", "missing POSITION");
  VertexData v;
  v.pos = r.floats(pos_it->second, 3);
  std::vector<float>& pos = v.pos;
  const std::size_t nv = pos.size() / 3;
  if (const auto n_it = prim.attributes.find("NORMAL"); n_it != prim.attributes.end()) {
    if (r.count(n_it->second) != nv) throw InputError(name, pwhere + ".attributes.NORMAL", "count differs from POSITION's");
    v.nrm = r.floats(n_it->second, 3);
  }
  if (const auto t_it = prim.attributes.find("TANGENT"); t_it != prim.attributes.end()) {
    if (r.count(t_it->second) != nv) throw InputError(name, pwhere + ".attributes.TANGENT", "count differs from POSITION's");
    v.tan = r.floats(t_it->second, 4);
  }
  for (int set = 0; set < 2; ++set) {
    const auto t_it = prim.attributes.find("TEXCOORD_" + std::to_string(set));
    if (t_it == prim.attributes.end()) continue;
    if (r.count(t_it->second) != nv) throw InputError(name, pwhere + ".attributes.TEXCOORD_" + std::to_string(set), "count differs from POSITION's");
    v.uv[set] = r.floats(t_it->second, 2);
  }
  if (const auto c_it = prim.attributes.find("COLOR_0"); c_it != prim.attributes.end()) v.colors = read_colors(r, c_it->second, nv, pwhere, name);
  return v;
}

// The primitive's morph targets with its base (before default weights): prototypes in object
// space (xf the identity), baked meshes in world space through xf.
GltfMotion::Morph read_morph(const Reader& r, const tinygltf::Primitive& prim, const std::vector<float>& pos, const std::vector<float>& nrm,
                             const glm::dmat4& xf, const std::string& pwhere, const std::string& name) {
  GltfMotion::Morph morph;
  const std::size_t nv = pos.size() / 3;
  const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(xf));
// Prototypes: object space, the accessor values as they are; baked meshes: world space.
const glm::dmat3 lin(xf);
morph.base_positions.resize(nv);
for (std::size_t k = 0; k < nv; ++k) morph.base_positions[k] = glm::vec3(xf * glm::dvec4(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2], 1.0));
if (!nrm.empty()) {
  morph.base_normals.resize(nv);
  for (std::size_t k = 0; k < nv; ++k) morph.base_normals[k] = glm::vec3(normal_matrix * glm::dvec3(nrm[3 * k], nrm[3 * k + 1], nrm[3 * k + 2]));
}
morph.position_deltas.resize(prim.targets.size());
morph.normal_deltas.resize(prim.targets.size());
for (std::size_t ti = 0; ti < prim.targets.size(); ++ti) {
  for (const char* attr : {"POSITION", "NORMAL"}) {
    const auto t_it = prim.targets[ti].find(attr);
    if (t_it == prim.targets[ti].end()) continue;
    const std::vector<float> d = r.floats(t_it->second, 3);
    if (d.size() != 3 * nv) throw InputError(name, pwhere + ".targets[" + std::to_string(ti) + "]." + attr, "count differs from the base's");
    const bool is_pos = std::string(attr) == "POSITION";
    std::vector<glm::vec3>& dst = is_pos ? morph.position_deltas[ti] : morph.normal_deltas[ti];
    dst.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) dst[k] = glm::vec3((is_pos ? lin : normal_matrix) * glm::dvec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]));
  }
}
  return morph;
}

// The morph targets' default weights baked into positions and normals.
void apply_weights(const Reader& r, const tinygltf::Primitive& prim, const std::vector<double>& weights, std::vector<float>& pos,
                   std::vector<float>& nrm, const std::string& pwhere, const std::string& name) {
  for (std::size_t ti = 0; ti < prim.targets.size() && ti < weights.size(); ++ti) {
    const double w = weights[ti];
    if (w == 0.0) continue;
    for (const char* attr : {"POSITION", "NORMAL"}) {
      const auto t_it = prim.targets[ti].find(attr);
      if (t_it == prim.targets[ti].end()) continue;
      std::vector<float>& dst = std::string(attr) == "POSITION" ? pos : nrm;
      if (dst.empty()) continue;
      const std::vector<float> d = r.floats(t_it->second, 3);
      if (d.size() != dst.size()) throw InputError(name, pwhere + ".targets[" + std::to_string(ti) + "]." + attr, "count differs from the base's");
      for (std::size_t k = 0; k < d.size(); ++k) dst[k] += static_cast<float>(w) * d[k];
    }
  }
}

// The primitive's vertex indices (0, 1, ... without an index accessor), each checked against nv.
std::vector<std::uint32_t> primitive_indices(const Reader& r, const tinygltf::Primitive& prim, std::size_t nv, const std::string& name) {
  std::vector<std::uint32_t> idx;
  if (prim.indices >= 0) {
    idx = r.indices(prim.indices);
  } else {
    idx.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) idx[k] = static_cast<std::uint32_t>(k);
  }
  for (std::uint32_t v : idx) {
    if (v >= nv) throw InputError(name, "accessors[" + std::to_string(prim.indices) + "]", "index " + std::to_string(v) + " past the vertex count " + std::to_string(nv));
  }
  return idx;
}

// Triangles of a TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN index list (every other strip
// triangle turned back), wound the other way when the transform mirrors (flip).
void add_triangles(renderer::Mesh& m, int mode, const std::vector<std::uint32_t>& idx, bool flip) {
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.triangles.push_back(flip ? glm::uvec3(a, c, b) : glm::uvec3(a, b, c));
  };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (std::size_t k = 0; k + 2 < idx.size(); k += 3) tri(idx[k], idx[k + 1], idx[k + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t k = 0; k + 2 < idx.size(); ++k) {
      if (k % 2 == 0) tri(idx[k], idx[k + 1], idx[k + 2]);
      else tri(idx[k + 1], idx[k], idx[k + 2]);
    }
  } else {
    for (std::size_t k = 1; k + 1 < idx.size(); ++k) tri(idx[0], idx[k], idx[k + 1]);
  }
}

// Positions, colours, uvs, unit normals and tangents of v into m, through xf (normals by its
// inverse transpose; a mirroring transform, flip, turns the tangents' handedness).
void bake_vertices(VertexData& v, const glm::dmat4& xf, bool flip, renderer::Mesh& m) {
  const std::size_t nv = v.pos.size() / 3;
  const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(xf));
  m.positions.resize(nv);
  for (std::size_t k = 0; k < nv; ++k) {
    const glm::dvec4 p = xf * glm::dvec4(v.pos[3 * k], v.pos[3 * k + 1], v.pos[3 * k + 2], 1.0);
    m.positions[k] = glm::vec3(p);
  }
  m.colors = std::move(v.colors);
  for (int set = 0; set < 2; ++set) {
    if (v.uv[set].empty()) continue;
    std::vector<glm::vec2>& dst = set == 0 ? m.uv0 : m.uv1;
    dst.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) dst[k] = glm::vec2(v.uv[set][2 * k], v.uv[set][2 * k + 1]);
  }
  if (!v.nrm.empty()) {
    m.normals.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) {
      const glm::dvec3 n = normal_matrix * glm::dvec3(v.nrm[3 * k], v.nrm[3 * k + 1], v.nrm[3 * k + 2]);
      const double l = glm::length(n);
      m.normals[k] = l > 0.0 ? glm::vec3(n / l) : glm::vec3(0.0f);
    }
  }
  if (!v.tan.empty() && !v.nrm.empty()) {
    // Tangents are directions on the surface: the linear part of the transform; a mirroring
    // transform flips the handedness (as it flips the winding).
    m.tangents.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) {
      const glm::dvec3 t = glm::dmat3(xf) * glm::dvec3(v.tan[4 * k], v.tan[4 * k + 1], v.tan[4 * k + 2]);
      const double l = glm::length(t);
      const float w = (v.tan[4 * k + 3] < 0.0f ? -1.0f : 1.0f) * (flip ? -1.0f : 1.0f);
      m.tangents[k] = glm::vec4(l > 0.0 ? glm::vec3(t / l) : glm::vec3(1.0f, 0.0f, 0.0f), w);
    }
  }
}

// What every triangle primitive of one node shares.
struct NodeMeshContext {
  const Reader& r;
  const tinygltf::Model& model;
  const std::string& name;
  const tinygltf::Node& node;
  int ni;                              // the node's index
  const std::vector<double>& weights;  // default morph weights (node's, else mesh's)
  glm::dmat4 world, xf;                // the node's world transform; what vertices are baked with
  bool flip, instanced, node_moves, node_morphs;
  const SkinSpec* skin;                // skinned: the node's skin (else null)
  bool skin_animated;
  const std::vector<glm::dmat4>& rest_world;
  std::uint32_t default_material;
};

// A moving or morphing node's newest instance follows the node per frame.
void bind_instance(GltfScene& out, bool follows, int ni) {
  if (follows) out.motion.instances.push_back({static_cast<std::uint32_t>(out.desc.instances.size() - 1), ni});
}

// Primitive pi of the node's mesh, if it is triangles: its mesh (baked, skinned or a
// prototype with its instance), morphs and skin into out; a prototype also into `prototypes`
// (the mesh's, for later nodes that instance it) unless the node morphs.
void add_triangle_primitive(const NodeMeshContext& c, std::size_t pi, GltfScene& out, std::vector<std::uint32_t>& prototypes) {
  const Reader& r = c.r;
  const tinygltf::Model& model = c.model;
  const std::string& name = c.name;
  const tinygltf::Node& node = c.node;
  const int ni = c.ni;
  const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
  const std::string nwhere = "nodes[" + std::to_string(ni) + "]";
  const std::vector<double>& weights = c.weights;
  const glm::dmat4& world = c.world;
  const glm::dmat4& xf = c.xf;
  const bool flip = c.flip, instanced = c.instanced, node_morphs = c.node_morphs, skinned = c.skin != nullptr;
  const SkinSpec* skin_spec = c.skin;
  const bool skin_animated = c.skin_animated;
  const std::vector<glm::dmat4>& rest_world = c.rest_world;
  const std::uint32_t default_material = c.default_material;
  const tinygltf::Primitive& prim = mesh.primitives[pi];
  const std::string pwhere = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(pi) + "]";
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_LINE_STRIP) ++out.skipped_primitives;  // points and lines: above
    return;
  }
  VertexData vd = read_vertices(r, prim, pwhere, name);
  std::vector<float>& pos = vd.pos;
  std::vector<float>& nrm = vd.nrm;
  const std::size_t nv = pos.size() / 3;
  // Morph targets: the default weights are baked into the rest state; animated nodes also
  // keep base and deltas (evaluated per frame).
  GltfMotion::Morph morph;
  const bool keep_morph = node_morphs || (!instanced && !skinned && !prim.targets.empty());
  if (keep_morph) {
    morph = read_morph(r, prim, pos, nrm, xf, pwhere, name);
    morph.node = ni;
    morph.animated = node_morphs;
  }
  apply_weights(r, prim, weights, pos, nrm, pwhere, name);
  const std::vector<std::uint32_t> idx = primitive_indices(r, prim, nv, name);
  renderer::Mesh m;
  m.name = (mesh.name.empty() ? "mesh" + std::to_string(node.mesh) : mesh.name) + "/" + std::to_string(pi);
  m.node = node.name.empty() ? nwhere : node.name;
  m.material = prim.material >= 0 && static_cast<std::size_t>(prim.material) < model.materials.size()
                   ? static_cast<std::uint32_t>(prim.material)
                   : default_material;
  bake_vertices(vd, xf, flip, m);
  add_triangles(m, mode, idx, flip);
  // Normal maps without TANGENT: per-vertex tangents from the normal map's uvs (mesh_ops.h).
  const renderer::TextureRef& nmap = out.desc.materials[m.material].normal_map;
  if (m.tangents.empty() && nmap.texture >= 0) renderer::generate_tangents(m, nmap);
  m.prototype = instanced;
  if (skinned) {
    GltfMotion::Skin skin;
    skin.mesh = static_cast<std::uint32_t>(out.desc.meshes.size());
    skin.node = ni;
    skin.joints = skin_spec->joints;
    skin.inverse_bind = skin_spec->inverse_bind;
    skin.influences = std::make_shared<const animation::SkinWeights>(read_influences(r, prim, nv, skin.joints.size(), pwhere, name));
    skin.base_positions = m.positions;
    skin.base_normals = m.normals;
    skin.base_tangents = m.tangents;
    if (keep_morph) {  // animated weights: morph (from the base without default weights), then skin
      skin.base_positions = std::move(morph.base_positions);
      if (!morph.base_normals.empty()) skin.base_normals = std::move(morph.base_normals);
      skin.position_deltas = std::move(morph.position_deltas);
      skin.normal_deltas = std::move(morph.normal_deltas);
    }
    skin.animated = skin_animated;
    pose_skinned(m, skin, skin.matrices(rest_world));
    out.motion.skins.push_back(std::move(skin));
  } else if (keep_morph) {
    morph.mesh = static_cast<std::uint32_t>(out.desc.meshes.size());
    out.motion.morphs.push_back(std::move(morph));
  }
  if (instanced) {
    if (!node_morphs) prototypes.push_back(static_cast<std::uint32_t>(out.desc.meshes.size()));
    out.desc.instances.push_back({static_cast<std::uint32_t>(out.desc.meshes.size()), glm::mat4(world)});
    bind_instance(out, c.node_moves || node_morphs, ni);
  }
  out.desc.meshes.push_back(std::move(m));
}

}  // namespace

GltfScene load_gltf(const std::filesystem::path& file, const GltfOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string name = file.string();
  GltfScene out;
  tinygltf::Model model;
  EncodedImages encoded;
  read_model(file, model, encoded, out);
  const Reader r(model, name);
  const std::vector<int> roots = scene_roots(model, options, name);  // checks the node hierarchy first

  TextureCache textures(model, encoded, out);
  const auto default_material = read_materials(model, textures, out);

  // Animations: the selected ones' channels, and which nodes they move (directly or through an
  // ancestor) or morph.
  GltfMotion& motion = out.motion;
  read_rest_nodes(model, options, motion);
  std::vector<char> moves(model.nodes.size(), 0), morphs(model.nodes.size(), 0);
  read_animations(model, r, options, name, out, moves, morphs);
  const std::vector<char> dynamic = moving_nodes(model, motion, moves);

  std::vector<glm::dmat4> rest_world;  // every node at rest, computed when a skin needs it
  // Depth-first walk with an explicit stack (cycles are rejected).
  struct Item {
    int node;
    glm::dmat4 parent;
    int depth;
  };
  // How often each mesh is used by the scene's nodes (meshes used more than once are instanced).
  const std::vector<int> use_count = mesh_use_counts(model, roots);
  std::vector<std::vector<std::uint32_t>> prototypes(model.meshes.size());  // mesh -> prototype mesh indices
  std::vector<bool> prototype_built(model.meshes.size(), false);

  std::vector<Item> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, options.transform, 0});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const std::string nwhere = "nodes[" + std::to_string(item.node) + "]";
    if (item.node < 0 || static_cast<std::size_t>(item.node) >= model.nodes.size()) throw InputError(name, nwhere, "no such node");
    if (item.depth > 1000) throw InputError(name, nwhere, "node hierarchy too deep (a cycle?)");
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(item.node)];
    const glm::dmat4 world = item.parent * local_matrix(node);
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, world, item.depth + 1});

    const bool node_dynamic = dynamic[static_cast<std::size_t>(item.node)] != 0;
    add_camera(model, node, item.node, world, node_dynamic, out);
    add_light(model, node, item.node, world, node_dynamic, name, out);
    if (node.mesh < 0) continue;
    if (static_cast<std::size_t>(node.mesh) >= model.meshes.size()) throw InputError(name, nwhere + ".mesh", "refers to a missing mesh");
    const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
    // Points and lines: baked in world space for every node that draws them (at rest).
    add_strands(r, model, node, item.node, world, {default_material, node_dynamic, options}, name, out);
    const std::vector<double>& weights = !node.weights.empty() ? node.weights : mesh.weights;
    // A mesh used by several nodes becomes prototypes in object space (one per primitive),
    // placed by Embree instances; a mesh used once is baked into world space.
    // Nodes that move or morph over time are instances too (transform updates only), with a
    // prototype of their own when their weights are animated.
    const bool node_morphs = morphs[static_cast<std::size_t>(item.node)] != 0;
    // A skinned mesh is baked in world space, posed by its joints (the node's transform is
    // ignored, as glTF says): never an instance.
    const bool skinned = node.skin >= 0;
    const bool instanced = !skinned && ((use_count[static_cast<std::size_t>(node.mesh)] > 1 && node.weights.empty()) || node_dynamic || node_morphs);
    std::optional<SkinSpec> skin_spec;
    bool skin_animated = node_morphs;
    if (skinned) {
      skin_spec = read_skin(r, model, node.skin, name);
      for (int j : skin_spec->joints) skin_animated |= dynamic[static_cast<std::size_t>(j)] != 0;
      if (rest_world.empty()) rest_world = motion.rest_transforms();
    }
    if (instanced && !node_morphs && prototype_built[static_cast<std::size_t>(node.mesh)]) {
      for (std::uint32_t proto : prototypes[static_cast<std::size_t>(node.mesh)]) {
        out.desc.instances.push_back({proto, glm::mat4(world)});
        bind_instance(out, node_dynamic || node_morphs, item.node);
      }
      continue;
    }
    const glm::dmat4 xf = instanced || skinned ? glm::dmat4(1.0) : world;
    const NodeMeshContext at{r, model, name, node, item.node, weights, world, xf, glm::determinant(glm::dmat3(xf)) < 0.0, instanced, node_dynamic, node_morphs,
                             skin_spec ? &*skin_spec : nullptr, skin_animated, rest_world, default_material};
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      add_triangle_primitive(at, pi, out, prototypes[static_cast<std::size_t>(node.mesh)]);
    }
    if (instanced && !node_morphs) prototype_built[static_cast<std::size_t>(node.mesh)] = true;
  }
  finish_scene(out, name);
  out.times.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace scenes
