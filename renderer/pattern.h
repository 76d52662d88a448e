// renderer/pattern.h: the base colour of the procedural patterns (scene_desc.h's Pattern) at a
// surface point. Shared by the renderer's shading and the scenes' pattern baking, which must
// give the same colours.
#pragma once

#include "renderer/scene_desc.h"

#include <glm/vec3.hpp>

namespace renderer {

// Base colour at a surface point with world position p and unit shading normal n (patterns
// applied): kSolid the base colour; kGrid lines of line_width every `scale` metres in x and z;
// kWindows, on walls (|n.y| <= 0.5) above the first storey, windows in cells of scale x scale_y
// metres, each window's glass colour varied by a hash of its cell.
glm::vec3 surface_albedo(const Material& m, const glm::vec3& p, const glm::vec3& n);

}  // namespace renderer
