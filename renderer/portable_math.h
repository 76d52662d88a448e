// renderer/portable_math.h: maths for the pixel path that gives the same bits on every x86-64
// CPU and is cheaper than libm for the cases sampling needs.
//
//   float s, c;
//   renderer::sincos_turns(u, s, c);   // sin and cos of 2 pi u
//
// Built from +, -, x, floor and conversions only (the project compiles with -ffp-contract=off,
// so no fused multiply-adds): no CPU-dispatched library code (glibc picks FMA or AVX2 variants
// of sinf, cosf, powf at run time, whose last bits may differ between machines).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace renderer {

// sin(2 pi u) and cos(2 pi u) for finite u (any range; exact period 1 in u, so 0.25 gives
// exactly (1, 0)). Reduced to an octant of the turn by u alone, then degree-9 / degree-10
// Taylor polynomials on [0, pi / 4]: absolute error below 3e-7, about 4 float steps at 1
// (tested against double).
inline void sincos_turns(float u, float& s, float& c) {
  u -= std::floor(u);
  const float x = u * 8.0f;  // exact: a power of two
  int octant = static_cast<int>(x);
  float g = x - static_cast<float>(octant);  // position within the octant, [0, 1)
  octant &= 7;                               // u just below 1 can round x to 8
  const bool odd = (octant & 1) != 0;
  if (odd) g = 1.0f - g;  // measured back from the octant's upper end, a multiple of pi / 2
  const float t = g * 0.785398163397448f, t2 = t * t;
  const float sn = t * (1.0f + t2 * (-1.0f / 6.0f + t2 * (1.0f / 120.0f + t2 * (-1.0f / 5040.0f + t2 * (1.0f / 362880.0f)))));
  const float cs = 1.0f + t2 * (-0.5f + t2 * (1.0f / 24.0f + t2 * (-1.0f / 720.0f + t2 * (1.0f / 40320.0f + t2 * (-1.0f / 3628800.0f)))));
  // The angle is k pi / 2 + t (even octants) or k pi / 2 - t (odd ones).
  const int k = ((octant + (odd ? 1 : 0)) >> 1) & 3;
  const float st = odd ? -sn : sn;
  switch (k) {
    case 0: s = st, c = cs; break;
    case 1: s = cs, c = -st; break;
    case 2: s = -st, c = -cs; break;
    default: s = -cs, c = st; break;
  }
}

// std::nextafter(x, +inf) and std::nextafter(x, -inf), bit for bit (zeros step to the smallest
// denormal of the direction, infinities towards the finite side stay finite, NaN stays NaN),
// inline on the float's bits, as libm does out of line (so also with denormals flushed).
inline float next_float_up(float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  const std::uint32_t magnitude = bits & 0x7fffffffu;
  if (magnitude > 0x7f800000u || bits == 0x7f800000u) return x;  // NaN or +inf
  if (magnitude == 0u) return std::numeric_limits<float>::denorm_min();
  return std::bit_cast<float>((bits & 0x80000000u) != 0u ? bits - 1u : bits + 1u);
}
inline float next_float_down(float x) { return -next_float_up(-x); }

}  // namespace renderer
