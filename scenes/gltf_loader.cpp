#include "scenes/gltf_loader.h"

#include "renderer/mesh_ops.h"
#include "scenes/error.h"
#include "scenes/gltf_compression.h"
#include "scenes/gltf_preflight.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

namespace scenes {
namespace {

// Extensions whose absence from this loader would make a file render wrongly if required.
// Extensions a file may require: those this loader implements.
const std::set<std::string> kUnderstood = {"KHR_materials_emissive_strength", "KHR_lights_punctual", "KHR_texture_transform",
                                           "KHR_mesh_quantization", "KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                           "KHR_meshopt_compression"};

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

}  // namespace

void append_scene(renderer::SceneDesc& desc, const renderer::SceneDesc& g) {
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
    for (renderer::TextureRef* ref : {&m.base_color_map, &m.metallic_roughness_map, &m.normal_map, &m.occlusion_map, &m.emissive_map}) {
      if (ref->texture >= 0) ref->texture += tex_base;
    }
    desc.materials.push_back(m);
  }
  for (renderer::Mesh m : g.meshes) {
    m.material += base;
    desc.meshes.push_back(std::move(m));
  }
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

GltfScene load_gltf(const std::filesystem::path& file, const GltfOptions& options) {
  const std::string name = file.string();
  tinygltf::Model model;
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
  if (bytes.size() >= (std::size_t{1} << 32)) throw InputError(name, "", "larger than 4 GiB");
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned int>(bytes.size()), base_dir)
                      : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(name, "", "cannot load glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
  for (const std::string& req : model.extensionsRequired) {
    if (!kUnderstood.count(req)) throw InputError(name, "extensionsRequired", "unsupported required extension " + req);
  }
  GltfScene out;
  // Draco primitives and meshopt views become plain accessors and views before anything is read.
  decompress_gltf(model, patch ? *patch : LoadPatch{}, name, out.warnings);
  const Reader r(model, name);

  // Textures are built on first use, decoded as sRGB (colour) or linear (data), and shared.
  std::vector<int> texture_slot[2] = {std::vector<int>(model.textures.size(), -2), std::vector<int>(model.textures.size(), -2)};
  auto texture = [&](int index, bool srgb) -> int {
    if (index < 0) return -1;
    if (static_cast<std::size_t>(index) >= model.textures.size()) {
      out.warnings.push_back("a material refers to textures[" + std::to_string(index) + "], which does not exist; using the material's factor alone");
      return -1;
    }
    int& slot = texture_slot[srgb ? 1 : 0][static_cast<std::size_t>(index)];
    if (slot != -2) return slot;
    slot = -1;
    const tinygltf::Texture& t = model.textures[static_cast<std::size_t>(index)];
    const std::string where = "textures[" + std::to_string(index) + "]";
    if (t.source < 0 || static_cast<std::size_t>(t.source) >= model.images.size()) {
      out.warnings.push_back(where + ": no image source; using the material's factor alone");
      return slot;
    }
    const tinygltf::Image& img = model.images[static_cast<std::size_t>(t.source)];
    if (img.image.empty() || img.width < 1 || img.height < 1 || img.bits != 8 || img.component < 1 || img.component > 4) {
      out.warnings.push_back("images[" + std::to_string(t.source) + "] (" + (img.uri.empty() ? img.name : img.uri) +
                             "): missing or undecodable; using the material's factor alone");
      return slot;
    }
    auto wrap = [](int mode) {
      return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? renderer::Wrap::kClamp
             : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? renderer::Wrap::kMirror
                                                             : renderer::Wrap::kRepeat;
    };
    renderer::Wrap ws = renderer::Wrap::kRepeat, wt = renderer::Wrap::kRepeat;
    if (t.sampler >= 0 && static_cast<std::size_t>(t.sampler) < model.samplers.size()) {
      ws = wrap(model.samplers[static_cast<std::size_t>(t.sampler)].wrapS);
      wt = wrap(model.samplers[static_cast<std::size_t>(t.sampler)].wrapT);
    }
    out.desc.textures.push_back(renderer::Texture::from_8bit(img.width, img.height, img.component, img.image, srgb, ws, wt));
    slot = static_cast<int>(out.desc.textures.size()) - 1;
    return slot;
  };
  // A texture reference: image, uv set and KHR_texture_transform (uv' = T(offset) R(rotation)
  // S(scale) uv; its texCoord overrides the reference's). R turns the uvs counter-clockwise in
  // glTF's v-down uv space, u' = cos u + sin v, v' = -sin u + cos v: what the sample model
  // TextureTransformTest, Blender and Babylon.js do (the extension's GLSL listing has the
  // transpose; KhronosGroup/glTF issue 1563).
  auto texture_ref = [&](const auto& info, bool srgb) {
    renderer::TextureRef ref;
    ref.texture = texture(info.index, srgb);
    ref.uv = info.texCoord == 1 ? 1 : 0;
    if (info.texCoord > 1) out.warnings.push_back("a texture uses TEXCOORD_" + std::to_string(info.texCoord) + "; only sets 0 and 1 are read, using 0");
    if (const auto tt = info.extensions.find("KHR_texture_transform"); tt != info.extensions.end() && tt->second.IsObject()) {
      const tinygltf::Value& v = tt->second;
      auto num = [](const tinygltf::Value& x, double d) { return x.IsNumber() ? x.GetNumberAsDouble() : d; };
      const double rot = v.Has("rotation") ? num(v.Get("rotation"), 0.0) : 0.0;
      glm::dvec2 off(0.0), sc(1.0);
      if (v.Has("offset") && v.Get("offset").IsArray() && v.Get("offset").ArrayLen() == 2) off = {num(v.Get("offset").Get(0), 0), num(v.Get("offset").Get(1), 0)};
      if (v.Has("scale") && v.Get("scale").IsArray() && v.Get("scale").ArrayLen() == 2) sc = {num(v.Get("scale").Get(0), 1), num(v.Get("scale").Get(1), 1)};
      if (v.Has("texCoord") && v.Get("texCoord").IsInt()) ref.uv = v.Get("texCoord").GetNumberAsInt() == 1 ? 1 : 0;
      const glm::dmat3 T(1, 0, 0, 0, 1, 0, off.x, off.y, 1);
      const glm::dmat3 R(std::cos(rot), -std::sin(rot), 0, std::sin(rot), std::cos(rot), 0, 0, 0, 1);
      const glm::dmat3 S(sc.x, 0, 0, 0, sc.y, 0, 0, 0, 1);
      ref.transform = glm::mat3(T * R * S);
    }
    return ref;
  };
  // Materials: one per glTF material, plus the default at the end.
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
    mat.metallic = static_cast<float>(std::clamp(m.pbrMetallicRoughness.metallicFactor, 0.0, 1.0));
    mat.roughness = static_cast<float>(std::clamp(m.pbrMetallicRoughness.roughnessFactor, 0.0, 1.0));
    mat.specular = 1.0f;  // glTF's dielectric: F0 = 0.04
    mat.base_color_map = texture_ref(m.pbrMetallicRoughness.baseColorTexture, true);
    mat.metallic_roughness_map = texture_ref(m.pbrMetallicRoughness.metallicRoughnessTexture, false);
    mat.normal_map = texture_ref(m.normalTexture, false);
    mat.normal_scale = static_cast<float>(m.normalTexture.scale);
    mat.occlusion_map = texture_ref(m.occlusionTexture, false);
    mat.occlusion_strength = static_cast<float>(std::clamp(m.occlusionTexture.strength, 0.0, 1.0));
    double strength = 1.0;
    if (const auto es = m.extensions.find("KHR_materials_emissive_strength"); es != m.extensions.end() && es->second.Has("emissiveStrength")) {
      strength = std::max(es->second.Get("emissiveStrength").GetNumberAsDouble(), 0.0);
    }
    if (m.emissiveFactor.size() == 3) {
      mat.emissive = glm::vec3(static_cast<float>(m.emissiveFactor[0] * strength), static_cast<float>(m.emissiveFactor[1] * strength),
                               static_cast<float>(m.emissiveFactor[2] * strength));
    }
    mat.emissive_map = texture_ref(m.emissiveTexture, true);
    out.desc.materials.push_back(mat);
  }
  const auto default_material = static_cast<std::uint32_t>(out.desc.materials.size());
  out.desc.materials.push_back(renderer::Material{.base_color = glm::vec3(1.0f), .metallic = 1.0f, .roughness = 1.0f, .specular = 1.0f});

