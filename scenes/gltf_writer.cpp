#include "scenes/gltf_writer.h"

#include "scenes/gltf_loader.h"
#include "scenes/pattern_bake.h"

#include "renderer/atomic_file.h"
#include "renderer/error.h"
#include "scenes/error.h"
#include "portable/math.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

namespace scenes {
namespace {

// glTF's PBR extensions for a material's layers (only those that differ from the defaults).
// tex(ref, srgb) returns a textureInfo object, or nothing when the reference has no texture.
template <typename Tex, typename Use>
void write_layers(const renderer::Material& src, tinygltf::Material& m, Tex&& tex, Use&& use) {
  auto number = [](double v) { return tinygltf::Value(v); };
  auto colour = [](const glm::vec3& c) {
    return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(static_cast<double>(c.r)), tinygltf::Value(static_cast<double>(c.g)),
                                                  tinygltf::Value(static_cast<double>(c.b))});
  };
  auto add = [&](const char* name, tinygltf::Value::Object o) {
    m.extensions[name] = tinygltf::Value(std::move(o));
    use(name);
  };
  auto map = [&](tinygltf::Value::Object& o, const char* key, const renderer::TextureRef& ref, bool srgb) {
    if (auto v = tex(ref, srgb)) o[key] = *v;
  };
  if (src.ior != 1.5f) add("KHR_materials_ior", {{"ior", number(src.ior > 1e5f ? 0.0 : src.ior)}});
  if (src.transmission > 0.0f) {
    tinygltf::Value::Object o{{"transmissionFactor", number(src.transmission)}};
    map(o, "transmissionTexture", src.transmission_map, false);
    add("KHR_materials_transmission", o);
  }
  if (src.thickness > 0.0f || src.attenuation_distance > 0.0f) {
    tinygltf::Value::Object o{{"thicknessFactor", number(src.thickness)}, {"attenuationColor", colour(src.attenuation_color)}};
    if (src.attenuation_distance > 0.0f) o["attenuationDistance"] = number(src.attenuation_distance);
    map(o, "thicknessTexture", src.thickness_map, false);
    add("KHR_materials_volume", o);
  }
  if (src.clearcoat > 0.0f) {
    tinygltf::Value::Object o{{"clearcoatFactor", number(src.clearcoat)}, {"clearcoatRoughnessFactor", number(src.clearcoat_roughness)}};
    map(o, "clearcoatTexture", src.clearcoat_map, false);
    map(o, "clearcoatRoughnessTexture", src.clearcoat_roughness_map, false);
    map(o, "clearcoatNormalTexture", src.clearcoat_normal_map, false);
    add("KHR_materials_clearcoat", o);
  }
  if (src.sheen_color != glm::vec3(0.0f)) {
    tinygltf::Value::Object o{{"sheenColorFactor", colour(src.sheen_color)}, {"sheenRoughnessFactor", number(src.sheen_roughness)}};
    map(o, "sheenColorTexture", src.sheen_color_map, true);
    map(o, "sheenRoughnessTexture", src.sheen_roughness_map, false);
    add("KHR_materials_sheen", o);
  }
  // glTF materials have specular 1 unless KHR_materials_specular says otherwise; the built-in
  // scenes' Lambert surfaces (specular 0) say so too.
  if (src.specular != 1.0f || src.specular_color != glm::vec3(1.0f) || src.specular_map.texture >= 0 || src.specular_color_map.texture >= 0) {
    tinygltf::Value::Object o{{"specularFactor", number(src.specular)}, {"specularColorFactor", colour(src.specular_color)}};
    map(o, "specularTexture", src.specular_map, false);
    map(o, "specularColorTexture", src.specular_color_map, true);
    add("KHR_materials_specular", o);
  }
}

// Appends raw bytes to the one buffer as a 4-byte aligned buffer view; returns its index.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& m) : m_(m) { m_.buffers.emplace_back(); }

  int view(const void* data, std::size_t bytes, int target) {
    std::vector<unsigned char>& buf = m_.buffers[0].data;
    while (buf.size() % 4 != 0) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m_.bufferViews.push_back(v);
    return static_cast<int>(m_.bufferViews.size()) - 1;
  }

  // A float accessor of `components` per element (type SCALAR, VEC2, VEC3, VEC4); min / max
  // recorded when asked (POSITION and animation inputs require them).
  int floats(const std::vector<float>& data, int components, int type, int target, bool min_max) {
    tinygltf::Accessor a;
    a.bufferView = view(data.data(), data.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = data.size() / static_cast<std::size_t>(components);
    a.type = type;
    if (min_max) {
      a.minValues.assign(static_cast<std::size_t>(components), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<std::size_t>(components), -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < data.size(); ++i) {
        const auto c = i % static_cast<std::size_t>(components);
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(data[i]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(data[i]));
      }
    }
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size()) - 1;
  }

  int indices(const std::vector<std::uint32_t>& data) {
    tinygltf::Accessor a;
    a.bufferView = view(data.data(), data.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = data.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size()) - 1;
  }

 private:
  tinygltf::Model& m_;
};

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * portable::pow(c, 1.0 / 2.4) - 0.055; }

