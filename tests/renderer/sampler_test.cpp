#include "renderer/sampler.h"

#include <gtest/gtest.h>

#include <set>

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

TEST(Sampler, SamplesOfAPixelAreStratified) {
  // 64 samples of a dimension pair (R2, low discrepancy): each of the 16 cells of a 4 x 4 grid
  // over [0, 1)^2 holds 4 +- 2; independent random points miss that bound with high probability.
  for (std::uint32_t pixel = 0; pixel < 16; ++pixel) {
    int cells[4][4] = {};
    for (std::uint32_t s = 0; s < 64; ++s) {
      const int i = static_cast<int>(sample_value(1, pixel, 3, s, 2) * 4);
      const int j = static_cast<int>(sample_value(1, pixel, 3, s, 3) * 4);
      ++cells[i][j];
    }
    for (auto& row : cells)
      for (int c : row) {
        EXPECT_GE(c, 2) << pixel;
        EXPECT_LE(c, 6) << pixel;
      }
  }
}

}  // namespace
}  // namespace renderer