  // Which scene.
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
    for (std::size_t i = 0; i < model.nodes.size(); ++i) roots.push_back(static_cast<int>(i));  // no scenes: every node
  }

  // Animations: the selected ones' channels, and which nodes they move (directly or through an
  // ancestor) or morph.
  GltfMotion& motion = out.motion;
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
  std::vector<char> moves(model.nodes.size(), 0), morphs(model.nodes.size(), 0);
  {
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
    bool any = false;
    for (std::size_t a : selected) {
      const tinygltf::Animation& anim = model.animations[a];
      motion.animations.push_back(anim.name.empty() ? "animations[" + std::to_string(a) + "]" : anim.name);
      for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
        const tinygltf::AnimationChannel& ch = anim.channels[ci];
        const std::string cwhere = "animations[" + std::to_string(a) + "].channels[" + std::to_string(ci) + "]";
        if (ch.target_node < 0) continue;  // no target node: ignored, as the specification allows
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
          out.warnings.push_back(cwhere + ": target path \"" + ch.target_path + "\" is not animated by this version");
          continue;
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
        motion.start = any ? std::min(motion.start, c.curve.start()) : c.curve.start();
        motion.end = any ? std::max(motion.end, c.curve.end()) : c.curve.end();
        any = true;
        (c.path == GltfMotion::Path::kWeights ? morphs : moves)[static_cast<std::size_t>(c.node)] = 1;
        motion.channels.push_back(std::move(c));
      }
    }
  }
  // A node moves when it or an ancestor is animated.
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

  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  // Depth-first walk with an explicit stack (cycles are rejected).
  struct Item {
    int node;
    glm::dmat4 parent;
    int depth;
  };
  // How often each mesh is used by the scene's nodes (meshes used more than once are instanced).
  std::vector<int> use_count(model.meshes.size(), 0);
  {
    std::vector<std::pair<int, int>> todo;  // (node, depth)
    for (int root : roots) todo.push_back({root, 0});
    while (!todo.empty()) {
      const auto [ni, depth] = todo.back();
      todo.pop_back();
      if (ni < 0 || static_cast<std::size_t>(ni) >= model.nodes.size() || depth > 1000) continue;  // reported below
      const tinygltf::Node& n = model.nodes[static_cast<std::size_t>(ni)];
      if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < use_count.size() && n.weights.empty()) ++use_count[static_cast<std::size_t>(n.mesh)];
      for (int c : n.children) todo.push_back({c, depth + 1});
    }
  }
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

    if (node.camera >= 0 && static_cast<std::size_t>(node.camera) < model.cameras.size()) {
      const tinygltf::Camera& cam = model.cameras[static_cast<std::size_t>(node.camera)];
      GltfCamera c;
      c.name = !node.name.empty() ? node.name : !cam.name.empty() ? cam.name : nwhere;
      c.position = glm::dvec3(world[3]);
      const glm::dmat3 rot(glm::normalize(glm::dvec3(world[0])), glm::normalize(glm::dvec3(world[1])), glm::normalize(glm::dvec3(world[2])));
      c.orientation = glm::normalize(glm::quat_cast(rot));
      c.perspective = cam.type != "orthographic";
      c.yfov_rad = cam.perspective.yfov > 0 ? cam.perspective.yfov : 0.8;
      c.ymag = cam.orthographic.ymag > 0 ? cam.orthographic.ymag : 1.0;
      if (dynamic[static_cast<std::size_t>(item.node)]) motion.cameras.push_back({static_cast<std::uint32_t>(out.cameras.size()), item.node});
      out.cameras.push_back(c);
    }
    if (const auto le = node.extensions.find("KHR_lights_punctual"); le != node.extensions.end() && le->second.Has("light")) {
      const int li = le->second.Get("light").GetNumberAsInt();
      if (li < 0 || static_cast<std::size_t>(li) >= model.lights.size()) {
        throw InputError(name, nwhere + ".extensions.KHR_lights_punctual.light", "refers to a missing light");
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
      if (dynamic[static_cast<std::size_t>(item.node)]) motion.lights.push_back({static_cast<std::uint32_t>(out.desc.lights.size()), item.node});
      out.desc.lights.push_back(l);
    }
    if (node.mesh < 0) continue;
    if (static_cast<std::size_t>(node.mesh) >= model.meshes.size()) throw InputError(name, nwhere + ".mesh", "refers to a missing mesh");
    const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
    const std::vector<double>& weights = !node.weights.empty() ? node.weights : mesh.weights;
    // A mesh used by several nodes becomes prototypes in object space (one per primitive),
    // placed by Embree instances; a mesh used once is baked into world space.
    // Nodes that move or morph over time are instances too (transform updates only), with a
    // prototype of their own when their weights are animated.
    const bool node_moves = dynamic[static_cast<std::size_t>(item.node)] != 0;
    const bool node_morphs = morphs[static_cast<std::size_t>(item.node)] != 0;
    const bool instanced = (use_count[static_cast<std::size_t>(node.mesh)] > 1 && node.weights.empty()) || node_moves || node_morphs;
    auto bind_instance = [&] {
      if (node_moves || node_morphs) motion.instances.push_back({static_cast<std::uint32_t>(out.desc.instances.size() - 1), item.node});
    };
    if (instanced && !node_morphs && prototype_built[static_cast<std::size_t>(node.mesh)]) {
      for (std::uint32_t proto : prototypes[static_cast<std::size_t>(node.mesh)]) {
        out.desc.instances.push_back({proto, glm::mat4(world)});
        bind_instance();
      }
      continue;
    }
    const glm::dmat4 xf = instanced ? glm::dmat4(1.0) : world;
    const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(xf));
    const bool flip = glm::determinant(glm::dmat3(xf)) < 0.0;
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const std::string pwhere = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(pi) + "]";
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++out.skipped_primitives;
        continue;
      }
      const auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) throw InputError(name, pwhere + ".attributes", "missing POSITION");
      std::vector<float> pos = r.floats(pos_it->second, 3);
      const std::size_t nv = pos.size() / 3;
      std::vector<float> nrm;
      if (const auto n_it = prim.attributes.find("NORMAL"); n_it != prim.attributes.end()) {
        if (r.count(n_it->second) != nv) throw InputError(name, pwhere + ".attributes.NORMAL", "count differs from POSITION's");
        nrm = r.floats(n_it->second, 3);
      }
      std::vector<float> tan;
      if (const auto t_it = prim.attributes.find("TANGENT"); t_it != prim.attributes.end()) {
        if (r.count(t_it->second) != nv) throw InputError(name, pwhere + ".attributes.TANGENT", "count differs from POSITION's");
        tan = r.floats(t_it->second, 4);
      }
      std::vector<float> uv[2];
      for (int set = 0; set < 2; ++set) {
        const auto t_it = prim.attributes.find("TEXCOORD_" + std::to_string(set));
        if (t_it == prim.attributes.end()) continue;
        if (r.count(t_it->second) != nv) throw InputError(name, pwhere + ".attributes.TEXCOORD_" + std::to_string(set), "count differs from POSITION's");
        uv[set] = r.floats(t_it->second, 2);
      }
      // Morph targets: the default weights are baked into the rest state; animated nodes also
      // keep base and deltas (evaluated per frame).
      GltfMotion::Morph morph;
      const bool keep_morph = node_morphs || (!instanced && !prim.targets.empty());
      if (keep_morph) {
        morph.node = item.node;
        morph.animated = node_morphs;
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
      }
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
      renderer::Mesh m;
      m.name = (mesh.name.empty() ? "mesh" + std::to_string(node.mesh) : mesh.name) + "/" + std::to_string(pi);
      m.node = node.name.empty() ? nwhere : node.name;
      m.material = prim.material >= 0 && static_cast<std::size_t>(prim.material) < model.materials.size()
                       ? static_cast<std::uint32_t>(prim.material)
                       : default_material;
      m.positions.resize(nv);
      for (std::size_t k = 0; k < nv; ++k) {
        const glm::dvec4 p = xf * glm::dvec4(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2], 1.0);
        m.positions[k] = glm::vec3(p);
      }
      for (int set = 0; set < 2; ++set) {
        if (uv[set].empty()) continue;
        std::vector<glm::vec2>& dst = set == 0 ? m.uv0 : m.uv1;
        dst.resize(nv);
        for (std::size_t k = 0; k < nv; ++k) dst[k] = glm::vec2(uv[set][2 * k], uv[set][2 * k + 1]);
      }
      if (!nrm.empty()) {
        m.normals.resize(nv);
        for (std::size_t k = 0; k < nv; ++k) {
          const glm::dvec3 n = normal_matrix * glm::dvec3(nrm[3 * k], nrm[3 * k + 1], nrm[3 * k + 2]);
          const double l = glm::length(n);
          m.normals[k] = l > 0.0 ? glm::vec3(n / l) : glm::vec3(0.0f);
        }
      }
      if (!tan.empty() && !nrm.empty()) {
        // Tangents are directions on the surface: the linear part of the transform; a mirroring
        // transform flips the handedness (as it flips the winding).
        m.tangents.resize(nv);
        for (std::size_t k = 0; k < nv; ++k) {
          const glm::dvec3 t = glm::dmat3(xf) * glm::dvec3(tan[4 * k], tan[4 * k + 1], tan[4 * k + 2]);
          const double l = glm::length(t);
          const float w = (tan[4 * k + 3] < 0.0f ? -1.0f : 1.0f) * (flip ? -1.0f : 1.0f);
          m.tangents[k] = glm::vec4(l > 0.0 ? glm::vec3(t / l) : glm::vec3(1.0f, 0.0f, 0.0f), w);
        }
      }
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
      // Normal maps without TANGENT: per-vertex tangents from the normal map's uvs (mesh_ops.h).
      const renderer::TextureRef& nmap = out.desc.materials[m.material].normal_map;
      if (m.tangents.empty() && nmap.texture >= 0) renderer::generate_tangents(m, nmap);
      m.prototype = instanced;
      if (keep_morph) {
        morph.mesh = static_cast<std::uint32_t>(out.desc.meshes.size());
        motion.morphs.push_back(std::move(morph));
      }
      if (instanced) {
        if (!node_morphs) prototypes[static_cast<std::size_t>(node.mesh)].push_back(static_cast<std::uint32_t>(out.desc.meshes.size()));
        out.desc.instances.push_back({static_cast<std::uint32_t>(out.desc.meshes.size()), glm::mat4(world)});
        bind_instance();
      }
      out.desc.meshes.push_back(std::move(m));
    }
    if (instanced && !node_morphs) prototype_built[static_cast<std::size_t>(node.mesh)] = true;
  }
  // World bounds: baked meshes as they are, prototypes through each of their instances.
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
  return out;
}

}  // namespace scenes