// The texture's full-resolution texels as an 8-bit PNG file in memory.
std::vector<unsigned char> encode_png(const renderer::Texture& t, bool srgb) {
  std::vector<glm::vec4> texels;
  texels.reserve(static_cast<std::size_t>(t.width()) * static_cast<std::size_t>(t.height()));
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) texels.push_back(t.texel(x, y));
  bool opaque = true;
  for (const glm::vec4& c : texels) opaque = opaque && c.a >= 1.0f;
  const int channels = opaque ? 3 : 4;
  std::vector<std::uint8_t> bytes(texels.size() * static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < texels.size(); ++i) {
    for (int c = 0; c < channels; ++c) {
      const double v = texels[i][c];
      bytes[i * static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)] = to_byte(srgb && c < 3 ? linear_to_srgb(v) : v);
    }
  }
  std::vector<unsigned char> png;
  OIIO::Filesystem::IOVecOutput proxy(png);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw renderer::Error("glTF export: no PNG writer: " + OIIO::geterror());
  if (!out->supports("ioproxy")) throw renderer::Error("glTF export: this OpenImageIO cannot write PNG to memory");
  OIIO::ImageSpec spec(t.width(), t.height(), channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // glTF colours are not premultiplied: write them as they are
  if (!out->set_ioproxy(&proxy)) throw renderer::Error("glTF export: cannot write PNG to memory: " + out->geterror());
  if (!out->open("texture.png", spec) || !out->write_image(OIIO::TypeDesc::UINT8, bytes.data()) || !out->close()) {
    throw renderer::Error("glTF export: cannot encode a texture as PNG: " + out->geterror());
  }
  return png;
}

int gltf_wrap(renderer::Wrap w) {
  switch (w) {
    case renderer::Wrap::kClamp: return TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    case renderer::Wrap::kMirror: return TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
    case renderer::Wrap::kRepeat: break;
  }
  return TINYGLTF_TEXTURE_WRAP_REPEAT;
}

// Vertex normals for a baked mesh: the given ones, with zero / non-finite entries replaced by
// the area-weighted normal of the triangles around the vertex (+z if those are degenerate too).
std::vector<glm::vec3> clean_normals(const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& positions,
                                     const std::vector<glm::uvec3>& triangles) {
  std::vector<glm::vec3> out(normals.size());
  std::vector<bool> bad(normals.size(), false);
  bool any = false;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const float l = glm::length(normals[i]);
    bad[i] = !(l > 1e-12f) || !finite(normals[i]);
    any = any || bad[i];
    out[i] = bad[i] ? glm::vec3(0.0f) : normals[i] / l;
  }
  if (!any) return out;
  for (const glm::uvec3& t : triangles) {
    const glm::vec3 n = glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
    for (int k = 0; k < 3; ++k) {
      if (bad[t[k]]) out[t[k]] += n;
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!bad[i]) continue;
    const float l = glm::length(out[i]);
    out[i] = l > 0.0f && finite(out[i]) ? out[i] / l : glm::vec3(0.0f, 0.0f, 1.0f);
  }
  return out;
}

