// renderer/scene_desc.h: what the renderer draws, as plain values (no Embree types).
//
//   renderer::SceneDesc d;
//   d.materials.push_back({.base_color = {0.8f, 0.8f, 0.8f}});
//   d.meshes.push_back({.positions = ..., .triangles = ..., .material = 0});
//
// World units are metres, +y up. Colours are linear Rec.709; radiance in arbitrary but
// consistent units (a sky of radiance 1 lights a white floor to 1).
#pragma once

#include "renderer/texture.h"

#include <glm/vec2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace renderer {

// Procedural patterns modulate the base colour from the world-space hit point.
enum class Pattern : std::uint8_t {
  kSolid,    // base_color everywhere
  kGrid,     // lines of secondary_color, `line_width` wide, every `scale` metres in x and z
  kWindows,  // on vertical faces: windows of secondary_color on a `scale` x `scale_y` grid
};

// A material's use of one texture: which image, which uv set of the mesh, and the affine uv
// transform of glTF's KHR_texture_transform, uv' = transform x (u, v, 1) (column vectors;
// identity by default). The MIP footprint follows the transformed uvs.
struct TextureRef {
  int texture = -1;  // index into SceneDesc::textures; -1 (or out of range): no texture
  int uv = 0;        // 0: Mesh::uv0, 1: Mesh::uv1
  glm::mat3 transform{1.0f};

  glm::vec2 apply(const glm::vec2& uv_in) const { return glm::vec2(transform * glm::vec3(uv_in, 1.0f)); }
  // A uv difference (derivative) through the linear part only.
  glm::vec2 apply_delta(const glm::vec2& d) const { return glm::vec2(transform * glm::vec3(d, 0.0f)); }
};

struct Material {
  glm::vec3 base_color{0.8f, 0.8f, 0.8f};  // albedo in [0, 1]
  Pattern pattern = Pattern::kSolid;
  glm::vec3 secondary_color{0.1f, 0.1f, 0.1f};
  float scale = 1.0f;       // metres
  float scale_y = 1.0f;     // metres (kWindows storey height)
  float line_width = 0.1f;  // metres (kGrid), or window fraction of a cell (kWindows)
  float offset = 0.0f;      // metres: kGrid lines sit at x, z = offset + k * scale
  // Base colour texture (alpha: coverage), multiplied with base_color.
  TextureRef base_color_map{};
  // Used by the `path` integrator (see shading.h); the defaults make a pure Lambert surface.
  float metallic = 0.0f;   // [0, 1]
  float roughness = 1.0f;  // [0, 1], GGX alpha = roughness^2
  float specular = 0.0f;   // [0, 1], dielectric reflectance scale (glTF materials: 1)
  // Further glTF maps:
  TextureRef metallic_roughness_map{};  // G: roughness, B: metallic (linear)
  TextureRef normal_map{};              // tangent-space normal map (see Mesh::tangents)
  float normal_scale = 1.0f;
  TextureRef occlusion_map{};           // R: ambient occlusion (linear)
  float occlusion_strength = 1.0f;
  glm::vec3 emissive{0.0f};           // radiance (factor x strength)
  TextureRef emissive_map{};            // sRGB, multiplies `emissive`
  // Coverage (glTF alpha modes): alpha = base_alpha x the base colour texture's alpha.
  // kMask: surfaces with alpha < alpha_cutoff are not hit; kBlend: a ray passes with
  // probability 1 - alpha (stochastic transparency, a hash of the ray and triangle: deterministic).
  enum class Alpha : std::uint8_t { kOpaque, kMask, kBlend } alpha_mode = Alpha::kOpaque;
  float base_alpha = 1.0f;
  float alpha_cutoff = 0.5f;
  // Layers of glTF's PBR extensions (path integrator; see shading.h for the model and for what
  // `direct` and `preview` approximate). Defaults leave a material as above.
  glm::vec3 specular_color{1.0f};  // KHR_materials_specular: dielectric F0 tint (F0 = min(f0(ior) x colour, 1) x specular)
  TextureRef specular_map{};       // A: specular weight
  TextureRef specular_color_map{};  // RGB (sRGB): specular colour
  float ior = 1.5f;                // KHR_materials_ior, >= 1 (1: no reflection, no refraction)
  float transmission = 0.0f;       // KHR_materials_transmission, [0, 1]: the dielectric part that transmits
  TextureRef transmission_map{};   // R
  // KHR_materials_volume: thickness 0 is thin-walled (light passes straight through, tinted by
  // base colour); > 0 refracts into a closed volume absorbing sigma = -ln(colour) / distance per
  // metre (Beer-Lambert; attenuation_distance infinite: clear).
  float thickness = 0.0f;
  TextureRef thickness_map{};      // G, multiplies `thickness`
  glm::vec3 attenuation_color{1.0f};
  float attenuation_distance = 0.0f;  // metres; 0: infinite (no absorption)
  float clearcoat = 0.0f;             // KHR_materials_clearcoat: weight of a GGX coat (ior 1.5) over everything
  TextureRef clearcoat_map{};         // R
  float clearcoat_roughness = 0.0f;
  TextureRef clearcoat_roughness_map{};  // G
  TextureRef clearcoat_normal_map{};     // the coat's own normal map (else the interpolated vertex normal)
  glm::vec3 sheen_color{0.0f};        // KHR_materials_sheen: Charlie sheen over the base (0: none)
  TextureRef sheen_color_map{};       // RGB (sRGB)
  float sheen_roughness = 0.0f;
  TextureRef sheen_roughness_map{};   // A
  // false: back faces are not hit by any ray (camera, shadow, bounce): glTF's doubleSided false.
  // The front is the side from which a triangle's stored vertices run counter-clockwise, in the
  // mesh's own space (object space for prototypes: an instance's mirroring transform keeps
  // the front, as glTF's determinant rule says; baked meshes were re-wound by the loader).
  bool double_sided = true;

