#include "renderer/portable_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace renderer {
namespace {

TEST(PortableMath, SinCosOfTurnsMatchesDoublePrecisionEverywhere) {
  // Every octant and its edges, a dense grid, negative and large arguments: within 3e-7 of
  // double-precision sin and cos, and on the unit circle.
  double worst = 0.0;
  for (int i = -40000; i <= 40000; ++i) {
    const float u = static_cast<float>(i) / 16384.0f + (i % 7) * 1e-5f;
    float s = 0.0f, c = 0.0f;
    sincos_turns(u, s, c);
    const double a = 2.0 * std::numbers::pi * static_cast<double>(u);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
    ASSERT_NEAR(static_cast<double>(s) * s + static_cast<double>(c) * c, 1.0, 1e-6) << u;
  }
  EXPECT_LT(worst, 3e-7);
  // Exact where the turn says so.
  float s = 1.0f, c = 1.0f;
  sincos_turns(0.25f, s, c);
  EXPECT_EQ(s, 1.0f);
  EXPECT_EQ(c, 0.0f);
  sincos_turns(0.5f, s, c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, -1.0f);
  sincos_turns(0.0f, s, c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, 1.0f);
  sincos_turns(0.99999994f, s, c);  // just below a full turn
  EXPECT_NEAR(s, 0.0f, 1e-6f);
  EXPECT_NEAR(c, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace renderer