// `src` in world space through `xf` (identity for meshes already there): positions; normals by
// the inverse transpose; tangents by the linear part, handedness and winding flipped by a
// mirroring transform. Attributes without one entry per position are dropped (tangents too
// without normals); a triangle indexing past the vertex count is an error naming `where`.
renderer::Mesh to_world(const renderer::Mesh& src, const glm::dmat4& xf, const std::string& where) {
  const std::size_t nv = src.positions.size();
  const glm::dmat3 lin(xf);
  const glm::dmat3 normal_matrix = glm::inverseTranspose(lin);
  const bool flip = glm::determinant(lin) < 0.0;
  renderer::Mesh m;
  m.name = src.name;
  m.material = src.material;
  m.positions.resize(nv);
  for (std::size_t k = 0; k < nv; ++k) m.positions[k] = glm::vec3(xf * glm::dvec4(glm::dvec3(src.positions[k]), 1.0));
  m.triangles = src.triangles;
  for (glm::uvec3& t : m.triangles) {
    if (t.x >= nv || t.y >= nv || t.z >= nv) throw renderer::Error(where + ": a triangle indexes past the vertex count");
    if (flip) std::swap(t.y, t.z);
  }
  if (src.normals.size() == nv) {
    m.normals.resize(nv);
    for (std::size_t k = 0; k < nv; ++k) m.normals[k] = glm::vec3(normal_matrix * glm::dvec3(src.normals[k]));
    if (src.tangents.size() == nv) {
      m.tangents.resize(nv);
      for (std::size_t k = 0; k < nv; ++k) {
        const glm::vec4& t = src.tangents[k];
        glm::dvec3 d = lin * glm::dvec3(t);
        const double l = glm::length(d);
        d = l > 0.0 && std::isfinite(l) ? d / l : glm::dvec3(1.0, 0.0, 0.0);
        const float w = (t.w < 0.0f ? -1.0f : 1.0f) * (flip ? -1.0f : 1.0f);
        m.tangents[k] = glm::vec4(glm::vec3(d), w);
      }
    }
  }
  if (src.uv0.size() == nv) m.uv0 = src.uv0;
  if (src.uv1.size() == nv) m.uv1 = src.uv1;
  if (src.colors.size() == nv) m.colors = src.colors;
  return m;
}

std::vector<double> quat_xyzw(const glm::dquat& q) { return {q.x, q.y, q.z, q.w}; }

// The rotation taking -z to `dir` (unit), for light nodes.
glm::dquat rotation_to(const glm::dvec3& dir) {
  const glm::dvec3 from(0.0, 0.0, -1.0);
  const double d = glm::dot(from, dir);
  if (d < -1.0 + 1e-12) return glm::dquat(0.0, 0.0, 1.0, 0.0);  // 180 degrees about y
  const glm::dvec3 axis = glm::cross(from, dir);
  return glm::normalize(glm::dquat(1.0 + d, axis.x, axis.y, axis.z));
}

void validate(const CameraSamples& s, const std::string& file) {
  const std::string where = file + ": camera animation: ";
  if (s.times.empty()) throw renderer::Error(where + "no samples");
  if (s.positions.size() != s.times.size() || s.orientations.size() != s.times.size()) {
    throw renderer::Error(where + std::to_string(s.times.size()) + " times but " + std::to_string(s.positions.size()) + " positions and " +
                          std::to_string(s.orientations.size()) + " orientations");
  }
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    const glm::dquat& q = s.orientations[i];
    const glm::dvec3& p = s.positions[i];
    if (!std::isfinite(s.times[i]) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.w) ||
        !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || glm::length(q) < 1e-12) {
      throw renderer::Error(where + "sample " + std::to_string(i) + " is not finite (or a zero quaternion)");
    }
    if (i > 0 && !(static_cast<float>(s.times[i]) > static_cast<float>(s.times[i - 1]))) {
      throw renderer::Error(where + "times must be strictly increasing (as 32-bit floats); sample " + std::to_string(i) + " is not");
    }
  }
}

// Vectors' components one after another, as a float accessor stores them.
template <glm::length_t L, glm::qualifier Q>
std::vector<float> flatten(const std::vector<glm::vec<L, float, Q>>& v) {
  std::vector<float> out;
  out.reserve(v.size() * static_cast<std::size_t>(L));
  for (const auto& e : v) {
    for (glm::length_t c = 0; c < L; ++c) out.push_back(e[c]);
  }
  return out;
}

// Tangents as a TANGENT accessor stores them: a zero or non-finite direction becomes +x.
std::vector<float> flatten_tangents(const std::vector<glm::vec4>& tangents) {
  std::vector<float> flat;
  for (const glm::vec4& t : tangents) {
    const float l = glm::length(glm::vec3(t));
    const glm::vec3 d = l > 0.0f && std::isfinite(l) ? glm::vec3(t) : glm::vec3(1.0f, 0.0f, 0.0f);
    flat.insert(flat.end(), {d.x, d.y, d.z, t.w});
  }
  return flat;
}

// The camera animation's keys as accessor data (32-bit floats).
struct CameraKeys {
  std::vector<float> times{};
  std::vector<float> translations{};  // x, y, z per key
  std::vector<float> rotations{};     // x, y, z, w per key
};

