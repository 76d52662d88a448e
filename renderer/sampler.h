// renderer/sampler.h: deterministic sample values, a pure function of
// (frame, pixel, sample, dimension). No state, no shared RNG: any thread, tile order, frame
// range or shard gives the same numbers.
//
// Dimensions come in pairs (2k, 2k+1). Within a pixel, sample index i of a pair walks the R2
// low-discrepancy sequence (Roberts 2018), Cranley-Patterson rotated by a per-(frame, pixel,
// dimension) hash offset, so samples of one pixel are well stratified and pixels decorrelated.
#pragma once

#include <cstdint>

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

// A value in [0, 1). Deterministic for equal arguments on every platform (integer maths and one
// correctly rounded double operation).
inline float sample_value(std::uint32_t frame, std::uint32_t px, std::uint32_t py, std::uint32_t sample,
                          std::uint32_t dim) {
  const std::uint32_t h = hash32(hash32(hash32(hash32(dim + 0x9e3779b9u) ^ frame) ^ px) ^ (py * 0x85ebca6bu));
  const double offset = static_cast<double>(h) * (1.0 / 4294967296.0);
  // R2 sequence constants: 1/g and 1/g^2 for the plastic number g.
  const double alpha = (dim & 1u) ? 0.5698402909980532 : 0.7548776662466927;
  double v = offset + static_cast<double>(sample) * alpha;
  v -= static_cast<double>(static_cast<std::uint64_t>(v));
  const float f = static_cast<float>(v);
  return f < 1.0f ? f : 0x1.fffffep-1f;
}

}  // namespace renderer
