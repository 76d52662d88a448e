#include "scenes/gltf_coverage.h"

#include <map>
#include <set>

namespace scenes {
namespace {

// Implemented extensions (files may require them).
const std::set<std::string> kImplemented = {"KHR_materials_emissive_strength", "KHR_lights_punctual", "KHR_texture_transform",
                                            "KHR_materials_ior",          "KHR_materials_transmission", "KHR_materials_volume",
                                            "KHR_materials_clearcoat",    "KHR_materials_sheen",        "KHR_materials_specular",
                                            "KHR_mesh_quantization",      "KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                            "KHR_meshopt_compression"};

// Implemented extensions whose rendering is approximated somewhere: what a user should know.
const std::map<std::string, std::string> kApproximated = {
    {"KHR_materials_transmission",
     "rendered by the path integrator (thin-walled surfaces pass light straight through, unblurred by roughness; "
     "volumes refract; caustics are not sampled); direct and preview show what lies behind without refraction or reflections"},
    {"KHR_materials_volume", "absorption follows the path inside one volume at a time (nested volumes are not tracked)"},
};

// What leaving out a known, unimplemented extension does to the picture.
std::string consequence(const std::string& ext) {
  static const std::map<std::string, std::string> kKnown = {
      {"KHR_materials_iridescence", "iridescence is left out"},
      {"KHR_materials_anisotropy", "anisotropy is left out (isotropic GGX)"},
      {"KHR_materials_dispersion", "dispersion is left out"},
      {"KHR_materials_unlit", "unlit materials are shaded as lit"},
      {"KHR_materials_variants", "only the default material of each primitive is used"},
      {"KHR_texture_basisu", "KTX2 textures are not decoded (the fallback image or factor is used)"},
      {"EXT_texture_webp", "WebP textures are not decoded (the fallback image or factor is used)"},
      {"EXT_mesh_gpu_instancing", "the per-instance transforms are left out (one copy is drawn)"},
      {"KHR_animation_pointer", "animated material and light properties stay at rest"},
  };
  const auto it = kKnown.find(ext);
  return it != kKnown.end() ? it->second : "its effect is left out";
}

// Elements using something: the first one's name and how many there are.
struct Uses {
  std::string first;
  std::size_t count = 0;
  void add(const std::string& where) {
    if (count++ == 0) first = where;
  }
  std::string text() const { return first + (count > 1 ? " and " + std::to_string(count - 1) + " more" : ""); }
};

std::map<std::string, Uses> extension_uses(const tinygltf::Model& m) {
  std::map<std::string, Uses> uses;
  for (std::size_t i = 0; i < m.materials.size(); ++i)
    for (const auto& [name, v] : m.materials[i].extensions) uses[name].add("materials[" + std::to_string(i) + "]" + (m.materials[i].name.empty() ? "" : " '" + m.materials[i].name + "'"));
  for (std::size_t i = 0; i < m.meshes.size(); ++i)
    for (std::size_t p = 0; p < m.meshes[i].primitives.size(); ++p)
      for (const auto& [name, v] : m.meshes[i].primitives[p].extensions) uses[name].add("meshes[" + std::to_string(i) + "].primitives[" + std::to_string(p) + "]");
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (const auto& [name, v] : m.nodes[i].extensions) uses[name].add("nodes[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < m.textures.size(); ++i)
    for (const auto& [name, v] : m.textures[i].extensions) uses[name].add("textures[" + std::to_string(i) + "]");
  for (const std::string& name : m.extensionsUsed) uses[name];  // declared, maybe on elements not listed above
  return uses;
}

bool strand_mode(int mode) { return mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP; }

bool attribute_read(const std::string& a, bool skinned, int mode) {
  if (a == "POSITION" || a == "COLOR_0") return true;
  if (strand_mode(mode)) return false;  // points and lines: position and colour only
  if (a == "NORMAL" || a == "TANGENT" || a == "TEXCOORD_0" || a == "TEXCOORD_1") return true;
  return skinned && (a.rfind("JOINTS_", 0) == 0 || a.rfind("WEIGHTS_", 0) == 0);
}

void geometry_warnings(const tinygltf::Model& m, std::vector<std::string>& out) {
  std::set<int> skinned;  // meshes drawn by a skinned node
  for (const tinygltf::Node& n : m.nodes)
    if (n.skin >= 0 && n.mesh >= 0) skinned.insert(n.mesh);
  std::map<std::string, Uses> attributes, target_attributes, modes;
  for (std::size_t i = 0; i < m.meshes.size(); ++i) {
    for (std::size_t p = 0; p < m.meshes[i].primitives.size(); ++p) {
      const tinygltf::Primitive& prim = m.meshes[i].primitives[p];
      const std::string where = "meshes[" + std::to_string(i) + "].primitives[" + std::to_string(p) + "]";
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      for (const auto& [name, acc] : prim.attributes)
        if (!attribute_read(name, skinned.count(static_cast<int>(i)) > 0, mode)) attributes[name + (strand_mode(mode) ? " (on points or lines)" : "")].add(where);
      for (const auto& target : prim.targets)
        for (const auto& [name, acc] : target)
          if ((name != "POSITION" && name != "NORMAL") || strand_mode(mode)) target_attributes[name].add(where);
      if (mode > TINYGLTF_MODE_TRIANGLE_FAN) modes[std::to_string(mode)].add(where);
    }
  }
  for (const auto& [name, u] : attributes) {
    const bool skin_attr = name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0;
    out.push_back("attribute " + name + " is ignored (" + u.text() + ")" + (skin_attr ? ": no skinned node draws that mesh" : ""));
  }
  for (const auto& [name, u] : target_attributes) out.push_back("morph target attribute " + name + " is ignored (" + u.text() + "); POSITION and NORMAL targets are applied");
  for (const auto& [mode, u] : modes) out.push_back("primitive mode " + mode + " is not a glTF mode (" + u.text() + " skipped)");
}

}  // namespace

bool extension_implemented(const std::string& name) { return kImplemented.count(name) > 0; }

std::vector<std::string> coverage_warnings(const tinygltf::Model& model) {
  std::vector<std::string> out;
  for (const auto& [name, u] : extension_uses(model)) {
    if (const auto a = kApproximated.find(name); a != kApproximated.end()) {
      out.push_back("extension " + name + " is approximated: " + a->second + (u.count ? " (" + u.text() + ")" : ""));
    }
    if (extension_implemented(name)) continue;
    out.push_back("extension " + name + " is not implemented: " + consequence(name) + (u.count ? " (" + u.text() + ")" : ""));
  }
  geometry_warnings(model, out);
  return out;
}

}  // namespace scenes
