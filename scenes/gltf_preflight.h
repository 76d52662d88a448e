// scenes/gltf_preflight.h: checks on a glTF file's JSON that must pass before tinygltf reads it.
//
// tinygltf trusts some numbers it should not: a negative byteOffset silently reads as 0, and an
// image stored in a bufferView is decoded from `buffer.data + byteOffset` without a range check
// (an out-of-bounds read for a hostile file). preflight_gltf() refuses such files first, with
// the element that is wrong:
//   - buffers[i].byteLength, bufferViews[i].byteOffset / byteLength / byteStride and
//     accessors[i].byteOffset / count / sparse.*.byteOffset are non-negative integers;
//   - every bufferView names an existing buffer and lies inside its declared byteLength (the
//     sum is computed without wrap-around);
//   - images[i].bufferView names an existing bufferView;
//   - asset.version is 2.x and minVersion (where given) 2.0: a later major version is refused,
//     not read by 2.0's rules;
//   - every primitive's material names an existing material (tinygltf keeps the bad index);
//   - cameras follow glTF's ranges: yfov in (0, pi), znear > 0, aspectRatio and zfar > 0,
//     orthographic xmag and ymag non-zero.
// Everything else is left to tinygltf and the loader (scenes/gltf_loader.h).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace scenes {

// The JSON chunk of a GLB container (`bytes` is the whole file). Throws InputError naming
// `file` when the header or the first chunk is malformed or runs past the end of the file.
std::string_view glb_json_chunk(std::string_view bytes, const std::string& file);

// Checks `json` (a .gltf document or a GLB's JSON chunk) as described above. Throws
// InputError(file, "bufferViews[3].byteOffset", ...) on the first violation; syntax errors are
// left for tinygltf to report.
void preflight_gltf(std::string_view json, const std::string& file);

}  // namespace scenes
