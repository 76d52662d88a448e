// animation/image_morph.h: image morphing by a 2D FFD (techniques.md section 5, last bullet).
//
//   animation::ImageMorph morph(start_lattice, end_lattice);     // both over A's pixel rectangle
//   animation::Ffd2d lt = morph.lattice_at(t);                   // C(t) = (1 - t) C_init + t C_end
//   for (int y = 0; y < h; ++y) morph.render_row(lt, t, y, a, b, row_out);   // rows are independent
//
// Pixels are pulled: the output pixel centre x = (i + 0.5, j + 0.5) (pixel coordinates, (0, 0) the
// image's top-left corner, y down) is inverted through the in-between lattice, F_t(s) = x; the
// colour is the cross-dissolve (1 - t) A(F_init(s)) + t B(F_end(s)), every channel alike.
// Samples are bilinear between pixel centres (clamped to the edge pixels inside the image);
// a sample position within 1e-6 pixel of a pixel centre takes that pixel exactly, so identity
// lattices give the exact cross-dissolve and t = 0 / t = 1 reproduce A / B.
// Outside the images: a source position outside [0, W] x [0, H] samples 0 in every channel
// (transparent black, premultiplied), and an output pixel whose inversion fails (not covered by
// F_t([0, 1]^2), or no convergence; see Ffd2d::invert) is 0 in every channel. Callers give the
// images an alpha channel (constant 1 where the files have none) so that alpha shows coverage.
// Pure and thread-safe: rows may be rendered in parallel, in any order, with identical results
// (each row starts its Newton chain afresh, left to right, from the previous pixel's solution).
#pragma once

#include "animation/ffd2d.h"

#include <span>

namespace animation {

// An interleaved float image, row-major with the top row first: pixel (x, y) channel c at
// pixels[(y * width + x) * channels + c]. Not owning.
struct ImageView {
  int width = 0, height = 0, channels = 0;
  std::span<const float> pixels{};
};

struct MorphRowStats {
  int failed = 0;     // output pixels whose inversion failed (written as 0)
  int outside_a = 0;  // pixels whose A sample lay outside A (A contributes 0)
  int outside_b = 0;  // the same for B
};

class ImageMorph {
 public:
  // start and end must have the same degrees (see compatible()); otherwise every row fails.
  ImageMorph(Ffd2d start, Ffd2d end);
  static bool compatible(const Ffd2d& a, const Ffd2d& b) { return a.degree_s() == b.degree_s() && a.degree_t() == b.degree_t(); }

  const Ffd2d& start() const { return start_; }
  const Ffd2d& end() const { return end_; }
  // The lattice of the in-between at t in [0, 1] (any t is accepted: extrapolates).
  Ffd2d lattice_at(double t) const { return Ffd2d::lerp(start_, end_, t); }

  // Row y (0 <= y < a.height) of the in-between at time t, lattice_t = lattice_at(t). a and b
  // must have equal sizes and channel counts (1 to 64); out holds a.width * a.channels floats. The colour
  // weight is t itself (ease the t you pass for another schedule).
  MorphRowStats render_row(const Ffd2d& lattice_t, double t, int y, const ImageView& a, const ImageView& b,
                           std::span<float> out) const;

 private:
  Ffd2d start_, end_;
};

}  // namespace animation
