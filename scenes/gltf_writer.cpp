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

}  // namespace

void write_gltf(const std::filesystem::path& file, const renderer::SceneDesc& scene, const ExportCamera& camera,
                const CameraSamples* animation) {
  const std::string ext = lower_extension(file);
  if (!is_gltf_file(file)) throw InputError(file.string(), "", "expected a .glb or .gltf file name");
  const bool binary = ext == ".glb";
  if (animation) validate(*animation, file.string());

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "flythrough export";
  BufferBuilder buffers(model);
  std::vector<std::string> used;
  auto use = [&](const std::string& e) {
    if (std::find(used.begin(), used.end(), e) == used.end()) used.push_back(e);
  };

  // One image and texture (and, when new, sampler) per call; returns the texture's index.
  std::map<std::pair<int, int>, int> sampler_index;
  auto add_texture = [&](const renderer::Texture& tex, bool srgb, const std::string& name) -> int {
    const std::vector<unsigned char> png = encode_png(tex, srgb);
    tinygltf::Image img;
    img.name = name;
    img.mimeType = "image/png";
    img.bufferView = buffers.view(png.data(), png.size(), 0);
    model.images.push_back(img);
    const auto wraps = std::make_pair(gltf_wrap(tex.wrap_s()), gltf_wrap(tex.wrap_t()));
    auto s = sampler_index.find(wraps);
    if (s == sampler_index.end()) {
      tinygltf::Sampler smp;
      smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
      smp.wrapS = wraps.first;
      smp.wrapT = wraps.second;
      model.samplers.push_back(smp);
      s = sampler_index.emplace(wraps, static_cast<int>(model.samplers.size()) - 1).first;
    }
    tinygltf::Texture gt;
    gt.source = static_cast<int>(model.images.size()) - 1;
    gt.sampler = s->second;
    model.textures.push_back(gt);
    return static_cast<int>(model.textures.size()) - 1;
  };
  // Scene textures: one image + texture per (scene texture, colour encoding), on first use.
  std::map<std::pair<int, bool>, int> texture_index;
  auto texture = [&](int t, bool srgb) -> int {
    if (t < 0 || static_cast<std::size_t>(t) >= scene.textures.size() || scene.textures[static_cast<std::size_t>(t)].empty()) return -1;
    const auto key = std::make_pair(t, srgb);
    if (const auto it = texture_index.find(key); it != texture_index.end()) return it->second;
    const int index = add_texture(scene.textures[static_cast<std::size_t>(t)], srgb, "texture" + std::to_string(t) + (srgb ? "_srgb" : "_linear"));
    texture_index[key] = index;
    return index;
  };
  // A texture reference's uv set and KHR_texture_transform (the loader's T R S convention:
  // linear part R S with R = [cos sin; -sin cos] in columns (cos, -sin), (sin, cos)).
  auto fill_info = [&](auto& info, const renderer::TextureRef& ref, bool srgb) {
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
      tt["offset"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(static_cast<double>(m[2][0])), tinygltf::Value(static_cast<double>(m[2][1]))});
      tt["rotation"] = tinygltf::Value(rot);
      tt["scale"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(sx), tinygltf::Value(sy)});
      info.extensions["KHR_texture_transform"] = tinygltf::Value(tt);
      use("KHR_texture_transform");
    }
    return true;
  };

  PatternBaker baker(scene);
  for (std::size_t mi = 0; mi < scene.materials.size(); ++mi) {
    const renderer::Material& src = scene.materials[mi];
    // A baked pattern holds the colours itself (its texture is added once the meshes are baked).
    const bool baked = baker.bakes(static_cast<std::uint32_t>(mi));
    const glm::vec3 factor = baked ? glm::vec3(1.0f) : src.base_color;
    tinygltf::Material m;
    m.name = "material" + std::to_string(mi);
    m.doubleSided = src.double_sided;
    m.pbrMetallicRoughness.baseColorFactor = {factor.r, factor.g, factor.b, src.base_alpha};
    m.pbrMetallicRoughness.metallicFactor = src.metallic;
    m.pbrMetallicRoughness.roughnessFactor = src.roughness;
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
    m.alphaMode = src.alpha_mode == renderer::Material::Alpha::kMask    ? "MASK"
                  : src.alpha_mode == renderer::Material::Alpha::kBlend ? "BLEND"
                                                                        : "OPAQUE";
    if (src.alpha_mode == renderer::Material::Alpha::kMask) m.alphaCutoff = src.alpha_cutoff;
    if (!baked) fill_info(m.pbrMetallicRoughness.baseColorTexture, src.base_color_map, true);
    fill_info(m.pbrMetallicRoughness.metallicRoughnessTexture, src.metallic_roughness_map, false);
    if (fill_info(m.normalTexture, src.normal_map, false)) m.normalTexture.scale = src.normal_scale;
    if (fill_info(m.occlusionTexture, src.occlusion_map, false)) m.occlusionTexture.strength = src.occlusion_strength;
    if (fill_info(m.emissiveTexture, src.emissive_map, true) && m.emissiveFactor.empty()) m.emissiveFactor = {1.0, 1.0, 1.0};
    write_layers(src, m, [&](const renderer::TextureRef& ref, bool srgb) -> std::optional<tinygltf::Value> {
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
    }, use);
    model.materials.push_back(m);
  }

  tinygltf::Scene gscene;
  gscene.name = "flythrough";
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  // One mesh in world space: positions and attributes through `xf` (identity for meshes
  // already there), then a procedural material baked to uvs.
  auto add_node = [&](tinygltf::Primitive prim, const std::string& name) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(std::move(prim));
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(node);
    gscene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  };
  // Points and lines (already in world space): POINTS, or LINES over their segments.
  auto add_strands = [&](const renderer::Mesh& src, const std::string& name) {
    if (src.positions.empty()) return;
    tinygltf::Primitive prim;
    prim.mode = src.kind == renderer::Mesh::Kind::kPoints ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_LINE;
    prim.material = src.material < scene.materials.size() ? static_cast<int>(src.material) : -1;
    std::vector<float> flat;
    for (const glm::vec3& p : src.positions) flat.insert(flat.end(), {p.x, p.y, p.z});
    prim.attributes["POSITION"] = buffers.floats(flat, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    for (const glm::vec3& p : src.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (src.colors.size() == src.positions.size()) {
      flat.clear();
      for (const glm::vec4& c : src.colors) flat.insert(flat.end(), {c.r, c.g, c.b, c.a});
      prim.attributes["COLOR_0"] = buffers.floats(flat, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
    if (prim.mode == TINYGLTF_MODE_LINE) {
      std::vector<std::uint32_t> idx;
      for (const glm::uvec2& sg : src.segments) idx.insert(idx.end(), {sg.x, sg.y});
      if (idx.empty()) return;
      prim.indices = buffers.indices(idx);
    }
    add_node(std::move(prim), name);
  };
  auto add_mesh = [&](const renderer::Mesh& src, const glm::dmat4& xf, const std::string& name) {
    if (src.kind != renderer::Mesh::Kind::kTriangles) return add_strands(src, name);
    if (src.triangles.empty() || src.positions.empty()) return;
    renderer::Mesh world = to_world(src, xf, file.string() + ": mesh " + name);
    if (baker.bakes(world.material)) world = baker.bake(world);
    const std::size_t nv = world.positions.size();
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = world.material < scene.materials.size() ? static_cast<int>(world.material) : -1;
    std::vector<float> flat;
    auto push3 = [&](const std::vector<glm::vec3>& v) {
      flat.clear();
      for (const glm::vec3& p : v) flat.insert(flat.end(), {p.x, p.y, p.z});
    };
    push3(world.positions);
    prim.attributes["POSITION"] = buffers.floats(flat, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    for (const glm::vec3& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (world.normals.size() == nv) {
      push3(clean_normals(world.normals, world.positions, world.triangles));
      prim.attributes["NORMAL"] = buffers.floats(flat, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      if (world.tangents.size() == nv) {
        flat.clear();
        for (const glm::vec4& t : world.tangents) {
          const float l = glm::length(glm::vec3(t));
          const glm::vec3 d = l > 0.0f && std::isfinite(l) ? glm::vec3(t) : glm::vec3(1.0f, 0.0f, 0.0f);
          flat.insert(flat.end(), {d.x, d.y, d.z, t.w});
        }
        prim.attributes["TANGENT"] = buffers.floats(flat, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      }
    }
    for (int set = 0; set < 2; ++set) {
      const std::vector<glm::vec2>& uv = set == 0 ? world.uv0 : world.uv1;
      if (uv.size() != nv) continue;
      flat.clear();
      for (const glm::vec2& p : uv) flat.insert(flat.end(), {p.x, p.y});
      prim.attributes["TEXCOORD_" + std::to_string(set)] = buffers.floats(flat, 2, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
    if (world.colors.size() == nv) {
      flat.clear();
      for (const glm::vec4& c : world.colors) flat.insert(flat.end(), {c.r, c.g, c.b, c.a});
      prim.attributes["COLOR_0"] = buffers.floats(flat, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
    std::vector<std::uint32_t> idx;
    idx.reserve(world.triangles.size() * 3);
    for (const glm::uvec3& t : world.triangles) idx.insert(idx.end(), {t.x, t.y, t.z});
    prim.indices = buffers.indices(idx);
    add_node(std::move(prim), name);
  };
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const renderer::Mesh& m = scene.meshes[i];
    if (!m.prototype) add_mesh(m, glm::dmat4(1.0), m.name.empty() ? "mesh" + std::to_string(i) : m.name);
  }
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const renderer::Instance& inst = scene.instances[i];
    if (inst.mesh >= scene.meshes.size()) continue;
    const renderer::Mesh& m = scene.meshes[inst.mesh];
    add_mesh(m, glm::dmat4(inst.transform), (m.name.empty() ? "mesh" + std::to_string(inst.mesh) : m.name) + "#" + std::to_string(i));
  }

  // Baked patterns: one texture per material, complete now that its meshes are baked.
  for (std::uint32_t mi = 0; mi < scene.materials.size(); ++mi) {
    if (!baker.bakes(mi)) continue;
    tinygltf::TextureInfo& info = model.materials[mi].pbrMetallicRoughness.baseColorTexture;
    info.index = add_texture(baker.texture(mi), true, "pattern" + std::to_string(mi) + "_srgb");
    info.texCoord = baker.uv_set(mi);
  }

  // Lights.
  auto add_light = [&](tinygltf::Light l, const glm::vec3& intensity, const glm::dvec3& position, const glm::dvec3& direction) {
    const double peak = std::max({intensity.r, intensity.g, intensity.b, 0.0f});
    l.color = peak > 0.0 ? std::vector<double>{intensity.r / peak, intensity.g / peak, intensity.b / peak} : std::vector<double>{1.0, 1.0, 1.0};
    l.intensity = peak;
    model.lights.push_back(l);
    tinygltf::Node node;
    node.name = l.name;
    node.translation = {position.x, position.y, position.z};
    const double dl = glm::length(direction);
    if (dl > 0.0 && std::isfinite(dl)) node.rotation = quat_xyzw(rotation_to(direction / dl));
    tinygltf::Value::Object light_ref;
    light_ref["light"] = tinygltf::Value(static_cast<int>(model.lights.size()) - 1);
    node.extensions["KHR_lights_punctual"] = tinygltf::Value(light_ref);
    model.nodes.push_back(node);
    gscene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  };
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const renderer::Light& src = scene.lights[i];
    tinygltf::Light l;
    l.name = "light" + std::to_string(i);
    l.type = src.type == renderer::Light::Type::kDirectional ? "directional" : src.type == renderer::Light::Type::kSpot ? "spot" : "point";
    if (src.type != renderer::Light::Type::kDirectional) l.range = src.range;
    l.spot.innerConeAngle = src.inner_cone;
    l.spot.outerConeAngle = src.outer_cone;
    add_light(l, src.intensity, glm::dvec3(src.position), glm::dvec3(src.direction));
  }
  if (scene.sun.irradiance != glm::vec3(0.0f)) {
    tinygltf::Light l;
    l.name = "sun";
    l.type = "directional";
    add_light(l, scene.sun.irradiance, glm::dvec3(0.0), -glm::dvec3(scene.sun.direction));
  }

  // The camera.
  {
    tinygltf::Camera cam;
    cam.name = camera.name;
    double reach = 1.0;
    if (lo.x <= hi.x) {
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
        reach = std::max(reach, glm::length(corner - camera.position));
      }
    }
    const double znear = camera.znear > 0.0 ? camera.znear : 0.05;
    const double zfar = std::max(2.0 * reach, 1000.0 * znear);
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
    model.cameras.push_back(cam);
    tinygltf::Node node;
    node.name = camera.name;
    node.camera = 0;
    node.translation = {camera.position.x, camera.position.y, camera.position.z};
    node.rotation = quat_xyzw(glm::normalize(camera.orientation));
    model.nodes.push_back(node);
    gscene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  const int camera_node = static_cast<int>(model.nodes.size()) - 1;

  if (animation) {
    std::vector<float> times, translations, rotations;
    glm::dquat prev(1.0, 0.0, 0.0, 0.0);
    for (std::size_t i = 0; i < animation->times.size(); ++i) {
      times.push_back(static_cast<float>(animation->times[i]));
      const glm::dvec3& p = animation->positions[i];
      translations.insert(translations.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
      glm::dquat q = glm::normalize(animation->orientations[i]);
      if (i > 0 && glm::dot(q, prev) < 0.0) q = -q;  // the short arc from the previous key
      prev = q;
      rotations.insert(rotations.end(), {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)});
    }
    const int input = buffers.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
    tinygltf::Animation anim;
    anim.name = "camera";
    for (const auto& [path, data, type, n] : {std::tuple{"translation", &translations, TINYGLTF_TYPE_VEC3, 3},
                                              std::tuple{"rotation", &rotations, TINYGLTF_TYPE_VEC4, 4}}) {
      tinygltf::AnimationSampler s;
      s.input = input;
      s.output = buffers.floats(*data, n, type, 0, false);
      s.interpolation = "LINEAR";
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
      ch.target_node = camera_node;
      ch.target_path = path;
      anim.channels.push_back(ch);
    }
    model.animations.push_back(anim);
  }

  model.scenes.push_back(gscene);
  model.defaultScene = 0;
  model.extensionsUsed = used;
  if (model.buffers[0].data.empty()) model.buffers.clear();

  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/!binary, /*writeBinary=*/binary)) {
    throw renderer::Error(file.string() + ": tinygltf could not serialise the scene");
  }
  const std::string bytes = stream.str();
  renderer::write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw renderer::Error(file.string() + ": cannot write");
  });
}

}  // namespace scenes
