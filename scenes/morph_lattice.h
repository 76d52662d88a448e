// scenes/morph_lattice.h: the lattice file of `flythrough morph` (JSON) -> two animation::Ffd2d.
//
//   scenes::MorphLattices l = scenes::load_morph_lattices("lattice.json", 640, 360);  // InputError
//   animation::ImageMorph morph(l.start, l.end);
//
// Format (pixels: x to the right, y down, (0, 0) the top-left corner of the image):
//   { "degree": [m, n],                                  // optional, default [3, 3]; 1..16 each
//     "start": { "offsets": [{"index": [i, j], "delta": [dx, dy]}, ...] },
//     "end":   { "points": [[x, y], ...] } }
// Each of "start" and "end" is optional (default: the identity lattice over [0, W] x [0, H])
// and holds at most one of "offsets" (control point (i, j), 0 <= i <= m, 0 <= j <= n, moved from
// its identity position by delta pixels; each index at most once) or "points" (all (m + 1)(n + 1)
// control points in pixels, i fastest: row j = 0, the top of the image, first).
// Every error is an InputError naming the file and the JSON pointer of the bad value
// (e.g. "/end/offsets/2/index/1"): invalid JSON, unknown keys, wrong types, counts and ranges.
#pragma once

#include "animation/ffd2d.h"

#include <filesystem>
#include <string>

namespace scenes {

struct MorphLattices {
  animation::Ffd2d start = animation::Ffd2d::identity(3, 3, {0.0, 0.0}, {1.0, 1.0});
  animation::Ffd2d end = animation::Ffd2d::identity(3, 3, {0.0, 0.0}, {1.0, 1.0});
};

// `text` is the JSON document, `file` its name for messages; width, height >= 1 pixels of the
// images (the identity lattice's rectangle).
MorphLattices parse_morph_lattices(const std::string& text, const std::string& file, int width, int height);
MorphLattices load_morph_lattices(const std::filesystem::path& file, int width, int height);

}  // namespace scenes
