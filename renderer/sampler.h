// renderer/sampler.h: deterministic sample values, a pure function of
// (frame, pixel, sample, dimension). No state, no shared RNG: any thread, tile order, frame
// range or shard gives the same numbers.
//
// Dimensions come in pairs (2k, 2k+1). Within a pixel, sample index i of a pair is point i of
// the first two Sobol dimensions, shuffled and Owen-scrambled by Burley's hash-based nested
// uniform scrambling ("Practical Hash-based Owen Scrambling", JCGT 2020) with a seed from
// (frame, pixel, pair). Any power-of-two prefix of a pixel's samples is a (0, m, 2)-net:
// stratified in every elementary interval; pixels and pairs are decorrelated.
#pragma once

#include <cstdint>
#include <initializer_list>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace renderer {

// Chris Wellons' lowbias32 integer hash: full avalanche, bijective on 32 bits.
constexpr std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// The Laine-Karras permutation on a bit-reversed value: Owen scrambling in reversed bit order.
constexpr std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// Owen scrambling of a 32-bit fixed-point value.
constexpr std::uint32_t nested_uniform_scramble(std::uint32_t x, std::uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

// Sobol dimension 1 (dimension 0 is the bit reversal of the index): the XOR of the direction
// numbers v_k = v_{k-1} ^ (v_{k-1} >> 1), v_0 = 2^31, of the index's set bits, by byte tables.
// `reversed` holds the same entries bit-reversed: reversal is linear over XOR, so their XOR
// is reverse_bits(sobol1(i)).
struct Sobol1Tables {
  std::uint32_t t[4][256] = {};
  std::uint32_t reversed[4][256] = {};
  constexpr Sobol1Tables() {
    std::uint32_t v[32] = {};
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    for (int b = 0; b < 4; ++b)
      for (int x = 0; x < 256; ++x) {
        std::uint32_t r = 0;
        for (int k = 0; k < 8; ++k)
          if (x & (1 << k)) r ^= v[8 * b + k];
        t[b][x] = r;
        reversed[b][x] = reverse_bits(r);
      }
  }
};
inline constexpr Sobol1Tables kSobol1{};

constexpr std::uint32_t sobol1(std::uint32_t i) {
  return kSobol1.t[0][i & 0xffu] ^ kSobol1.t[1][(i >> 8) & 0xffu] ^ kSobol1.t[2][(i >> 16) & 0xffu] ^ kSobol1.t[3][i >> 24];
}
constexpr std::uint32_t sobol1_reversed(std::uint32_t i) {
  const auto& r = kSobol1.reversed;
  return r[0][i & 0xffu] ^ r[1][(i >> 8) & 0xffu] ^ r[2][(i >> 16) & 0xffu] ^ r[3][i >> 24];
}

// Dimensions every integrator reserves for the camera, above any an integrator uses per bounce:
// the lens point (a pair) and the shutter time.
inline constexpr std::uint32_t kDimLens = 0xffffff00u;  // and kDimLens + 1
inline constexpr std::uint32_t kDimTime = 0xffffff02u;

// The scrambling seed of dimension pair `pair` (dimensions 2 pair and 2 pair + 1) at pixel
// (px, py) of `frame`; it does not depend on the sample index, so callers may keep it. Its
// first half depends on (frame, pair) alone: callers that seed many pixels of one pair keep
// pair_seed_prefix and finish each pixel's seed with pixel_pair_seed (the same bits).
constexpr std::uint32_t pair_seed_prefix(std::uint32_t frame, std::uint32_t pair) { return hash32(hash32(pair + 0x9e3779b9u) ^ frame); }
constexpr std::uint32_t pixel_pair_seed(std::uint32_t prefix, std::uint32_t px, std::uint32_t py) {
  return hash32(hash32(prefix ^ px) ^ (py * 0x85ebca6bu));
}
constexpr std::uint32_t pair_seed(std::uint32_t frame, std::uint32_t px, std::uint32_t py, std::uint32_t pair) {
  return pixel_pair_seed(pair_seed_prefix(frame, pair), px, py);
}

constexpr float to_unit(std::uint32_t v) { return static_cast<float>(v >> 8) * (1.0f / 16777216.0f); }

// Dimension d & 1 of sample `sample` of the pair with seed `seed`, as a 32-bit fraction.
constexpr std::uint32_t pair_bits(std::uint32_t seed, std::uint32_t index, std::uint32_t odd) {
  const std::uint32_t raw = odd ? sobol1(index) : reverse_bits(index);
  return nested_uniform_scramble(raw, hash32(seed ^ (0x68bc21ebu + odd)));
}

struct SamplePair {
  float u0 = 0.0f, u1 = 0.0f;  // dimensions 2 pair and 2 pair + 1, each in [0, 1)
};

// Both values of samples of the pair with seed `seed`: the same bits as two sample_value calls
// at well under half their cost. One seed and one index scramble serve both, and the bit
// reversals that cancel are left out: dimension 0 scrambles the index itself (pair_bits
// reverses it and the scramble reverses it back), dimension 1 takes Sobol's values reversed
// from their own tables; 4 reversals remain of the 7 that pair_bits would make. The two
// dimensions' scrambling seeds are hashed once, so a caller drawing many samples of one pair
// (a pixel's sky rays) keeps a PairSampler.
struct PairSampler {
  std::uint32_t seed = 0, seed0 = 0, seed1 = 0;
  explicit constexpr PairSampler(std::uint32_t s) : seed(s), seed0(hash32(s ^ 0x68bc21ebu)), seed1(hash32(s ^ (0x68bc21ebu + 1u))) {}
  constexpr SamplePair operator()(std::uint32_t sample) const {
    const std::uint32_t index = reverse_bits(laine_karras(reverse_bits(sample), seed));
    const std::uint32_t x0 = laine_karras(index, seed0), x1 = laine_karras(sobol1_reversed(index), seed1);
    return {to_unit(reverse_bits(x0)), to_unit(reverse_bits(x1))};
  }
  // Samples sample[0..3] at once into u0[i], u1[i]: the same bits, in SSE2's four lanes
  // (integer arithmetic wraps alike in every lane; Sobol's tables are read lane by lane).
  void four(const std::uint32_t* sample, float* u0, float* u1) const;
};

#if defined(__SSE2__)
namespace sse2 {
inline __m128i mul32(__m128i a, std::uint32_t k) {  // a x k per lane, low 32 bits (SSE2 has no pmulld)
  const __m128i kk = _mm_set1_epi32(static_cast<int>(k));
  const __m128i even = _mm_mul_epu32(a, kk), odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), kk);
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)), _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}
inline __m128i swap_bits(__m128i x, int shift, std::uint32_t mask) {  // ((x >> s) & m) | ((x & m) << s)
  const __m128i m = _mm_set1_epi32(static_cast<int>(mask));
  return _mm_or_si128(_mm_and_si128(_mm_srli_epi32(x, shift), m), _mm_slli_epi32(_mm_and_si128(x, m), shift));
}
inline __m128i reverse_bits(__m128i x) {
  x = swap_bits(swap_bits(swap_bits(swap_bits(x, 1, 0x55555555u), 2, 0x33333333u), 4, 0x0f0f0f0fu), 8, 0x00ff00ffu);
  return _mm_or_si128(_mm_srli_epi32(x, 16), _mm_slli_epi32(x, 16));
}
inline __m128i laine_karras(__m128i x, std::uint32_t seed) {
  x = _mm_add_epi32(x, _mm_set1_epi32(static_cast<int>(seed)));
  for (std::uint32_t k : {0x6c50b47cu, 0xb82f1e52u, 0xc7afe638u, 0x8d22f6e6u}) x = _mm_xor_si128(x, mul32(x, k));
  return x;
}
inline void to_unit(__m128i v, float* out) {  // v >> 8 is below 2^24: exact as a signed conversion
  _mm_storeu_ps(out, _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(v, 8)), _mm_set1_ps(1.0f / 16777216.0f)));
}
}  // namespace sse2
#endif

