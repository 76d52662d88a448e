#include "renderer/sampler.h"

#include <gtest/gtest.h>

#include <bit>
#include <set>
#include <vector>

namespace renderer {
namespace {

TEST(Sampler, ValuesAreInUnitIntervalAndPure) {
  for (std::uint32_t s = 0; s < 64; ++s) {
    for (std::uint32_t d = 0; d < 8; ++d) {
      const float v = sample_value(3, 17, 9, s, d);
      EXPECT_GE(v, 0.0f);
      EXPECT_LT(v, 1.0f);
      EXPECT_EQ(v, sample_value(3, 17, 9, s, d));
    }
  }
}

TEST(Sampler, DecorrelatedAcrossFramesPixelsAndDimensions) {
  std::set<float> seen;
  for (std::uint32_t f = 0; f < 4; ++f)
    for (std::uint32_t x = 0; x < 8; ++x)
      for (std::uint32_t d = 0; d < 4; ++d) seen.insert(sample_value(f, x, 5, 0, d));
  EXPECT_GT(seen.size(), 120u);  // 128 draws, essentially all distinct
}

TEST(Sampler, SamplesOfAPixelFormA02Net) {
  // Owen-scrambled Sobol: 64 samples of a dimension pair put exactly one point in each of the
  // 64 cells of every elementary partition (64x1, 32x2, 16x4, 8x8, ...).
  for (std::uint32_t pixel = 0; pixel < 16; ++pixel) {
    for (int log_cols = 0; log_cols <= 6; ++log_cols) {
      const int cols = 1 << log_cols, rows = 64 / cols;
      std::vector<int> cells(64, 0);
      for (std::uint32_t s = 0; s < 64; ++s) {
        const int i = static_cast<int>(sample_value(1, pixel, 3, s, 2) * static_cast<float>(cols));
        const int j = static_cast<int>(sample_value(1, pixel, 3, s, 3) * static_cast<float>(rows));
        ++cells[static_cast<std::size_t>(j * cols + i)];
      }
      for (int c : cells) ASSERT_EQ(c, 1) << "pixel " << pixel << " partition " << cols << "x" << rows;
    }
  }
}

TEST(Sampler, PairsAndKeptSeedsGiveTheSameBitsAsSingleValues) {
  // sample_pair (one seed, one index scramble for both dimensions) is an evaluation order, not
  // another sampler: every value equals sample_value's, for seeds kept across samples too.
  for (std::uint32_t frame : {0u, 7u, 123456u}) {
    for (std::uint32_t px = 0; px < 40; px += 3) {
      for (std::uint32_t dim = 0; dim < 40; dim += 2) {
        const std::uint32_t seed = pair_seed(frame, px, 2 * px + 1, dim / 2);
        for (std::uint32_t s = 0; s < 70; s += 5) {
          const SamplePair p = sample_pair(frame, px, 2 * px + 1, s, dim), q = sample_pair(seed, s), kept = PairSampler(seed)(s);
          ASSERT_EQ(kept.u0, q.u0);
          ASSERT_EQ(kept.u1, q.u1);
          ASSERT_EQ(p.u0, sample_value(frame, px, 2 * px + 1, s, dim));
          ASSERT_EQ(p.u1, sample_value(frame, px, 2 * px + 1, s, dim + 1));
          ASSERT_EQ(q.u0, p.u0);
          ASSERT_EQ(q.u1, p.u1);
        }
      }
    }
  }
}

TEST(Sampler, PairsMatchSingleValuesForAnySampleIndex) {
  // sample_pair leaves out reversals that cancel and reads Sobol's values reversed: checked
  // against sample_value over the whole 32-bit range of sample indices and seeds.
  for (std::uint32_t k = 0; k < 20000; ++k) {
    const std::uint32_t s = hash32(k * 2654435761u), px = hash32(k) & 0xfffu, dim = 2 * (k % 300);
    const SamplePair p = sample_pair(k, px, k >> 3, s, dim);
    ASSERT_EQ(p.u0, sample_value(k, px, k >> 3, s, dim)) << k;
    ASSERT_EQ(p.u1, sample_value(k, px, k >> 3, s, dim + 1)) << k;
  }
  for (std::uint32_t i = 0; i < 4096; ++i) {
    const std::uint32_t x = hash32(i);
    ASSERT_EQ(sobol1_reversed(x), reverse_bits(sobol1(x)));
  }
}

TEST(Sampler, FourSamplesAtOnceAreTheSingleOnesBitForBit) {
  auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  for (std::uint32_t k = 0; k < 20000; ++k) {
    const PairSampler pairs(hash32(k + 77u));
    std::uint32_t samples[4];
    for (std::uint32_t i = 0; i < 4; ++i) samples[i] = k % 3 == 0 ? 4 * k + i : hash32(k * 4 + i);  // consecutive (sky rays) and any
    float u0[4], u1[4];
    pairs.four(samples, u0, u1);
    for (int i = 0; i < 4; ++i) {
      const SamplePair p = pairs(samples[i]);
      ASSERT_EQ(bits(u0[i]), bits(p.u0)) << k << " lane " << i;
      ASSERT_EQ(bits(u1[i]), bits(p.u1)) << k << " lane " << i;
    }
  }
}

TEST(Sampler, BitReversalAndSobolAreCorrect) {
  EXPECT_EQ(reverse_bits(1u), 0x80000000u);
  EXPECT_EQ(reverse_bits(0x12345678u), 0x1e6a2c48u);
  EXPECT_EQ(sobol1(1), 0x80000000u);
  EXPECT_EQ(sobol1(2), 0xc0000000u);
  EXPECT_EQ(sobol1(3), 0x40000000u);
}

}  // namespace
}  // namespace renderer
