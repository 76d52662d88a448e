// renderer/portable_math.h: maths for the pixel path that gives the same bits on every x86-64
// CPU and is cheaper than libm for the cases sampling needs.
//
//   float s, c;
//   renderer::sincos_turns(u, s, c);   // sin and cos of 2 pi u
//   renderer::sincos_turns4(u4, s4, c4);  // the same for 4 values at once (SSE2), bit for bit
//   renderer::floor_exact(x);            // std::floor(x) inline, bit for bit
//
// Built from +, -, x, floor and conversions only (the project compiles with -ffp-contract=off,
// so no fused multiply-adds): no CPU-dispatched library code (glibc picks FMA or AVX2 variants
// of sinf, cosf, powf at run time, whose last bits may differ between machines).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace renderer {

// std::floor(x), bit for bit (the sign of -0 kept; values of 2^23 and more, infinities and NaN
// returned as they are), inline: truncation, stepped down where it rounded a negative up. On
// the SSE2 baseline std::floor is a call into libm (roundss needs SSE4.1).
inline float floor_exact(float x) {
  if (!(std::abs(x) < 8388608.0f)) return x;  // already integral, or not finite
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  return std::copysign(t > x ? t - 1.0f : t, x);  // floor's sign is always x's
}

// sin(2 pi u) and cos(2 pi u) for finite u (any range; exact period 1 in u, so 0.25 gives
// exactly (1, 0)). Reduced to an octant of the turn by u alone, then degree-9 / degree-10
// Taylor polynomials on [0, pi / 4]: absolute error below 3e-7, about 4 float steps at 1
// (tested against double).
inline void sincos_turns(float u, float& s, float& c) {
  u -= floor_exact(u);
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

// sincos_turns of u[0..3] into s[0..3], c[0..3], bit for bit: the same operations in the same
// order in SSE2's four lanes (IEEE single precision, no fused operations, so every lane rounds
// as the scalar code does); the octant's branches become selects. Scalar where SSE2 is missing.
inline void sincos_turns4(const float* u, float* s, float* c) {
#if defined(__SSE2__)
  const __m128 one = _mm_set1_ps(1.0f), sign = _mm_set1_ps(-0.0f);
  __m128 x = _mm_loadu_ps(u);
  // floor(x) as std::floor gives it: truncation stepped down for negatives, the sign of -0
  // kept, and values of 2^23 and more already integral.
  const __m128 t = _mm_cvtepi32_ps(_mm_cvttps_epi32(x));
  __m128 fl = _mm_or_ps(_mm_sub_ps(t, _mm_and_ps(_mm_cmpgt_ps(t, x), one)), _mm_and_ps(x, sign));
  const __m128 big = _mm_cmpge_ps(_mm_andnot_ps(sign, x), _mm_set1_ps(8388608.0f));
  fl = _mm_or_ps(_mm_and_ps(big, x), _mm_andnot_ps(big, fl));
  x = _mm_mul_ps(_mm_sub_ps(x, fl), _mm_set1_ps(8.0f));
  __m128i octant = _mm_cvttps_epi32(x);
  __m128 g = _mm_sub_ps(x, _mm_cvtepi32_ps(octant));
  octant = _mm_and_si128(octant, _mm_set1_epi32(7));
  const __m128i odd_bit = _mm_and_si128(octant, _mm_set1_epi32(1));
  const __m128 odd = _mm_castsi128_ps(_mm_cmpeq_epi32(odd_bit, _mm_set1_epi32(1)));
  g = _mm_or_ps(_mm_and_ps(odd, _mm_sub_ps(one, g)), _mm_andnot_ps(odd, g));
  const __m128 tt = _mm_mul_ps(g, _mm_set1_ps(0.785398163397448f)), t2 = _mm_mul_ps(tt, tt);
  auto step = [&](__m128 acc, float k) { return _mm_add_ps(_mm_set1_ps(k), _mm_mul_ps(t2, acc)); };
  const __m128 sn = _mm_mul_ps(tt, step(step(step(step(_mm_set1_ps(1.0f / 362880.0f), -1.0f / 5040.0f), 1.0f / 120.0f), -1.0f / 6.0f), 1.0f));
  const __m128 cs = step(step(step(step(step(_mm_set1_ps(-1.0f / 3628800.0f), 1.0f / 40320.0f), -1.0f / 720.0f), 1.0f / 24.0f), -0.5f), 1.0f);
  const __m128 st = _mm_xor_ps(sn, _mm_and_ps(odd, sign));
  const __m128i k = _mm_and_si128(_mm_srli_epi32(_mm_add_epi32(octant, odd_bit), 1), _mm_set1_epi32(3));
  // k = 0: (st, cs); 1: (cs, -st); 2: (-st, -cs); 3: (-cs, st).
  const __m128 swap = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(k, _mm_set1_epi32(1)), _mm_set1_epi32(1)));
  const __m128 high = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(k, _mm_set1_epi32(2)), _mm_set1_epi32(2)));
  const __m128 a = _mm_or_ps(_mm_and_ps(swap, cs), _mm_andnot_ps(swap, st));
  const __m128 b = _mm_or_ps(_mm_and_ps(swap, st), _mm_andnot_ps(swap, cs));
  _mm_storeu_ps(s, _mm_xor_ps(a, _mm_and_ps(high, sign)));
  _mm_storeu_ps(c, _mm_xor_ps(b, _mm_and_ps(_mm_xor_ps(high, swap), sign)));