CameraKeys camera_keys(const CameraSamples& s) {
  CameraKeys keys;
  glm::dquat prev(1.0, 0.0, 0.0, 0.0);
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    keys.times.push_back(static_cast<float>(s.times[i]));
    const glm::dvec3& p = s.positions[i];
    keys.translations.insert(keys.translations.end(),
                             {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    glm::dquat q = glm::normalize(s.orientations[i]);
    if (i > 0 && glm::dot(q, prev) < 0.0) q = -q;  // the short arc from the previous key
    prev = q;
    keys.rotations.insert(keys.rotations.end(),
                          {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)});
  }
  return keys;
}

// The glTF model of one scene, built up step by step: materials, meshes (which grow the
// scene's bounds), baked pattern textures, lights, the camera and its animation, in that order
// (each step appends to the model's arrays, so the order decides every index), then serialise().
class GltfBuilder {
 public:
  // `file` names the output in error messages; `scene` must outlive the builder.
  GltfBuilder(std::string file, const renderer::SceneDesc& scene);
  GltfBuilder(const GltfBuilder&) = delete;
  GltfBuilder& operator=(const GltfBuilder&) = delete;

  // One glTF material per scene material, at the same index.
  void add_materials();
  // Meshes that are not prototypes as they are, then every instance baked through its transform.
  void add_meshes();
  // Baked patterns: one texture per material, complete now that its meshes are baked.
  void add_pattern_textures();
  // Every scene light, then the sun (when its irradiance is not zero).
  void add_lights();
  // The camera (camera 0) on its node, its zfar covering the meshes added so far; returns the node.
  int add_camera(const ExportCamera& camera);
  // A LINEAR translation and rotation animation "camera" of the node `camera_node`.
  void add_animation(const CameraSamples& s, int camera_node);
  // The finished model: a .glb file's bytes when `binary`, else pretty-printed .gltf JSON.
  std::string serialise(bool binary);

 private:
  void use(const std::string& e);
  int add_texture(const renderer::Texture& tex, bool srgb, const std::string& name);
  int texture(int t, bool srgb);
  template <typename Info>
  bool fill_info(Info& info, const renderer::TextureRef& ref, bool srgb);
  std::optional<tinygltf::Value> texture_value(const renderer::TextureRef& ref, bool srgb);
  tinygltf::Material material(std::size_t mi);
  void add_emissive(const renderer::Material& src, tinygltf::Material& m);
  void add_maps(const renderer::Material& src, tinygltf::Material& m, bool baked);
  int material_index(std::uint32_t m) const;
  void add_node(tinygltf::Primitive prim, const std::string& name);
  int add_positions(const std::vector<glm::vec3>& positions);
  void add_strands(const renderer::Mesh& src, const std::string& name);
  void add_mesh(const renderer::Mesh& src, const glm::dmat4& xf, const std::string& name);
  void add_attributes(const renderer::Mesh& world, tinygltf::Primitive& prim);
  void add_light(tinygltf::Light l, const glm::vec3& intensity, const glm::dvec3& position, const glm::dvec3& direction);
  double reach_from(const glm::dvec3& position) const;

  const std::string file_;
  const renderer::SceneDesc& scene_;
  tinygltf::Model model_{};
  BufferBuilder buffers_;                                // appends to model_'s one buffer
  std::vector<std::string> used_{};                      // extensionsUsed, in order of first use
  std::map<std::pair<int, int>, int> sampler_index_{};   // (wrap s, wrap t) -> sampler
  std::map<std::pair<int, bool>, int> texture_index_{};  // (scene texture, srgb) -> texture
  PatternBaker baker_;
  tinygltf::Scene gscene_{};
  glm::vec3 lo_{std::numeric_limits<float>::infinity()};  // the bounds of every position written so far
  glm::vec3 hi_{-std::numeric_limits<float>::infinity()};
};

GltfBuilder::GltfBuilder(std::string file, const renderer::SceneDesc& scene)
    : file_(std::move(file)), scene_(scene), buffers_(model_), baker_(scene) {
  model_.asset.version = "2.0";
  model_.asset.generator = "flythrough export";
  gscene_.name = "flythrough";
}

// Lists extension `e` in extensionsUsed (once, in order of first use).
void GltfBuilder::use(const std::string& e) {
  if (std::find(used_.begin(), used_.end(), e) == used_.end()) used_.push_back(e);
}

