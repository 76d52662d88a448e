// scenes/framing_variant.h: framing variants of a shot, as `flythrough compare --framing` names
// them: the shot with its camera.look / camera.up replaced, everything else shared.
//
//   auto variants = scenes::parse_framing_list("focus,secant:2.5,tangent+rmf", shot);  // throws
//   for (auto& v : variants) { animation::RigSpec rig = shot.camera; v.apply(rig); ... }
//
// Syntax of one variant: VIEW[:PARAM][+UP]
//   VIEW  shot       the shot's own camera.look (and, without +UP, its camera.up)
//         focus      look at the shot's focus target (fixed or target_path) when the shot's look
//                    is focus, at its first subject when it is compose, else at the centre of
//                    the scene's bounds (needs_scene_centre)
//         secant     look PARAM metres of arc length ahead (> 0); default: the shot's ahead when
//                    its look is secant, else 5% of the path length
//         tangent    look along the direction of travel
//         compose    screen composition (look mode compose): without PARAM, the shot's own
//                    subjects when its look is compose; else one subject at X/Y (default
//                    -1/3/1/3, the upper-left thirds point; X, Y in [-1, 1]): the shot's first
//                    subject, or its focus target, else the scene's centre (needs_scene_centre)
//   UP    (omitted)  the shot's camera.up
//         world      the shot's up vector (camera.up.vector, default +y): zero roll
//         curve      the shot's up curve (only when the shot has one); `up-curve` is the same
//         frenet     the path's Frenet normal
//         rmf        the rotation-minimising frame, started from the up vector
//         shot       the shot's camera.up
// Only secant and compose take a PARAM. On a toric path (no arc length, no curve derivatives)
// secant, +frenet and +rmf are refused. A shot whose look is keys ignores the up, so `shot+UP`
// is refused for it. Errors are InputError("--framing", VARIANT, what was expected), e.g.
// "--framing: secant:x: expected secant:METRES with METRES > 0".
#pragma once

#include "animation/camera_rig.h"
#include "scenes/shot.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scenes {

struct FramingVariant {
  std::string name;  // as given on the command line
  animation::LookSpec look;
  animation::UpSpec up;
  bool needs_scene_centre = false;  // focus without a shot focus target: set look.target to it

  // Replaces rig.look and rig.up by this variant's.
  void apply(animation::RigSpec& rig) const {
    rig.look = look;
    rig.up = up;
  }
};

// Parses one variant for `shot` (see above). Throws InputError.
FramingVariant parse_framing_variant(const std::string& text, const Shot& shot);

// Parses a comma-separated list of variants; empty entries and repeated names are errors.
std::vector<FramingVariant> parse_framing_list(const std::string& list, const Shot& shot);

// World-space bounds of everything drawn in `desc` (meshes that are not prototypes, and the
// instances of prototypes): [lo, hi], or nullopt for an empty scene.
std::optional<std::pair<glm::dvec3, glm::dvec3>> scene_bounds(const renderer::SceneDesc& desc);
// Centre of scene_bounds; the origin for an empty scene.
glm::dvec3 scene_centre(const renderer::SceneDesc& desc);

// A file-name-safe form of a variant name: characters other than letters, digits, '.', '-' and
// '_' become '_' ("tangent+rmf" -> "tangent_rmf", "secant:2.5" -> "secant_2.5").
std::string variant_file_stem(const std::string& name);

}  // namespace scenes