inline void PairSampler::four(const std::uint32_t* sample, float* u0, float* u1) const {
#if defined(__SSE2__)
  const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sample));
  const __m128i index = sse2::reverse_bits(sse2::laine_karras(sse2::reverse_bits(s), seed));
  alignas(16) std::uint32_t ix[4], sobol[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(ix), index);
  for (int i = 0; i < 4; ++i) sobol[i] = sobol1_reversed(ix[i]);
  const __m128i x1 = sse2::laine_karras(_mm_load_si128(reinterpret_cast<const __m128i*>(sobol)), seed1);
  sse2::to_unit(sse2::reverse_bits(sse2::laine_karras(index, seed0)), u0);
  sse2::to_unit(sse2::reverse_bits(x1), u1);
#else
  for (int i = 0; i < 4; ++i) {
    const SamplePair p = (*this)(sample[i]);
    u0[i] = p.u0, u1[i] = p.u1;
  }
#endif
}

// Sample `sample` of the pair with seed `seed`.
constexpr SamplePair sample_pair(std::uint32_t seed, std::uint32_t sample) { return PairSampler(seed)(sample); }

// Dimensions (dim, dim + 1) for an even dim.
constexpr SamplePair sample_pair(std::uint32_t frame, std::uint32_t px, std::uint32_t py, std::uint32_t sample, std::uint32_t dim) {
  return sample_pair(pair_seed(frame, px, py, dim >> 1), sample);
}

// A value in [0, 1). Integer maths only: identical on every platform.
constexpr float sample_value(std::uint32_t frame, std::uint32_t px, std::uint32_t py, std::uint32_t sample, std::uint32_t dim) {
  const std::uint32_t seed = pair_seed(frame, px, py, dim >> 1);
  return to_unit(pair_bits(seed, nested_uniform_scramble(sample, seed), dim & 1u));
}

}  // namespace renderer