// One image and texture (and, when new, sampler) per call; returns the texture's index.
int GltfBuilder::add_texture(const renderer::Texture& tex, bool srgb, const std::string& name) {
  const std::vector<unsigned char> png = encode_png(tex, srgb);
  tinygltf::Image img;
  img.name = name;
  img.mimeType = "image/png";
  img.bufferView = buffers_.view(png.data(), png.size(), 0);
  model_.images.push_back(img);
  const auto wraps = std::make_pair(gltf_wrap(tex.wrap_s()), gltf_wrap(tex.wrap_t()));
  auto s = sampler_index_.find(wraps);
  if (s == sampler_index_.end()) {
    tinygltf::Sampler smp;
    smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    smp.wrapS = wraps.first;
    smp.wrapT = wraps.second;
    model_.samplers.push_back(smp);
    s = sampler_index_.emplace(wraps, static_cast<int>(model_.samplers.size()) - 1).first;
  }
  tinygltf::Texture gt;
  gt.source = static_cast<int>(model_.images.size()) - 1;
  gt.sampler = s->second;
  model_.textures.push_back(gt);
  return static_cast<int>(model_.textures.size()) - 1;
}

// Scene textures: one image + texture per (scene texture, colour encoding), on first use.
int GltfBuilder::texture(int t, bool srgb) {
  const auto ti = static_cast<std::size_t>(t);
  if (t < 0 || ti >= scene_.textures.size() || scene_.textures[ti].empty()) return -1;
  const auto key = std::make_pair(t, srgb);
  if (const auto it = texture_index_.find(key); it != texture_index_.end()) return it->second;
  const int index = add_texture(scene_.textures[ti], srgb, "texture" + std::to_string(t) + (srgb ? "_srgb" : "_linear"));
  texture_index_[key] = index;
  return index;
}

// A texture reference's uv set and KHR_texture_transform (the loader's T R S convention:
// linear part R S with R = [cos sin; -sin cos] in columns (cos, -sin), (sin, cos)).
template <typename Info>
bool GltfBuilder::fill_info(Info& info, const renderer::TextureRef& ref, bool srgb) {
  info.index = texture(ref.texture, srgb);
  if (info.index < 0) return false;
  info.texCoord = ref.uv == 1 ? 1 : 0;
  const glm::mat3& m = ref.transform;
  if (m != glm::mat3(1.0f)) {
    const glm::dvec2 c0(m[0][0], m[0][1]), c1(m[1][0], m[1][1]);
    const double sx = glm::length(c0);
    const double rot = sx > 0.0 ? portable::atan2(-c0.y, c0.x) : 0.0;
    const double sy = glm::dot(c1, glm::dvec2(portable::sin(rot), portable::cos(rot)));
    tinygltf::Value::Object tt;
    tt["offset"] = tinygltf::Value(
        tinygltf::Value::Array{tinygltf::Value(static_cast<double>(m[2][0])), tinygltf::Value(static_cast<double>(m[2][1]))});
    tt["rotation"] = tinygltf::Value(rot);
    tt["scale"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(sx), tinygltf::Value(sy)});
    info.extensions["KHR_texture_transform"] = tinygltf::Value(tt);
    use("KHR_texture_transform");
  }
  return true;
}

// A PBR extension layer's textureInfo object (index, texCoord, extensions), or nothing when
// the reference has no texture.
std::optional<tinygltf::Value> GltfBuilder::texture_value(const renderer::TextureRef& ref, bool srgb) {
  tinygltf::TextureInfo info;
  if (!fill_info(info, ref, srgb)) return std::nullopt;
  tinygltf::Value::Object o;
  o["index"] = tinygltf::Value(info.index);
  if (info.texCoord != 0) o["texCoord"] = tinygltf::Value(info.texCoord);
  if (!info.extensions.empty()) {
    tinygltf::Value::Object e;
    for (const auto& [k, v] : info.extensions) e[k] = v;
    o["extensions"] = tinygltf::Value(e);
  }
  return tinygltf::Value(o);
}

void GltfBuilder::add_materials() {
  for (std::size_t mi = 0; mi < scene_.materials.size(); ++mi) model_.materials.push_back(material(mi));
}

// Scene material `mi`: factors, emission, alpha, texture maps and the PBR extension layers.
tinygltf::Material GltfBuilder::material(std::size_t mi) {
  const renderer::Material& src = scene_.materials[mi];
  // A baked pattern holds the colours itself (its texture is added once the meshes are baked).
  const bool baked = baker_.bakes(static_cast<std::uint32_t>(mi));
  const glm::vec3 factor = baked ? glm::vec3(1.0f) : src.base_color;
  tinygltf::Material m;
  m.name = "material" + std::to_string(mi);
  m.doubleSided = src.double_sided;
  m.pbrMetallicRoughness.baseColorFactor = {factor.r, factor.g, factor.b, src.base_alpha};
  m.pbrMetallicRoughness.metallicFactor = src.metallic;
  m.pbrMetallicRoughness.roughnessFactor = src.roughness;
  add_emissive(src, m);
  m.alphaMode = src.alpha_mode == renderer::Material::Alpha::kMask    ? "MASK"
                : src.alpha_mode == renderer::Material::Alpha::kBlend ? "BLEND"
                                                                      : "OPAQUE";
  if (src.alpha_mode == renderer::Material::Alpha::kMask) m.alphaCutoff = src.alpha_cutoff;
  add_maps(src, m, baked);
  write_layers(
      src, m, [this](const renderer::TextureRef& ref, bool srgb) { return texture_value(ref, srgb); },
      [this](const std::string& e) { use(e); });
  return m;
}

