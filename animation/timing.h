// animation/timing.h: the distance function s(t) — how far along the path the camera is.
//
//   animation::Timing timing({.duration = 4.0, .ease = animation::Ease::kSine,
//                             .ease_in = 1.0, .ease_out = 1.0});
//   double s = timing.fraction(t) * path_length;
//
// Without ramps (ease_in == ease_out == 0) the fraction is ease(t / duration):
//   linear    f(x) = x
//   sine      f(x) = (sin(x pi - pi/2) + 1) / 2            (peak speed pi/2)
//   parabolic f(x) = 2x^2 on [0, 1/2], 1 - 2(1-x)^2 after  (constant acceleration, peak 2)
// With ramps the camera accelerates from rest over ease_in seconds, cruises at constant speed
// and decelerates to rest over the last ease_out seconds; speed is continuous at the joins and the
// whole distance is covered in exactly `duration`. Ramp speed shapes: `sine` v ~ sin(pi x / 2)
// (the lecture's cosine ramp); `parabolic` and `linear` v ~ x (constant acceleration).
// ease_in = ease_out = duration / 2 reproduces the whole-duration sine / parabolic eases.
#pragma once

namespace animation {

enum class Ease { kLinear, kSine, kParabolic };

struct TimingSpec {
  double duration = 1.0;  // seconds, > 0
  Ease ease = Ease::kLinear;
  double ease_in = 0.0;   // seconds, >= 0
  double ease_out = 0.0;  // seconds, >= 0, ease_in + ease_out <= duration
};

class Timing {
 public:
  // spec must satisfy the ranges above (scenes/ validates them with messages); out-of-range
  // values are clamped here so that evaluation never produces NaN.
  explicit Timing(const TimingSpec& spec);

  double duration() const { return spec_.duration; }
  // Fraction of the path covered at time t, in [0, 1]; clamped outside [0, duration].
  double fraction(double t) const;
  // d fraction / dt, in 1/s (0 outside [0, duration]).
  double fraction_rate(double t) const;

 private:
  TimingSpec spec_;
  bool ramps_ = false;
  double v0_ = 0.0;  // cruise rate (fraction per second) when ramps_
  double k_ = 0.0;   // integral of the ramp speed shape over [0, 1]
};

// The whole-duration ease curves f(x), x clamped to [0, 1].
double ease(Ease e, double x);

}  // namespace animation
