// animation/timing.h: the distance function s(t), speed v(t) and acceleration a(t) of a camera
// along a path of known arc length.
//
//   animation::Timing timing(spec, path_length, key_distances);
//   double s = timing.distance(t);   // metres along the path, in [0, path_length]
//
// Modes (exactly one per shot):
// - kEase: `duration` seconds with `ease` over the whole duration,
//     linear f(x) = x;  sine f(x) = (sin(x pi - pi/2) + 1) / 2 (peak speed pi/2);
//     parabolic f(x) = 2x^2 on [0, 1/2], 1 - 2(1-x)^2 after (constant acceleration, peak 2);
//   or, with ease_in / ease_out seconds, ramps: accelerate from rest over ease_in, cruise at
//   constant speed, decelerate to rest over ease_out; speed continuous at the joins, the whole
//   path covered in exactly `duration`. Ramp speed shapes: sine v ~ sin(pi x / 2) (a
//   cosine ramp); parabolic and linear v ~ x (constant acceleration). ease_in = ease_out =
//   duration / 2 reproduces the whole-duration sine / parabolic eases.
// - kKeyTimes: the camera is at key i (arc length key_distances[i]) at key_times[i]; in between
//   distance follows the monotone cubic (Fritsch-Carlson) through (t_i, s_i): C1, never
//   backwards, still where two keys share a distance. Before the first key time the camera waits
//   at the first key, after the last it stays at the last; duration = the last key time.
// - kSpeed: speed keys (t, m/s), linear between keys and held outside them, integrated from
//   t = 0; the camera stops at the path's end (speed 0 from then on). duration = `duration` if
//   given (> 0), else the time the end is reached (or the last key time if it never is).
#pragma once

#include "animation/spec_problem.h"

#include <glm/vec2.hpp>

#include <span>
#include <string>
#include <vector>

namespace animation {

enum class Ease { kLinear, kSine, kParabolic };

// The smallest step between consecutive key times, seconds (a microsecond): closer keys would
// make speeds and their interpolation numerically meaningless.
inline constexpr double kMinKeyGap = 1e-6;

// What validate() says of key times `step` seconds apart, step < kMinKeyGap ("expected key_times
// to increase by at least 1e-06 s (a microsecond), got a step of S s").
std::string key_gap_problem(double step);

struct TimingSpec {
  enum class Mode { kEase, kKeyTimes, kSpeed };
  Mode mode = Mode::kEase;
  double duration = 1.0;  // seconds; kEase: > 0; kSpeed: <= 0 means "until the end is reached"
  Ease ease = Ease::kLinear;
  double ease_in = 0.0;   // seconds, >= 0
  double ease_out = 0.0;  // seconds, >= 0, ease_in + ease_out <= duration
  std::vector<double> key_times;  // kKeyTimes: strictly increasing, one per key distance
  std::vector<glm::dvec2> speed;  // kSpeed: (t, metres per second >= 0), t strictly increasing

  // The rules, by mode (pointers relative to the timing block):
  //   kEase: duration > 0 ("/duration"); ease_in, ease_out >= 0; ease_in + ease_out <= duration
  //     (at "/ease_out" when ease_out > 0, else "/ease_in");
  //   kKeyTimes: `key_count` times ("/key_times"; key_count(PathSpec)), each finite and >= 0 and
  //     at least kMinKeyGap after the one before ("/key_times/i");
  //   kSpeed: keys ("/speed/i") with t finite, >= 0 and strictly increasing, v finite and >= 0;
  //     duration > 0 when given (0: until the end is reached).
  SpecProblems validate(std::size_t key_count) const;

  // A kEase spec: `duration` seconds with `ease`, optional ramps.
  static TimingSpec eased(double duration, Ease ease, double ease_in = 0.0, double ease_out = 0.0) {
    TimingSpec s;
    s.duration = duration;
    s.ease = ease;
    s.ease_in = ease_in;
    s.ease_out = ease_out;
    return s;
  }
};

class Timing {
 public:
  // The spec must satisfy the rules above (scenes/ validates them with messages); violations
  // are clamped or ignored here so that evaluation never produces NaN. key_distances is used by
  // kKeyTimes only (one per key time, non-decreasing).
  Timing(const TimingSpec& spec, double path_length, std::span<const double> key_distances = {});

  double duration() const { return duration_; }
  double path_length() const { return length_; }
  // Distance travelled at time t in metres, in [0, path_length()]; t is clamped to the timing.
  double distance(double t) const;
  // ds/dt in m/s and d2s/dt2 in m/s^2 at t (one-sided at joins).
  double speed(double t) const;
  double acceleration(double t) const;

 private:
  double ease_fraction(double t) const;
  double ease_rate(double t) const;
  double ease_accel(double t) const;

  TimingSpec spec_;
  double length_ = 0.0;
  double duration_ = 1.0;
  bool ramps_ = false;
  double v0_ = 0.0, k_ = 0.0;       // kEase ramps: cruise rate (fraction / s), ramp integral
  std::vector<double> kt_, ks_, km_;  // kKeyTimes: times, distances, Fritsch-Carlson slopes
  std::vector<double> sp_t_, sp_v_, sp_s_;  // kSpeed: key times, speeds, distance at each key
  double end_time_ = 0.0;           // kSpeed: when the path's end is reached (inf if never)
};

// The whole-duration ease curves f(x), x clamped to [0, 1].
double ease(Ease e, double x);

}  // namespace animation