  // Every texture reference of the material (e.g. to shift texture indices when scenes merge).
  std::array<TextureRef*, 14> maps() {
    return {&base_color_map, &metallic_roughness_map, &normal_map, &occlusion_map, &emissive_map, &specular_map, &specular_color_map,
            &transmission_map, &thickness_map, &clearcoat_map, &clearcoat_roughness_map, &sheen_color_map, &sheen_roughness_map, &clearcoat_normal_map};
  }
};

// A triangle mesh in world space. normals are optional (empty: flat shading from the geometric
// normal); when given they have one entry per position. Triangles index positions.
struct Mesh {
  // What it draws: triangles, or glTF points and lines as Embree ray-facing discs and flat
  // linear curves `width_px` pixels across at each frame's camera (RayScene::face). Points
  // draw every position, lines every `segments` pair; both are shaded by base colour x
  // COLOR_0 (and emission) with a normal facing the ray, never culled or alpha-tested, and
  // are baked in world space (no prototypes, no deformers).
  enum class Kind : std::uint8_t { kTriangles, kPoints, kLines } kind = Kind::kTriangles;
  std::vector<glm::uvec2> segments;  // kLines: position index pairs
  float width_px = 1.0f;             // kPoints / kLines: diameter on screen, pixels (> 0)
  std::string name;
  std::string node;  // the scene node it belongs to (glTF node name, else "nodes[i]"), may be empty
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::uvec3> triangles;
  std::vector<glm::vec2> uv0, uv1;  // texture coordinates per position (optional)
  // Vertex colours (glTF COLOR_0), linear RGBA per position (optional): multiply the base
  // colour (rgb) and its alpha (a) in every integrator and the albedo AOV.
  std::vector<glm::vec4> colors;
  // Tangent frame for normal maps (optional; one per position when given): xyz the unit
  // tangent along +u of the normal map's uv set, w = +-1 the handedness, bitangent =
  // w x cross(normal, tangent), pointing up the normal map's image (towards -v; glTF's TANGENT
  // convention, in which a normal map's green channel points up the image). Empty: normal maps use each
  // triangle's tangent frame from its uv derivatives.
  std::vector<glm::vec4> tangents;
  std::uint32_t material = 0;  // index into SceneDesc::materials
  // A prototype is not drawn by itself; its positions and normals are in object space and it
  // appears through SceneDesc::instances (an Embree instance each, sharing one BVH).
  bool prototype = false;
  // Its vertices change between frames (morphs, deformers): built for refitting (see
  // RayScene::commit). Static meshes are never touched after the first build.
  bool dynamic = false;
  // Motion blur (SceneDesc::motion_steps > 1, dynamic triangle meshes only): the positions and
  // normals at each time step across the shutter (RayScene::set_mesh_motion; empty until set).
  // Between steps they are interpolated linearly, as Embree does; `positions` stays the state
  // at the frame's own time (refit rule, export).
  std::vector<std::vector<glm::vec3>> step_positions{}, step_normals{};
};

