// scenes/gltf_compression.h: compressed glTF geometry decoded into plain buffers, for the loader.
//
//   std::optional<LoadPatch> p = scenes::patch_for_tinygltf(bytes, glb, file);
//   ... tinygltf loads p ? p->bytes : bytes (with SetStoreOriginalJSONForExtrasAndExtensions) ...
//   scenes::decompress_gltf(model, p ? *p : LoadPatch{}, file, warnings);
//   ... the loader reads accessors as for any other file ...
//
// EXT_meshopt_compression (and KHR_meshopt_compression, the same JSON): every bufferView with
// the extension is decoded with meshoptimizer (mode ATTRIBUTES, TRIANGLES or INDICES; filter NONE,
// OCTAHEDRAL, QUATERNION or EXPONENTIAL) from its byte range of the source buffer into a new
// buffer that the view then points at (byteOffset 0; byteStride the extension's for
// ATTRIBUTES). Bitstreams are those meshoptimizer 0.18 reads (attributes v0, indices v0 and v1);
// newer ones (KHR_meshopt_compression's later attribute codec, its COLOR filter) are InputErrors.
// KHR_draco_mesh_compression: every TRIANGLES or TRIANGLE_STRIP primitive with the extension is
// decoded with Draco (and becomes TRIANGLES: Draco decodes triangle lists; points and lines are
// left alone, the loader skips them). Its indices (UNSIGNED_INT) and the attributes the extension
// lists get new accessors (copies of the declared ones: componentType, normalized and type as
// glTF says, count the decoded one, byteOffset 0, not sparse) over new buffers and views, and the
// primitive points at them. Attributes the primitive has but the extension does not list are
// left as they are (uncompressed); ones the extension lists that the primitive lacks add a warning.
//
// Both leave `model` as if the file had been written uncompressed; the extension entries they
// decoded are removed. Fallback ("placeholder") buffers without a uri stay empty: a view still
// pointing into one afterwards fails the loader's usual range checks.
//
// Hostile input: every index, offset, length and count is checked (without wrap-around) before
// anything is read or allocated, and meshopt layouts against the rules the decoders assert;
// element counts are bounded by 2^27 and decoded views by 2 GiB. Draco's decoder is given exactly
// its view's checked bytes, and its output is bounded the same way before it is copied.
// Failures are InputError(file, element, what), the element being e.g. "bufferViews[3].extensions.
// EXT_meshopt_compression.count" or "meshes[0].primitives[1].extensions.KHR_draco_mesh_compression".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
class Model;
}

namespace scenes {

// What patch_for_tinygltf() changed so that tinygltf accepts a compressed file.
struct LoadPatch {
  std::string bytes;                     // the whole file (.gltf text or .glb container)
  std::vector<int> placeholder_buffers;  // buffers given a stand-in uri (emptied again by decompress_gltf)
  std::vector<int> draco_indices;        // accessors given a stand-in bufferView (removed again)
};

// tinygltf (built without its own Draco support, whose bounds checks are missing) refuses two
// things that compressed files contain:
//   - a buffer without a uri in a .gltf (in a GLB, buffers 1 and up without one are filled from
//     the binary chunk, and the file is refused when the chunk is shorter): the placeholder
//     buffers of EXT_/KHR_meshopt_compression are such buffers;
//   - a primitive's `indices` accessor without a bufferView: KHR_draco_mesh_compression's are.
// For a file whose extensionsUsed lists one of those extensions, returns the file with each
// placeholder given a one-byte data uri (byteLength 1) and each such index accessor pointed at
// its primitive's Draco bufferView, and which elements were changed; std::nullopt when nothing
// needs changing (or the JSON does not parse: tinygltf reports that). Run after preflight_gltf().
// Throws InputError for an image stored in a placeholder buffer and for a Draco bufferView
// index that does not exist. `bytes` is the whole file, `glb` whether it is a GLB container.
std::optional<LoadPatch> patch_for_tinygltf(std::string_view bytes, bool glb, const std::string& file);

// Decodes the file's compressed views and primitives in place, as described above. Call after
// tinygltf has loaded `model` with SetStoreOriginalJSONForExtrasAndExtensions(true) (the
// extension objects are re-read from their JSON: tinygltf's numbers are 32-bit) and before any
// accessor is read. `patch`: what patch_for_tinygltf() changed (undone here first), or empty.
// Counts that differ from the declared accessors' add a message to `warnings`.
void decompress_gltf(tinygltf::Model& model, const LoadPatch& patch, const std::string& file, std::vector<std::string>& warnings);

}  // namespace scenes