// The emissive factor; a radiance above 1 as the factor divided by its largest component, with
// KHR_materials_emissive_strength.
void GltfBuilder::add_emissive(const renderer::Material& src, tinygltf::Material& m) {
  const double peak = std::max({src.emissive.r, src.emissive.g, src.emissive.b});
  if (peak > 1.0) {
    m.emissiveFactor = {src.emissive.r / peak, src.emissive.g / peak, src.emissive.b / peak};
    tinygltf::Value::Object es;
    es["emissiveStrength"] = tinygltf::Value(peak);
    m.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(es);
    use("KHR_materials_emissive_strength");
  } else if (peak > 0.0) {
    m.emissiveFactor = {src.emissive.r, src.emissive.g, src.emissive.b};
  }
}

// The core texture maps (a baked pattern's base colour texture comes later: add_pattern_textures).
void GltfBuilder::add_maps(const renderer::Material& src, tinygltf::Material& m, bool baked) {
  if (!baked) fill_info(m.pbrMetallicRoughness.baseColorTexture, src.base_color_map, true);
  fill_info(m.pbrMetallicRoughness.metallicRoughnessTexture, src.metallic_roughness_map, false);
  if (fill_info(m.normalTexture, src.normal_map, false)) m.normalTexture.scale = src.normal_scale;
  if (fill_info(m.occlusionTexture, src.occlusion_map, false)) m.occlusionTexture.strength = src.occlusion_strength;
  if (fill_info(m.emissiveTexture, src.emissive_map, true) && m.emissiveFactor.empty()) m.emissiveFactor = {1.0, 1.0, 1.0};
}

// A primitive's material: the scene material's index, -1 when out of range.
int GltfBuilder::material_index(std::uint32_t m) const {
  return m < scene_.materials.size() ? static_cast<int>(m) : -1;
}

void GltfBuilder::add_meshes() {
  for (std::size_t i = 0; i < scene_.meshes.size(); ++i) {
    const renderer::Mesh& m = scene_.meshes[i];
    if (!m.prototype) add_mesh(m, glm::dmat4(1.0), m.name.empty() ? "mesh" + std::to_string(i) : m.name);
  }
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const renderer::Instance& inst = scene_.instances[i];
    if (inst.mesh >= scene_.meshes.size()) continue;
    const renderer::Mesh& m = scene_.meshes[inst.mesh];
    const std::string name = m.name.empty() ? "mesh" + std::to_string(inst.mesh) : m.name;
    add_mesh(m, glm::dmat4(inst.transform), name + "#" + std::to_string(i));
  }
}

// A glTF mesh of the one primitive on its own node (identity transform) in the scene.
void GltfBuilder::add_node(tinygltf::Primitive prim, const std::string& name) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(prim));
  model_.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = name;
  node.mesh = static_cast<int>(model_.meshes.size()) - 1;
  model_.nodes.push_back(node);
  gscene_.nodes.push_back(static_cast<int>(model_.nodes.size()) - 1);
}

// The POSITION accessor (with min / max) of world-space positions, which grow the scene's bounds.
int GltfBuilder::add_positions(const std::vector<glm::vec3>& positions) {
  const int accessor = buffers_.floats(flatten(positions), 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  for (const glm::vec3& p : positions) lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p);
  return accessor;
}

