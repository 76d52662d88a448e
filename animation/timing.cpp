#include "animation/timing.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace animation {
namespace {

constexpr double kPi = std::numbers::pi;

// Ramp speed shape r(x) on [0, 1] with r(1) = 1, and its integral R(x) = int_0^x r.
double ramp_integral(Ease e, double x) {
  if (e == Ease::kSine) return (1.0 - std::cos(0.5 * kPi * x)) * 2.0 / kPi;
  return 0.5 * x * x;
}
double ramp_speed(Ease e, double x) {
  if (e == Ease::kSine) return std::sin(0.5 * kPi * x);
  return x;
}

double ease_rate(Ease e, double x) {
  if (x <= 0.0 || x >= 1.0) return e == Ease::kLinear ? 1.0 : 0.0;
  switch (e) {
    case Ease::kLinear: return 1.0;
    case Ease::kSine: return 0.5 * kPi * std::cos(x * kPi - 0.5 * kPi);
    case Ease::kParabolic: return x < 0.5 ? 4.0 * x : 4.0 * (1.0 - x);
  }
  return 1.0;
}

}  // namespace

double ease(Ease e, double x) {
  x = std::clamp(x, 0.0, 1.0);
  switch (e) {
    case Ease::kLinear: return x;
    case Ease::kSine: return (std::sin(x * kPi - 0.5 * kPi) + 1.0) * 0.5;
    case Ease::kParabolic: return x < 0.5 ? 2.0 * x * x : 1.0 - 2.0 * (1.0 - x) * (1.0 - x);
  }
  return x;
}

Timing::Timing(const TimingSpec& spec) : spec_(spec) {
  spec_.duration = std::isfinite(spec_.duration) && spec_.duration > 0.0 ? spec_.duration : 1.0;
  spec_.ease_in = std::clamp(std::isfinite(spec_.ease_in) ? spec_.ease_in : 0.0, 0.0, spec_.duration);
  spec_.ease_out = std::clamp(std::isfinite(spec_.ease_out) ? spec_.ease_out : 0.0, 0.0,
                              spec_.duration - spec_.ease_in);
  ramps_ = spec_.ease_in > 0.0 || spec_.ease_out > 0.0;
  if (ramps_) {
    k_ = ramp_integral(spec_.ease, 1.0);
    v0_ = 1.0 / (spec_.duration - (spec_.ease_in + spec_.ease_out) * (1.0 - k_));
  }
}

double Timing::fraction(double t) const {
  const double T = spec_.duration;
  if (!(t > 0.0)) return 0.0;
  if (t >= T) return 1.0;
  if (!ramps_) return ease(spec_.ease, t / T);
  const double a = spec_.ease_in, b = spec_.ease_out;
  if (t < a) return v0_ * a * ramp_integral(spec_.ease, t / a);
  if (t > T - b) return std::clamp(1.0 - v0_ * b * ramp_integral(spec_.ease, (T - t) / b), 0.0, 1.0);
  return std::clamp(v0_ * (a * k_ + (t - a)), 0.0, 1.0);
}

double Timing::fraction_rate(double t) const {
  const double T = spec_.duration;
  if (t < 0.0 || t > T) return 0.0;
  if (!ramps_) return ease_rate(spec_.ease, t / T) / T;
  const double a = spec_.ease_in, b = spec_.ease_out;
  if (t < a) return v0_ * ramp_speed(spec_.ease, t / a);
  if (t > T - b) return v0_ * ramp_speed(spec_.ease, (T - t) / b);
  return v0_;
}

}  // namespace animation
