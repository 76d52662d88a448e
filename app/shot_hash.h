// app/shot_hash.h: the shot hash, which tells whether frames on disk belong to the shot being
// rendered (render --resume, the overwrite policy, verify).
//
//   std::string h = app::shot_hash(shot_file, shot);   // 64 hex digits
//
// SHA-256 of the compact JSON text (nlohmann::json::dump(): keys sorted, no spaces) of
//   {"format": "flythrough-shot-hash", "version": 1,
//    "shot": the shot file's JSON without its "output" block | "builtin:default" | "model",
//    "output": {"width", "height", "spp", "integrator", "max_bounces", "fps", "aovs", and
//              "portable": true when set}  (effective values, command-line overrides applied),
//    "inputs": [SHA-256 of the bytes of every scene input file, in load order]}
// Inputs: the model file (render MODEL.glb), each scene.files glTF/GLB with the buffers and
// images a .gltf references by relative URI, and scene.sky's environment map. So output.dir,
// output.name, output.frames, thread count and shards never change the hash; any change of the
// camera, the scene, its files or the pixel-affecting output values does. The built-in scenes
// are code: a different program version is recorded in the manifest, not in the hash.
#pragma once

#include "scenes/shot.h"

#include <filesystem>
#include <optional>
#include <string>

namespace app {

// `file`: the shot (.json) or model (.gltf/.glb) given to render, nullopt for the default shot.
// Throws renderer::Error when an input file cannot be read, scenes::InputError for bad JSON.
std::string shot_hash(const std::optional<std::filesystem::path>& file, const scenes::Shot& shot);

}  // namespace app
