// scenes/gltf_coverage.h (internal to scenes/): what the glTF loader implements, and one
// warning for each thing a file uses that it does not.
//
//   if (!extension_implemented(name)) ...            // extensionsRequired: an InputError
//   for (const std::string& w : coverage_warnings(model)) out.warnings.push_back(w);
//
// Warnings, each once per file, naming the first element that uses the feature and how many
// more do:
//   - every extensionsUsed entry (or extension found on a material, mesh or node) not
//     implemented, with what is left out (e.g. KHR_materials_iridescence), and every implemented
//     one that is approximated, with how (e.g. transmission in the direct integrator);
//   - every vertex attribute that is ignored (TEXCOORD_2 and up, COLOR_1 and up, custom
//     "_NAME" attributes, JOINTS_n / WEIGHTS_n of meshes no skinned node uses, anything but
//     POSITION and COLOR_0 on points and lines) and morph-target attributes other than
//     POSITION and NORMAL (any on points and lines);
//   - primitive modes that glTF does not define (skipped).
#pragma once

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace scenes {

bool extension_implemented(const std::string& name);
std::vector<std::string> coverage_warnings(const tinygltf::Model& model);

}  // namespace scenes
