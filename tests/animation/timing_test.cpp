#include "animation/timing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace animation {
namespace {

TimingSpec ease_spec(double duration, Ease e, double in = 0.0, double out = 0.0) {
  return TimingSpec::eased(duration, e, in, out);
}

// Speed and acceleration are the derivatives of distance and speed (central differences).
void expect_consistent_derivatives(const Timing& t, double from, double to, double tol) {
  const double h = 1e-6;
  for (double x = from + 0.0137; x < to - 0.01; x += 0.0731) {
    EXPECT_NEAR((t.distance(x + h) - t.distance(x - h)) / (2 * h), t.speed(x), tol * (1 + std::abs(t.speed(x)))) << x;
    EXPECT_NEAR((t.speed(x + h) - t.speed(x - h)) / (2 * h), t.acceleration(x), 1e3 * tol * (1 + std::abs(t.acceleration(x))))
        << x;
  }
}

TEST(Timing, EaseCurvesMatchTheirFormulas) {
  for (double x = 0.0; x <= 1.0; x += 0.03125) {
    EXPECT_DOUBLE_EQ(ease(Ease::kLinear, x), x);
    EXPECT_NEAR(ease(Ease::kSine, x), (std::sin(x * std::numbers::pi - std::numbers::pi / 2) + 1) / 2, 1e-15);
    const double par = x < 0.5 ? 2 * x * x : 1 - 2 * (1 - x) * (1 - x);
    EXPECT_NEAR(ease(Ease::kParabolic, x), par, 1e-15);
  }
  // Peak speeds of the whole-duration eases: pi/2 (sine) and 2 (parabolic) times L / T.
  EXPECT_NEAR(Timing(ease_spec(2.0, Ease::kSine), 10.0).speed(1.0), std::numbers::pi / 2 * 5.0, 1e-12);
  EXPECT_NEAR(Timing(ease_spec(2.0, Ease::kParabolic), 10.0).speed(1.0), 2.0 * 5.0, 1e-12);
}

TEST(Timing, EaseStartsAtZeroEndsAtPathLengthAndNeverGoesBack) {
  for (Ease e : {Ease::kLinear, Ease::kSine, Ease::kParabolic}) {
    for (auto [in, out] : {std::pair{0.0, 0.0}, std::pair{1.0, 1.0}, std::pair{0.5, 2.0}, std::pair{3.0, 0.0}}) {
      const Timing t(ease_spec(4.0, e, in, out), 25.0);
      EXPECT_EQ(t.duration(), 4.0);
      EXPECT_EQ(t.distance(0.0), 0.0);
      EXPECT_NEAR(t.distance(4.0), 25.0, 1e-13);
      double last = 0.0;
      for (double x = 0.0; x <= 4.0; x += 0.001) {
        const double d = t.distance(x);
        EXPECT_GE(d, last - 1e-13);
        last = d;
      }
      EXPECT_EQ(t.distance(-1.0), 0.0);
      EXPECT_EQ(t.distance(5.0), 25.0);
      expect_consistent_derivatives(t, 0.0, 4.0, 1e-6);
    }
  }
}

TEST(Timing, RampsStartAndEndAtRestWithContinuousSpeed) {
  for (Ease e : {Ease::kSine, Ease::kParabolic, Ease::kLinear}) {
    const Timing t(ease_spec(4.0, e, 1.0, 1.5), 30.0);
    EXPECT_NEAR(t.speed(0.0), 0.0, 1e-12);
    EXPECT_NEAR(t.speed(4.0), 0.0, 1e-12);
    for (double join : {1.0, 2.5}) EXPECT_NEAR(t.speed(join - 1e-9), t.speed(join + 1e-9), 1e-6);
    // Cruise: constant speed, zero acceleration.
    EXPECT_NEAR(t.speed(1.5), t.speed(2.2), 1e-12);
    EXPECT_EQ(t.acceleration(1.7), 0.0);
  }
}

TEST(Timing, HalfDurationRampsReproduceWholeDurationEases) {
  for (Ease e : {Ease::kSine, Ease::kParabolic}) {
    const Timing ramps(ease_spec(2.0, e, 1.0, 1.0), 1.0);
    const Timing whole(ease_spec(2.0, e), 1.0);
    for (double x = 0.0; x <= 2.0; x += 0.01) EXPECT_NEAR(ramps.distance(x), whole.distance(x), 1e-12) << x;
  }
}

TEST(Timing, KeyTimesPutTheCameraAtEachKeyOnTimeMovingForwardWithContinuousSpeed) {
  TimingSpec s;
  s.mode = TimingSpec::Mode::kKeyTimes;
  s.key_times = {0.5, 1.0, 3.0, 3.5, 6.0};
  const std::vector<double> keys = {0.0, 10.0, 12.0, 12.0, 40.0};  // keys 2 and 3 coincide: a hold
  const Timing t(s, 40.0, keys);
  EXPECT_EQ(t.duration(), 6.0);
  for (std::size_t i = 0; i < keys.size(); ++i) EXPECT_NEAR(t.distance(s.key_times[i]), keys[i], 1e-12) << i;
  EXPECT_EQ(t.distance(0.2), 0.0);  // waits at the first key
  EXPECT_EQ(t.distance(7.0), 40.0);
  for (double x = 3.0; x <= 3.5; x += 0.05) EXPECT_NEAR(t.distance(x), 12.0, 1e-12);  // holds
  double last = 0.0;
  for (double x = 0.0; x <= 6.5; x += 0.0005) {
    const double d = t.distance(x);
    EXPECT_GE(d, last - 1e-12);
    EXPECT_GE(t.speed(x), -1e-12);
    last = d;
  }
  for (double key : s.key_times) EXPECT_NEAR(t.speed(key - 1e-9), t.speed(key + 1e-9), 1e-6) << key;
  expect_consistent_derivatives(t, 0.5, 6.0, 1e-6);
}

TEST(Timing, SpeedKeysIntegrateToDistanceAndStopAtThePathEnd) {
  TimingSpec s;
  s.mode = TimingSpec::Mode::kSpeed;
  s.duration = 0.0;  // until the end is reached
  s.speed = {{0.0, 0.0}, {2.0, 10.0}, {4.0, 10.0}};
  const Timing t(s, 50.0);
  EXPECT_NEAR(t.distance(2.0), 10.0, 1e-12);  // area under 0 -> 10 m/s over 2 s
  EXPECT_NEAR(t.distance(4.0), 30.0, 1e-12);
  EXPECT_NEAR(t.duration(), 6.0, 1e-12);      // 20 m more at 10 m/s after the last key
  EXPECT_NEAR(t.distance(6.0), 50.0, 1e-12);
  EXPECT_EQ(t.distance(9.0), 50.0);
  EXPECT_EQ(t.speed(7.0), 0.0);               // stopped at the end
  EXPECT_NEAR(t.acceleration(1.0), 5.0, 1e-12);
  expect_consistent_derivatives(t, 0.0, 5.9, 1e-6);

  s.duration = 3.0;  // an explicit duration wins
  EXPECT_EQ(Timing(s, 50.0).duration(), 3.0);
  s.duration = 0.0;
  s.speed = {{0.0, 1.0}, {1.0, 0.0}};  // never reaches the end: lasts until the last key
  const Timing stuck(s, 50.0);
  EXPECT_EQ(stuck.duration(), 1.0);
  EXPECT_NEAR(stuck.distance(5.0), 0.5, 1e-12);
}

TEST(Timing, DegenerateSpecsNeverGiveNaN) {
  TimingSpec s = ease_spec(-1.0, Ease::kSine, 5.0, 5.0);
  const Timing a(s, std::nan(""));
  TimingSpec k;
  k.mode = TimingSpec::Mode::kKeyTimes;
  const Timing b(k, 10.0);
  TimingSpec v;
  v.mode = TimingSpec::Mode::kSpeed;
  const Timing c(v, 0.0);
  for (const Timing* t : {&a, &b, &c}) {
    for (double x : {-1.0, 0.0, 0.5, 2.0, 1e9}) {
      EXPECT_TRUE(std::isfinite(t->distance(x)));
      EXPECT_TRUE(std::isfinite(t->speed(x)));
      EXPECT_TRUE(std::isfinite(t->acceleration(x)));
    }
    EXPECT_TRUE(std::isfinite(t->duration()));
  }
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

// The first problem's pointer, or "" when the spec is valid.
std::string first_problem(const SpecProblems& p) { return p.empty() ? "" : p.front().where; }

TEST(TimingSpecValidate, NamesEachBrokenRuleByItsPointer) {
  EXPECT_EQ(first_problem(TimingSpec::eased(2.0, Ease::kSine, 0.5, 0.5).validate(0)), "");
  EXPECT_EQ(first_problem(TimingSpec::eased(0.0, Ease::kLinear).validate(0)), "/duration");
  EXPECT_EQ(first_problem(TimingSpec::eased(1.0, Ease::kLinear, -0.1).validate(0)), "/ease_in");
  EXPECT_EQ(first_problem(TimingSpec::eased(1.0, Ease::kLinear, 0.6, 0.6).validate(0)), "/ease_out");
  EXPECT_EQ(first_problem(TimingSpec::eased(1.0, Ease::kLinear, 1.5).validate(0)), "/ease_in");
  TimingSpec keys;
  keys.mode = TimingSpec::Mode::kKeyTimes;
  keys.key_times = {0.0, 1.0, 1.0 + 0.5 * kMinKeyGap};
  EXPECT_EQ(first_problem(keys.validate(3)), "/key_times/2");
  EXPECT_EQ(first_problem(keys.validate(4)), "/key_times");
  keys.key_times = {-1.0, 1.0, 2.0};
  EXPECT_EQ(first_problem(keys.validate(3)), "/key_times/0");
  keys.key_times = {0.0, 1.0, 2.0};
  EXPECT_EQ(first_problem(keys.validate(3)), "");
  TimingSpec speed;
  speed.mode = TimingSpec::Mode::kSpeed;
  speed.duration = 0.0;  // until the end is reached
  speed.speed = {{0.0, 2.0}, {1.0, -1.0}};
  EXPECT_EQ(first_problem(speed.validate(0)), "/speed/1/1");
  speed.speed = {{0.0, 2.0}, {0.0, 1.0}};
  EXPECT_EQ(first_problem(speed.validate(0)), "/speed/1/0");
  speed.speed = {{0.0, 2.0}, {1.0, 1.0}};
  EXPECT_EQ(first_problem(speed.validate(0)), "");
  speed.duration = -1.0;
  EXPECT_EQ(first_problem(speed.validate(0)), "/duration");
}

}  // namespace
}  // namespace animation
