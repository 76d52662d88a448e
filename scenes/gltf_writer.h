// scenes/gltf_writer.h: a renderer::SceneDesc and a camera written as glTF 2.0 (tinygltf's
// writer), so that what the renderer sees can be inspected in Blender or any glTF viewer.
//
//   scenes::ExportCamera cam{.position = pose.position, .orientation = pose.orientation,
//                            .fov_y_rad = pose.fov_y_rad, .aspect = 16.0 / 9.0};
//   scenes::write_gltf("out/scene.glb", desc, cam, nullptr);   // .glb binary, .gltf text
//
// What is written (one self-contained file: buffers and images embedded; atomic):
// - Every drawn mesh in world space on its own node with the identity transform: meshes that
//   are not prototypes as they are, and every Instance baked through its transform (positions;
//   normals by the inverse transpose; tangents by the linear part, handedness and winding
//   flipped by a mirroring transform). Attributes POSITION (with min / max), NORMAL (when the
//   mesh has normals; zero or non-finite ones replaced by the area-weighted face normal), TANGENT,
//   TEXCOORD_0 / TEXCOORD_1 (when present, or written by a pattern bake), COLOR_0, indices as
//   UNSIGNED_INT; mode TRIANGLES. Points and lines are written as POINTS / LINES (POSITION,
//   COLOR_0, segment indices). Meshes without triangles, points or segments are skipped. Node
//   names: the mesh name (instances "NAME#k").
// - Materials (doubleSided as Material::double_sided): base colour factor (with
//   base_alpha), metallic, roughness, emissive (a radiance above 1 is written as the factor
//   divided by its largest component with KHR_materials_emissive_strength), alpha mode and
//   cutoff, and every texture map (base colour, metallic-roughness, normal with scale,
//   occlusion with strength, emissive) with its uv set and KHR_texture_transform (offset,
//   rotation, scale of the loader's convention; a shear, which glTF cannot express, is dropped).
//   Textures are embedded as 8-bit PNG of the full-resolution texels (sRGB for base colour and
//   emissive, linear for the others; RGB when every alpha is 1), with their wrap modes.
//   The layers of glTF's PBR extensions are written where they differ from the defaults:
//   KHR_materials_ior, _transmission, _volume, _clearcoat, _sheen and _specular (a specular
//   weight other than 1, e.g. the built-in scenes' Lambert surfaces, is written so that the
//   file renders alike). The sky is not written.
// - Procedural patterns (renderer::Pattern grid / windows), which glTF cannot express, are baked
//   by scenes::PatternBaker (scenes/pattern_bake.h; the rules are there) on every mesh of the
//   material once it is in world space (instances included): the material gets base colour
//   factor (1, 1, 1, base_alpha) and one sRGB PNG base colour texture holding the pattern's
//   colours (shared by all its meshes), on the uv set its other maps leave free (TEXCOORD_0
//   unless they read it). kGrid: uv = ((x, z) - offset) / scale, one grid period per tile,
//   REPEAT; vertices unchanged. kWindows: faces cut at the window cells (more vertices and
//   triangles: every piece has its own vertices), each cell mapped onto its tile of an atlas of
//   one window cell per glass brightness (v down the image as y goes up), roofs, floors and the
//   ground floor onto a base-colour tile, CLAMP. A patterned material that also has a base
//   colour texture, or whose maps read both uv sets, is written with its base colour alone.
// - Lights: every renderer::Light as KHR_lights_punctual (colour = intensity / its largest
//   component, intensity = that component), and the sun, when its irradiance is not zero, as a
//   directional light named "sun". A light node's -z axis points along the light's direction.
// - The camera on a node named camera.name at camera.position with camera.orientation
//   (camera-to-world; the camera looks down its -z axis, as ours): perspective (yfov, aspectRatio,
//   znear, zfar) or, when ortho_height > 0, orthographic (ymag = ortho_height / 2, xmag = ymag x
//   aspect). zfar covers the whole scene seen from the camera.
// - With `animation`, a glTF animation "camera" with LINEAR translation and rotation samplers
//   on the camera node, one key per sample (times in seconds; quaternions made sign-continuous
//   so that every step takes the short arc).
// Errors: InputError (file, "", ...) for a file name that is neither .glb nor .gltf;
// renderer::Error for inconsistent animation samples (different counts, no sample, times not
// strictly increasing as 32-bit floats, non-finite values), a texture that cannot be encoded, a
// window pattern too fine to bake (see pattern_bake.h), or a failed write (nothing is left
// under the final name).
#pragma once

#include "renderer/scene_desc.h"
#include "portable/constants.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace scenes {

struct ExportCamera {
  glm::dvec3 position{0.0};                    // world space, metres
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // camera-to-world (normalised when written)
  double fov_y_rad = constants::kDefaultFovYRad;      // perspective: vertical field of view (50 degrees)
  double aspect = 16.0 / 9.0;                  // width / height
  double ortho_height = 0.0;                   // > 0: orthographic, metres seen bottom to top
  double znear = 0.05;                         // metres, > 0
  std::string name = "camera";                 // of the camera node and the camera
};

// The camera path sampled per frame: times in seconds, strictly increasing; one position and
// one camera-to-world orientation per time.
struct CameraSamples {
  std::vector<double> times;
  std::vector<glm::dvec3> positions;
  std::vector<glm::dquat> orientations;
};

// Writes `scene` and `camera` (and, when `animation` is not null, the camera animation) to
// `file`: binary glTF for ".glb", JSON with data URIs for ".gltf" (case-insensitive). The
// parent directory must exist. See the header comment for what is written and the errors.
void write_gltf(const std::filesystem::path& file, const renderer::SceneDesc& scene, const ExportCamera& camera,
                const CameraSamples* animation);

}  // namespace scenes
