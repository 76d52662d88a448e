// scenes/deform_parse.h: the shot file's `deform` block -> deformer specs and blendshape entries.
//
//   const JsonObject root(doc, "", file);
//   std::vector<scenes::DeformEntry> d = scenes::parse_deform(root);   // throws InputError
//
// `deform` is a list applied in order, in world space, every frame (docs/shot-format.md).
// Each entry: `type` (twist | taper | bend | ffd | blend), `target` (a node or mesh name, or
// "*" for all geometry; blend needs one name), and the type's keys below. Any number may
// instead be keys [[t, value], ...] (t in seconds >= 0, strictly increasing; Catmull-Rom over
// time, clamped outside the keys), except box corners, axes, degrees, indices and profile points.
//   box        [[xmin, ymin, zmin], [xmax, ymax, zmax]], min <= max per axis (equal: a flat
//              axis); or "per-node" (extension: with several target nodes, each node's own rest
//              bounds). Default: the target's world bounds at rest.
//   twist      axis (x | y | z, default y), angle_deg (required).
//   taper      axis (default y), profile: quadratic (default; amount, default 1: r = 1 + amount
//              (1 - u^2), the classic 2 - u^2) | linear (end_scale, required) | keyed (extension:
//              points [[u, r], ...], >= 2, u strictly increasing).
//   bend       axis (default y), toward (default x, or y when axis is x; not the axis),
//              angle_deg (total bend, the min end fixed) or angle_range_deg [phi_min, phi_max]
//              (extension: the angle range of the classic bend), neutral (extension: normalised
//              coordinate of the neutral line along toward, default 0 = the box centre).
//   ffd        degree [l, m, n] (integers in [1, 16], default [3, 3, 3]), offsets [{index
//              [i, j, k] (0 <= i <= l, ...; distinct), delta [dx, dy, dz] (world units; each
//              number may be keys, or the whole delta keys [[t, [dx, dy, dz]], ...])}, ...].
//   blend      shapes [glTF morph target index, ...] (distinct, >= 0), weights [[t, [w, ...]],
//              ...] (one weight per shape; spline per component) or a constant [w, ...].
// Every violation is an InputError naming the JSON pointer (/deform/2/angle_deg/1/0 ...).
#pragma once

#include "animation/blend.h"
#include "animation/deform.h"

#include <string>
#include <vector>

namespace scenes {

class JsonObject;

struct DeformEntry {
  std::string target{};     // node or mesh name; "*" = all geometry (deformers only)
  std::string where{};      // JSON pointer of the entry ("/deform/2"), for later messages
  bool is_blend = false;
  animation::DeformSpec spec{};       // twist, taper, bend, ffd (is_blend false)
  std::vector<int> shapes{};          // blend: morph target indices of the target's mesh
  animation::WeightTrack weights{};   // blend: one weight per shape over time
};

// Parses root[key] (an array) when present; an absent key gives no entries.
std::vector<DeformEntry> parse_deform(const JsonObject& root, const std::string& key = "deform");

}  // namespace scenes