#else
  for (int i = 0; i < 4; ++i) sincos_turns(u[i], s[i], c[i]);
#endif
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

// x[k] one float step towards n[k]'s sign for k < 3: next_float_up where n[k] > 0,
// next_float_down where n[k] < 0, x[k] itself where n[k] is 0 or NaN; bit for bit, in SSE2's
// lanes without branches (the signs of a hit's normal are random: branches on them mispredict).
inline void next_float_along3(const float* x, const float* n, float* out) {
#if defined(__SSE2__)
  const __m128i xb = _mm_castps_si128(_mm_setr_ps(x[0], x[1], x[2], 0.0f));
  const __m128 nv = _mm_setr_ps(n[0], n[1], n[2], 0.0f);
  const __m128i pos = _mm_castps_si128(_mm_cmpgt_ps(nv, _mm_setzero_ps())), neg = _mm_castps_si128(_mm_cmplt_ps(nv, _mm_setzero_ps()));
  auto select = [](__m128i mask, __m128i a, __m128i b) { return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b)); };
  // Down is up of -x, negated: flip the sign bit where n < 0, step up, flip back.
  const __m128i flip = _mm_and_si128(neg, _mm_set1_epi32(static_cast<int>(0x80000000u)));
  const __m128i v = _mm_xor_si128(xb, flip);
  const __m128i magnitude = _mm_and_si128(v, _mm_set1_epi32(0x7fffffff));
  const __m128i keep = _mm_or_si128(_mm_cmpgt_epi32(magnitude, _mm_set1_epi32(0x7f800000)), _mm_cmpeq_epi32(v, _mm_set1_epi32(0x7f800000)));
  __m128i up = _mm_add_epi32(v, _mm_or_si128(_mm_srai_epi32(v, 31), _mm_set1_epi32(1)));  // +1, or -1 when negative
  up = select(_mm_cmpeq_epi32(magnitude, _mm_setzero_si128()), _mm_set1_epi32(1), up);   // zeros: the smallest denormal
  up = _mm_xor_si128(select(keep, v, up), flip);                                          // NaN and +inf stay
  alignas(16) float r[4];
  _mm_store_ps(r, _mm_castsi128_ps(select(_mm_or_si128(pos, neg), up, xb)));
  out[0] = r[0], out[1] = r[1], out[2] = r[2];
#else
  for (int k = 0; k < 3; ++k) out[k] = n[k] > 0.0f ? next_float_up(x[k]) : n[k] < 0.0f ? next_float_down(x[k]) : x[k];
#endif
}

}  // namespace renderer
