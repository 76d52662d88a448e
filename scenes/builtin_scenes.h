// scenes/builtin_scenes.h: procedural scenes compiled into the program (no data files).
//
//   renderer::SceneDesc city = scenes::builtin_scene("city");   // throws InputError if unknown
//
// "city": a 9 x 9 grid of 24 m blocks with 12 m streets (block centres at multiples of 36 m);
// buildings of varied heights with setbacks and window facades, street trees, a central plaza
// with a 7 m dome (centre (0, 8.5, 0)) in a ring of 16 columns and four spheres on pedestals,
// asphalt streets with lane lines, a late-afternoon sun and a blue sky. About 334k triangles;
// deterministic (a fixed integer hash, no RNG state).
// "tower": a 4 m square, 24.6 m tall tower at the origin (meshes "tower/concrete" and
// "tower/glass", finely subdivided for deformers) on an 80 m paved square ("ground").
#pragma once

#include "renderer/scene_desc.h"

#include <string>
#include <vector>

namespace scenes {

std::vector<std::string> builtin_scene_names();
renderer::SceneDesc builtin_scene(const std::string& name);

// Centre of the city's dome: the default shot's focus target.
inline constexpr float kCityDomeY = 8.5f;

}  // namespace scenes
