// scenes/gltf_loader.h: glTF 2.0 (.gltf and .glb) scenes into renderer::SceneDesc, via tinygltf.
//
//   scenes::GltfOptions opt;                      // default scene, no extra transform
//   scenes::GltfScene g = scenes::load_gltf("DamagedHelmet.glb", opt);   // throws InputError
//   desc.meshes.insert(..., g.desc.meshes ...);   // or use append_scene()
//
// Geometry: every mesh primitive of mode TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN, indexed or
// not (any index component type), attributes of any component type (normalised integers
// included) and sparse accessors; POINTS, LINES, LINE_LOOP and LINE_STRIP primitives become
// renderer::Mesh::Kind::kPoints / kLines meshes baked in world space at rest, width from
// GltfOptions (only POSITION and COLOR_0 are read); undefined modes are skipped (counted in
// `skipped_primitives`, named in a warning). Nodes of the chosen scene are walked with their TRS or matrix
// transforms; a node with a negative determinant flips the triangles' winding. A mesh used by
// several nodes (without node morph weights) becomes object-space prototype meshes placed by
// renderer::Instance entries (Embree instances, one BVH shared); a mesh used once is baked into
// world space. The mesh's default morph weights (or the node's) are applied to POSITION and
// NORMAL. Animations (GltfOptions::animation): nodes moved by translation / rotation / scale
// channels (or below one that is) place their meshes as instances whose transforms change per
// frame; nodes with animated weights get a prototype of their own holding base and targets;
// their cameras and lights are bound to them (GltfMotion). Channels on unsupported paths add a
// warning; bad samplers (times not increasing, wrong value counts) are InputErrors. Normals are transformed by the inverse transpose; primitives without NORMAL are shaded
// flat.
// Compressed and quantised geometry (files that require these extensions load):
// KHR_draco_mesh_compression primitives (Draco) and EXT_meshopt_compression /
// KHR_meshopt_compression buffer views (meshoptimizer; placeholder buffers without a uri) are
// decoded into plain accessors before anything is read, by our own range-checked code rather
// than tinygltf's (scenes/gltf_compression.h); KHR_mesh_quantization's BYTE / SHORT (normalised
// or not) and UNSIGNED_BYTE / UNSIGNED_SHORT positions, normals, tangents and uvs are read as
// any normalised or integer attribute, the node transforms dequantising them.
// Materials: metallic-roughness with baseColor (sRGB) and metallicRoughness (linear) textures,
// normal (scale), occlusion (strength) and emissive (sRGB, with KHR_materials_emissive_strength)
// maps; MIP-mapped, the sampler's wrap modes, TEXCOORD_0 or _1; KHR_texture_transform per map
// (renderer::TextureRef); TANGENT attributes, else generated tangents for normal maps. Alpha modes:
// OPAQUE, MASK (alphaCutoff) and BLEND (stochastic transparency) on base colour alpha x
// texture alpha x COLOR_0 alpha (see renderer::Material); doubleSided false culls back faces
// (Material::double_sided). COLOR_0 (VEC3 / VEC4, float or normalised ubyte / ushort) becomes
// Mesh::colors. A primitive without material gets glTF's default (white rough metal,
// single-sided).
// Skins: a node with `skin` bakes its mesh in world space, posed by linear blend skinning of
// every JOINTS_n / WEIGHTS_n set (animation/skinning.h) with the joints' world matrices at
// rest; GltfMotion::skins keeps the bind vertices so animated joints pose it per frame (the
// node's own transform is ignored, as glTF says). Errors: joints or skeleton naming no node,
// joint values past the skin's joints, unpaired JOINTS_n / WEIGHTS_n, too few inverse bind
// matrices.
// Warnings (GltfScene::warnings, each once): unimplemented extensions, ignored attributes and
// primitive modes (scenes/gltf_coverage.h).
// Before tinygltf parses the JSON, scenes/gltf_preflight.h checks buffer views and offsets. A texture whose image is missing or cannot
// be decoded adds a warning and falls back to the factor alone.
// Cameras: perspective and orthographic camera nodes are listed with their world transforms.
// Lights: KHR_lights_punctual point, spot and directional lights at their nodes' world
// transforms (intensity in candela / lux as the extension defines); a file with lights turns
// the default sun off (the sky remains).
// Errors (InputError naming the file and the glTF element, e.g. "accessors[3]"): missing or
// unreadable files, JSON or binary chunk errors, unsupported required extensions, accessors
// or buffer views out of range, indices past the vertex count, an unknown scene name/index,
// compressed data that is out of range, claims absurd sizes or does not decode. Decoded Draco
// counts that differ from the accessors' add a warning (the decoded data is used).
#pragma once

#include "renderer/scene_desc.h"
#include "scenes/gltf_motion.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace scenes {

struct GltfOptions {
  std::optional<std::string> scene;  // a scene name or index ("0"); default: the file's default scene (or 0)
  glm::dmat4 transform{1.0};         // applied on top of the file's root nodes
  // Which animations play: "all" (default, on one timeline), "none", or one by name or index.
  std::optional<std::string> animation;
  // POINTS are drawn as discs, LINES / LINE_LOOP / LINE_STRIP as ribbons, this many pixels across.
  float point_size_px = 4.0f, line_width_px = 1.5f;
};

struct GltfCamera {
  std::string name;            // the node's name, else the camera's, else "nodes[i]"
  glm::dvec3 position{0.0};    // world space
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // camera-to-world (looks down -z)
  bool perspective = true;
  double yfov_rad = 0.8;       // perspective
  double ymag = 1.0;           // orthographic half height
};

// Where load_gltf's time went, wall seconds (for start-up reports).
struct GltfLoadTimes {
  double parse_s = 0.0;     // reading the JSON, buffers and encoded images (tinygltf)
  double decode_s = 0.0;    // decoding the images (PNG, JPEG: stb_image), all images in parallel
  double textures_s = 0.0;  // building textures and their MIP levels
  double total_s = 0.0;     // all of load_gltf, from the start of parsing (the above included)
};

struct GltfScene {
  renderer::SceneDesc desc;    // meshes and materials; the sun and sky are left at their defaults
  std::vector<GltfCamera> cameras;
  std::size_t skipped_primitives = 0;
  std::vector<std::string> warnings;  // e.g. a missing texture image (the factor alone is used)
  glm::dvec3 bounds_min{0.0}, bounds_max{0.0};  // world-space bounds of all positions (at rest)
  GltfMotion motion;  // the selected animations and what they move (see gltf_motion.h)
  GltfLoadTimes times{};
};

GltfScene load_gltf(const std::filesystem::path& file, const GltfOptions& options = {});

// The file name's extension in lower case (".glb"), and whether it names a glTF file (.gltf or .glb).
std::string lower_extension(const std::filesystem::path& file);
inline bool is_gltf_file(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  return ext == ".gltf" || ext == ".glb";
}

// Moves `g`'s meshes, instances, materials, textures and lights into `desc` (indices shifted).
void append_scene(renderer::SceneDesc& desc, renderer::SceneDesc g);

}  // namespace scenes
