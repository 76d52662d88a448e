#include "animation/timing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace animation {
namespace {

TEST(Timing, EaseCurvesMatchTheirFormulas) {
  for (double x = 0.0; x <= 1.0; x += 0.03125) {
    EXPECT_DOUBLE_EQ(ease(Ease::kLinear, x), x);
    EXPECT_NEAR(ease(Ease::kSine, x), (std::sin(x * std::numbers::pi - std::numbers::pi / 2) + 1) / 2, 1e-15);
    const double par = x < 0.5 ? 2 * x * x : 1 - 2 * (1 - x) * (1 - x);
    EXPECT_NEAR(ease(Ease::kParabolic, x), par, 1e-15);
  }
}

TEST(Timing, StartsAtZeroEndsAtOneAndNeverGoesBack) {
  for (Ease e : {Ease::kLinear, Ease::kSine, Ease::kParabolic}) {
    for (auto [in, out] : {std::pair{0.0, 0.0}, std::pair{1.0, 1.0}, std::pair{0.5, 2.0}, std::pair{3.0, 0.0}}) {
      const Timing t({.duration = 4.0, .ease = e, .ease_in = in, .ease_out = out});
      EXPECT_EQ(t.fraction(0.0), 0.0);
      EXPECT_NEAR(t.fraction(4.0), 1.0, 1e-15);
      double last = 0.0;
      for (double x = 0.0; x <= 4.0; x += 0.001) {
        const double f = t.fraction(x);
        EXPECT_GE(f, last - 1e-15);
        last = f;
      }
      EXPECT_EQ(t.fraction(-1.0), 0.0);
      EXPECT_EQ(t.fraction(5.0), 1.0);
    }
  }
}

TEST(Timing, RampsStartAndEndAtRestWithContinuousSpeed) {
  for (Ease e : {Ease::kSine, Ease::kParabolic}) {
    const Timing t({.duration = 4.0, .ease = e, .ease_in = 1.0, .ease_out = 1.5});
    EXPECT_NEAR(t.fraction_rate(0.0), 0.0, 1e-12);
    EXPECT_NEAR(t.fraction_rate(4.0), 0.0, 1e-12);
    for (double join : {1.0, 2.5}) {
      EXPECT_NEAR(t.fraction_rate(join - 1e-9), t.fraction_rate(join + 1e-9), 1e-7);
    }
    // The rate is the derivative of the fraction.
    for (double x = 0.01; x < 4.0; x += 0.173) {
      const double h = 1e-6;
      EXPECT_NEAR((t.fraction(x + h) - t.fraction(x - h)) / (2 * h), t.fraction_rate(x), 1e-6) << x;
    }
  }
}

TEST(Timing, HalfDurationRampsReproduceWholeDurationEases) {
  for (Ease e : {Ease::kSine, Ease::kParabolic}) {
    const Timing ramps({.duration = 2.0, .ease = e, .ease_in = 1.0, .ease_out = 1.0});
    const Timing whole({.duration = 2.0, .ease = e});
    for (double x = 0.0; x <= 2.0; x += 0.01) EXPECT_NEAR(ramps.fraction(x), whole.fraction(x), 1e-12) << x;
  }
}

}  // namespace
}  // namespace animation