// Points and lines (already in world space): POINTS, or LINES over their segments.
void GltfBuilder::add_strands(const renderer::Mesh& src, const std::string& name) {
  if (src.positions.empty()) return;
  tinygltf::Primitive prim;
  prim.mode = src.kind == renderer::Mesh::Kind::kPoints ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_LINE;
  prim.material = material_index(src.material);
  prim.attributes["POSITION"] = add_positions(src.positions);
  if (src.colors.size() == src.positions.size()) {
    prim.attributes["COLOR_0"] = buffers_.floats(flatten(src.colors), 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  if (prim.mode == TINYGLTF_MODE_LINE) {
    std::vector<std::uint32_t> idx;
    for (const glm::uvec2& sg : src.segments) idx.insert(idx.end(), {sg.x, sg.y});
    if (idx.empty()) return;
    prim.indices = buffers_.indices(idx);
  }
  add_node(std::move(prim), name);
}

// One mesh in world space: positions and attributes through `xf` (identity for meshes
// already there), then a procedural material baked to uvs.
void GltfBuilder::add_mesh(const renderer::Mesh& src, const glm::dmat4& xf, const std::string& name) {
  if (src.kind != renderer::Mesh::Kind::kTriangles) return add_strands(src, name);
  if (src.triangles.empty() || src.positions.empty()) return;
  renderer::Mesh world = to_world(src, xf, file_ + ": mesh " + name);
  if (baker_.bakes(world.material)) world = baker_.bake(world);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material_index(world.material);
  prim.attributes["POSITION"] = add_positions(world.positions);
  add_attributes(world, prim);
  std::vector<std::uint32_t> idx;
  idx.reserve(world.triangles.size() * 3);
  for (const glm::uvec3& t : world.triangles) idx.insert(idx.end(), {t.x, t.y, t.z});
  prim.indices = buffers_.indices(idx);
  add_node(std::move(prim), name);
}

// A triangle mesh's attributes after POSITION, each where it has one entry per vertex: NORMAL
// (cleaned) and TANGENT with it, TEXCOORD_0, TEXCOORD_1, COLOR_0.
void GltfBuilder::add_attributes(const renderer::Mesh& world, tinygltf::Primitive& prim) {
  const std::size_t nv = world.positions.size();
  if (world.normals.size() == nv) {
    const std::vector<float> normals = flatten(clean_normals(world.normals, world.positions, world.triangles));
    prim.attributes["NORMAL"] = buffers_.floats(normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    if (world.tangents.size() == nv) {
      const std::vector<float> tangents = flatten_tangents(world.tangents);
      prim.attributes["TANGENT"] = buffers_.floats(tangents, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
  }
  for (int set = 0; set < 2; ++set) {
    const std::vector<glm::vec2>& uv = set == 0 ? world.uv0 : world.uv1;
    if (uv.size() != nv) continue;
    prim.attributes["TEXCOORD_" + std::to_string(set)] =
        buffers_.floats(flatten(uv), 2, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  if (world.colors.size() == nv) {
    prim.attributes["COLOR_0"] =
        buffers_.floats(flatten(world.colors), 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
}

void GltfBuilder::add_pattern_textures() {
  for (std::uint32_t mi = 0; mi < scene_.materials.size(); ++mi) {
    if (!baker_.bakes(mi)) continue;
    tinygltf::TextureInfo& info = model_.materials[mi].pbrMetallicRoughness.baseColorTexture;
    info.index = add_texture(baker_.texture(mi), true, "pattern" + std::to_string(mi) + "_srgb");
    info.texCoord = baker_.uv_set(mi);
  }
}

void GltfBuilder::add_lights() {
  for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
    const renderer::Light& src = scene_.lights[i];
    tinygltf::Light l;
    l.name = "light" + std::to_string(i);
    l.type = src.type == renderer::Light::Type::kDirectional ? "directional"
             : src.type == renderer::Light::Type::kSpot      ? "spot"
                                                             : "point";
    if (src.type != renderer::Light::Type::kDirectional) l.range = src.range;
    l.spot.innerConeAngle = src.inner_cone;
    l.spot.outerConeAngle = src.outer_cone;
    add_light(l, src.intensity, glm::dvec3(src.position), glm::dvec3(src.direction));
  }
  if (scene_.sun.irradiance != glm::vec3(0.0f)) {
    tinygltf::Light l;
    l.name = "sun";
    l.type = "directional";
    add_light(l, scene_.sun.irradiance, glm::dvec3(0.0), -glm::dvec3(scene_.sun.direction));
  }
}

// A KHR_lights_punctual light (colour = intensity / its largest component, intensity = that
// component) on its node at `position`, the node's -z axis along `direction` (when not zero).
void GltfBuilder::add_light(tinygltf::Light l, const glm::vec3& intensity, const glm::dvec3& position,
                            const glm::dvec3& direction) {
  const double peak = std::max({intensity.r, intensity.g, intensity.b, 0.0f});
  l.color = peak > 0.0 ? std::vector<double>{intensity.r / peak, intensity.g / peak, intensity.b / peak}
                      : std::vector<double>{1.0, 1.0, 1.0};
  l.intensity = peak;
  model_.lights.push_back(l);
  tinygltf::Node node;
  node.name = l.name;
  node.translation = {position.x, position.y, position.z};
  const double dl = glm::length(direction);
  if (dl > 0.0 && std::isfinite(dl)) node.rotation = quat_xyzw(rotation_to(direction / dl));
  tinygltf::Value::Object light_ref;
  light_ref["light"] = tinygltf::Value(static_cast<int>(model_.lights.size()) - 1);
  node.extensions["KHR_lights_punctual"] = tinygltf::Value(light_ref);
  model_.nodes.push_back(node);
  gscene_.nodes.push_back(static_cast<int>(model_.nodes.size()) - 1);
}

// The distance from `position` to the farthest corner of the scene's bounds (at least 1).
double GltfBuilder::reach_from(const glm::dvec3& position) const {
  double reach = 1.0;
  if (lo_.x <= hi_.x) {
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 corner(c & 1 ? hi_.x : lo_.x, c & 2 ? hi_.y : lo_.y, c & 4 ? hi_.z : lo_.z);
      reach = std::max(reach, glm::length(corner - position));
    }
  }
  return reach;
}

int GltfBuilder::add_camera(const ExportCamera& camera) {
  tinygltf::Camera cam;
  cam.name = camera.name;
  const double znear = camera.znear > 0.0 ? camera.znear : 0.05;
  const double zfar = std::max(2.0 * reach_from(camera.position), 1000.0 * znear);
  if (camera.ortho_height > 0.0) {
    cam.type = "orthographic";
    cam.orthographic.ymag = camera.ortho_height / 2.0;
    cam.orthographic.xmag = cam.orthographic.ymag * camera.aspect;
    cam.orthographic.znear = 0.0;
    cam.orthographic.zfar = zfar;
  } else {
    cam.type = "perspective";
    cam.perspective.yfov = camera.fov_y_rad;
    cam.perspective.aspectRatio = camera.aspect;
    cam.perspective.znear = znear;
    cam.perspective.zfar = zfar;
  }
  model_.cameras.push_back(cam);
  tinygltf::Node node;
  node.name = camera.name;
  node.camera = 0;
  node.translation = {camera.position.x, camera.position.y, camera.position.z};
  node.rotation = quat_xyzw(glm::normalize(camera.orientation));
  model_.nodes.push_back(node);
  gscene_.nodes.push_back(static_cast<int>(model_.nodes.size()) - 1);
  return static_cast<int>(model_.nodes.size()) - 1;
}

void GltfBuilder::add_animation(const CameraSamples& s, int camera_node) {
  const CameraKeys keys = camera_keys(s);
  const int input = buffers_.floats(keys.times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
  tinygltf::Animation anim;
  anim.name = "camera";
  for (const auto& [path, data, type, n] : {std::tuple{"translation", &keys.translations, TINYGLTF_TYPE_VEC3, 3},
                                            std::tuple{"rotation", &keys.rotations, TINYGLTF_TYPE_VEC4, 4}}) {
    tinygltf::AnimationSampler smp;
    smp.input = input;
    smp.output = buffers_.floats(*data, n, type, 0, false);
    smp.interpolation = "LINEAR";
    anim.samplers.push_back(smp);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = camera_node;
    ch.target_path = path;
    anim.channels.push_back(ch);
  }
  model_.animations.push_back(anim);
}

std::string GltfBuilder::serialise(bool binary) {
  model_.scenes.push_back(gscene_);
  model_.defaultScene = 0;
  model_.extensionsUsed = used_;
  if (model_.buffers[0].data.empty()) model_.buffers.clear();
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model_, stream, /*prettyPrint=*/!binary, /*writeBinary=*/binary)) {
    throw renderer::Error(file_ + ": tinygltf could not serialise the scene");
  }
  return stream.str();
}

}  // namespace

void write_gltf(const std::filesystem::path& file, const renderer::SceneDesc& scene, const ExportCamera& camera,
                const CameraSamples* animation) {
  const std::string ext = lower_extension(file);
  if (!is_gltf_file(file)) throw InputError(file.string(), "", "expected a .glb or .gltf file name");
  const bool binary = ext == ".glb";
  if (animation) validate(*animation, file.string());

  GltfBuilder gltf(file.string(), scene);
  gltf.add_materials();
  gltf.add_meshes();
  gltf.add_pattern_textures();
  gltf.add_lights();
  const int camera_node = gltf.add_camera(camera);
  if (animation) gltf.add_animation(*animation, camera_node);
  const std::string bytes = gltf.serialise(binary);
  renderer::write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw renderer::Error(file.string() + ": cannot write");
  });
}

}  // namespace scenes