// One placement of a prototype mesh: world = transform x object (affine, column vectors).
struct Instance {
  std::uint32_t mesh = 0;  // index of a prototype in SceneDesc::meshes
  glm::mat4 transform{1.0f};
  bool dynamic = false;    // its transform changes between frames
  // Motion blur (SceneDesc::motion_steps > 1, dynamic instances only): the transform at each
  // time step across the shutter, interpolated linearly element by element between steps (as
  // Embree does: fast rotations need more steps). Empty until RayScene::set_instance_motion.
  std::vector<glm::mat4> step_transforms{};
};

// A distant sun: `direction` points from the scene towards the sun (need not be unit length);
// `irradiance` is the illuminance it gives a surface facing it; `angular_radius_rad` > 0 gives
// soft shadows.
struct Sun {
  glm::vec3 direction{0.4f, 0.8f, 0.3f};
  glm::vec3 irradiance{3.0f, 2.85f, 2.6f};
  float angular_radius_rad = 0.00465f;  // the real sun's
};

// The sky. kAnalytic: radiance blends from `horizon` to `zenith` with elevation, `ground`
// below the horizon, plus a glow around the sun. kConstant: `constant` in every direction.
// kEnvironment: an equirectangular (latitude-longitude) map, +y up, the image's centre column
// looking down -z, u growing towards +x; radiance = texel x intensity.
struct Sky {
  enum class Type : std::uint8_t { kAnalytic, kConstant, kEnvironment } type = Type::kAnalytic;
  glm::vec3 zenith{0.25f, 0.45f, 0.85f};
  glm::vec3 horizon{0.75f, 0.85f, 0.95f};
  glm::vec3 ground{0.35f, 0.33f, 0.30f};
  glm::vec3 constant{1.0f};                       // kConstant radiance
  std::shared_ptr<const Texture> environment{};   // kEnvironment (shared, immutable)
  float intensity = 1.0f;                         // kEnvironment scale
};

// A punctual light (glTF KHR_lights_punctual). Point and spot: `intensity` in candela (per
// colour channel), falling off with 1 / d^2 and, with range > 0, the glTF window
// clamp(1 - (d / range)^4, 0, 1); spots also fade from full inside `inner_cone` to zero at
// `outer_cone` (half-angles, radians, smoothstep in cos). Directional: `intensity` in lux,
// arriving along `direction`. `direction` is where the light points (spot and directional).
struct Light {
  enum class Type : std::uint8_t { kPoint, kSpot, kDirectional } type = Type::kPoint;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  glm::vec3 intensity{1.0f};
  float range = 0.0f;  // 0: infinite
  float inner_cone = 0.0f, outer_cone = 0.785398f;
};

struct SceneDesc {
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Light> lights;  // lit in addition to the sun (whose irradiance may be zero)
  std::vector<Material> materials;  // at least one when meshes reference index 0
  std::vector<Texture> textures;
  Sun sun;
  Sky sky;
  // Embree time steps of dynamic meshes and instances across the camera shutter, in [1, 129]:
  // step k at shutter fraction k / (motion_steps - 1), ray time s in [0, 1] between them. 1: no
  // geometry motion blur (static geometry never moves within a frame).
  int motion_steps = 1;

  // Triangles drawn: meshes that are not prototypes, plus each instance's prototype.
  std::size_t triangle_count() const {
    std::size_t n = 0;
    for (const auto& m : meshes) n += m.prototype ? 0 : m.triangles.size();
    for (const auto& i : instances) n += i.mesh < meshes.size() ? meshes[i.mesh].triangles.size() : 0;
    return n;
  }
  // Object ids (AOV id.object minus 1) number the meshes first, then the instances: the mesh
  // index for direct hits, meshes.size() + instance index for instance hits.
};

}  // namespace renderer
