#include "animation/timing.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <limits>
#include <numbers>

namespace animation {
namespace {

using constants::kPi;

// Ramp speed shape r(x) on [0, 1] with r(1) = 1, its derivative and its integral R(x).
double ramp_integral(Ease e, double x) {
  if (e == Ease::kSine) return (1.0 - portable::cos(0.5 * kPi * x)) * 2.0 / kPi;
  return 0.5 * x * x;
}
double ramp_speed(Ease e, double x) { return e == Ease::kSine ? portable::sin(0.5 * kPi * x) : x; }
double ramp_slope(Ease e, double x) { return e == Ease::kSine ? 0.5 * kPi * portable::cos(0.5 * kPi * x) : 1.0; }

double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// Index i of the key interval [keys[i], keys[i+1]) holding t (keys[0] < t < keys.back()).
std::size_t interval(const std::vector<double>& keys, double t) {
  return static_cast<std::size_t>(std::upper_bound(keys.begin(), keys.end(), t) - keys.begin()) - 1;
}

// kEase: a positive duration, and ramps that fit in it.
void clamp_ease(TimingSpec& spec) {
  spec.duration = finite_or(spec.duration, 1.0) > 0.0 ? spec.duration : 1.0;
  spec.ease_in = std::clamp(finite_or(spec.ease_in, 0.0), 0.0, spec.duration);
  spec.ease_out = std::clamp(finite_or(spec.ease_out, 0.0), 0.0, spec.duration - spec.ease_in);
}

// kKeyTimes: the usable keys (times kt, distances ks), at least one.
void collect_keys(const std::vector<double>& key_times, std::span<const double> key_distances, double length,
                  std::vector<double>& kt, std::vector<double>& ks) {
  const std::size_t n = std::min(key_times.size(), key_distances.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double t = finite_or(key_times[i], 0.0);
    const double s = std::clamp(finite_or(key_distances[i], 0.0), ks.empty() ? 0.0 : ks.back(), length);
    if (!kt.empty() && !(t > kt.back())) continue;  // not strictly increasing: skip
    kt.push_back(t);
    ks.push_back(s);
  }
  if (kt.empty()) {
    kt = {0.0};
    ks = {0.0};
  }
}

// Fritsch-Carlson slopes; the ends are at rest so speed is continuous with the waits.
std::vector<double> key_slopes(const std::vector<double>& kt, const std::vector<double>& ks) {
  const std::size_t m = kt.size();
  std::vector<double> km(m, 0.0);
  std::vector<double> delta(m > 1 ? m - 1 : 0);
  for (std::size_t i = 0; i + 1 < m; ++i) delta[i] = (ks[i + 1] - ks[i]) / (kt[i + 1] - kt[i]);
  for (std::size_t i = 1; i + 1 < m; ++i) {
    km[i] = delta[i - 1] > 0.0 && delta[i] > 0.0 ? 0.5 * (delta[i - 1] + delta[i]) : 0.0;
  }
  for (std::size_t i = 0; i + 1 < m; ++i) {
    if (delta[i] == 0.0) {
      km[i] = km[i + 1] = 0.0;
      continue;
    }
    const double a = km[i] / delta[i], b = km[i + 1] / delta[i];
    const double r = a * a + b * b;
    if (r > 9.0) {
      const double tau = 3.0 / std::sqrt(r);
      km[i] = tau * a * delta[i];
      km[i + 1] = tau * b * delta[i];
    }
  }
  return km;
}

// kSpeed: the usable (time, speed) keys, at least one.
void collect_speeds(const std::vector<glm::dvec2>& speed, std::vector<double>& sp_t, std::vector<double>& sp_v) {
  for (const glm::dvec2& k : speed) {
    const double t = std::max(finite_or(k.x, 0.0), 0.0), v = std::max(finite_or(k.y, 0.0), 0.0);
    if (!sp_t.empty() && !(t > sp_t.back())) continue;
    sp_t.push_back(t);
    sp_v.push_back(v);
  }
  if (sp_t.empty()) {
    sp_t = {0.0};
    sp_v = {0.0};
  }
}

// kSpeed: the distance travelled at each key (constant speed before the first, linear between).
std::vector<double> speed_distances(const std::vector<double>& sp_t, const std::vector<double>& sp_v) {
  std::vector<double> sp_s(sp_t.size(), 0.0);
  sp_s[0] = sp_v[0] * sp_t[0];
  for (std::size_t j = 1; j < sp_t.size(); ++j) {
    sp_s[j] = sp_s[j - 1] + 0.5 * (sp_v[j - 1] + sp_v[j]) * (sp_t[j] - sp_t[j - 1]);
  }
  return sp_s;
}

// kSpeed: when is the end reached? Solve s(t) = L on the first piece that crosses it (inf if never).
double speed_end_time(const std::vector<double>& sp_t, const std::vector<double>& sp_v, const std::vector<double>& sp_s,
                      double length) {
  double end_time = std::numeric_limits<double>::infinity();
  if (length <= 0.0) {
    end_time = 0.0;
  } else if (sp_s[0] >= length) {
    end_time = length / sp_v[0];
  } else {
    for (std::size_t j = 0; j + 1 < sp_t.size() && !std::isfinite(end_time); ++j) {
      if (sp_s[j + 1] < length) continue;
      const double h = sp_t[j + 1] - sp_t[j], a = 0.5 * (sp_v[j + 1] - sp_v[j]) / h, b = sp_v[j];
      const double c = sp_s[j] - length;  // a x^2 + b x + c = 0, x in [0, h]
      double x;
      if (std::abs(a) < 1e-300) x = -c / b;
      else x = (-b + std::sqrt(std::max(b * b - 4 * a * c, 0.0))) / (2 * a);
      end_time = sp_t[j] + std::clamp(x, 0.0, h);
    }
    if (!std::isfinite(end_time) && sp_v.back() > 0.0) {
      end_time = sp_t.back() + (length - sp_s.back()) / sp_v.back();
    }
  }
  return end_time;
}

}  // namespace

double ease(Ease e, double x) {
  x = std::clamp(x, 0.0, 1.0);
  switch (e) {
    case Ease::kLinear: return x;
    case Ease::kSine: return (portable::sin(x * kPi - 0.5 * kPi) + 1.0) * 0.5;
    case Ease::kParabolic: return x < 0.5 ? 2.0 * x * x : 1.0 - 2.0 * (1.0 - x) * (1.0 - x);
  }
  return x;
}

Timing::Timing(const TimingSpec& spec, double path_length, std::span<const double> key_distances)
    : spec_(spec), length_(std::max(finite_or(path_length, 0.0), 0.0)) {
  switch (spec_.mode) {
    case TimingSpec::Mode::kEase: {
      clamp_ease(spec_);
      duration_ = spec_.duration;
      ramps_ = spec_.ease_in > 0.0 || spec_.ease_out > 0.0;
      if (ramps_) {
        k_ = ramp_integral(spec_.ease, 1.0);
        v0_ = 1.0 / (spec_.duration - (spec_.ease_in + spec_.ease_out) * (1.0 - k_));
      }
      break;
    }
    case TimingSpec::Mode::kKeyTimes: {
      collect_keys(spec_.key_times, key_distances, length_, kt_, ks_);
      km_ = key_slopes(kt_, ks_);
      duration_ = kt_.back();
      break;
    }
    case TimingSpec::Mode::kSpeed: {
      collect_speeds(spec_.speed, sp_t_, sp_v_);
      sp_s_ = speed_distances(sp_t_, sp_v_);
      end_time_ = speed_end_time(sp_t_, sp_v_, sp_s_, length_);
      const double d = finite_or(spec_.duration, 0.0);
      duration_ = d > 0.0 ? d : (std::isfinite(end_time_) ? end_time_ : sp_t_.back());
      break;
    }
  }
}

double Timing::ease_fraction(double t) const {
  const double T = spec_.duration;
  if (!(t > 0.0)) return 0.0;
  if (t >= T) return 1.0;
  if (!ramps_) return ease(spec_.ease, t / T);
  const double a = spec_.ease_in, b = spec_.ease_out;
  if (t < a) return v0_ * a * ramp_integral(spec_.ease, t / a);
  if (t > T - b) return std::clamp(1.0 - v0_ * b * ramp_integral(spec_.ease, (T - t) / b), 0.0, 1.0);
  return std::clamp(v0_ * (a * k_ + (t - a)), 0.0, 1.0);
}

double Timing::ease_rate(double t) const {
  const double T = spec_.duration;
  if (t < 0.0 || t > T) return 0.0;
  if (!ramps_) {
    const double x = t / T;
    switch (spec_.ease) {
      case Ease::kLinear: return 1.0 / T;
      case Ease::kSine: return 0.5 * kPi * portable::cos(x * kPi - 0.5 * kPi) / T;
      case Ease::kParabolic: return (x < 0.5 ? 4.0 * x : 4.0 * (1.0 - x)) / T;
    }
  }
  const double a = spec_.ease_in, b = spec_.ease_out;
  if (t < a) return v0_ * ramp_speed(spec_.ease, t / a);
  if (t > T - b) return v0_ * ramp_speed(spec_.ease, (T - t) / b);
  return v0_;
}

double Timing::ease_accel(double t) const {
  const double T = spec_.duration;
  if (t < 0.0 || t > T) return 0.0;
  if (!ramps_) {
    const double x = t / T;
    switch (spec_.ease) {
      case Ease::kLinear: return 0.0;
      case Ease::kSine: return -0.5 * kPi * kPi * portable::sin(x * kPi - 0.5 * kPi) / (T * T);
      case Ease::kParabolic: return (x < 0.5 ? 4.0 : -4.0) / (T * T);
    }
  }
  const double a = spec_.ease_in, b = spec_.ease_out;
  if (t < a) return v0_ * ramp_slope(spec_.ease, t / a) / a;
  if (t > T - b) return -v0_ * ramp_slope(spec_.ease, (T - t) / b) / b;
  return 0.0;
}

double Timing::distance(double t) const {
  t = finite_or(t, 0.0);
  switch (spec_.mode) {
    case TimingSpec::Mode::kEase: return length_ * ease_fraction(t);
    case TimingSpec::Mode::kKeyTimes: {
      if (t <= kt_.front()) return ks_.front();
      if (t >= kt_.back()) return ks_.back();
      const std::size_t i = interval(kt_, t);
      const double h = kt_[i + 1] - kt_[i], w = (t - kt_[i]) / h, w2 = w * w, w3 = w2 * w;
      const double s = (2 * w3 - 3 * w2 + 1) * ks_[i] + (w3 - 2 * w2 + w) * h * km_[i] + (-2 * w3 + 3 * w2) * ks_[i + 1] +
                       (w3 - w2) * h * km_[i + 1];
      return std::clamp(s, ks_[i], ks_[i + 1]);
    }
    case TimingSpec::Mode::kSpeed: {
      if (t <= 0.0) return 0.0;
      if (t >= end_time_) return length_;
      double s;
      if (t <= sp_t_.front()) {
        s = sp_v_.front() * t;
      } else if (t >= sp_t_.back()) {
        s = sp_s_.back() + sp_v_.back() * (t - sp_t_.back());
      } else {
        const std::size_t j = interval(sp_t_, t);
        const double h = sp_t_[j + 1] - sp_t_[j], x = t - sp_t_[j];
        s = sp_s_[j] + sp_v_[j] * x + 0.5 * (sp_v_[j + 1] - sp_v_[j]) / h * x * x;
      }
      return std::clamp(s, 0.0, length_);
    }
  }
  return 0.0;
}

double Timing::speed(double t) const {
  switch (spec_.mode) {
    case TimingSpec::Mode::kEase: return length_ * ease_rate(t);
    case TimingSpec::Mode::kKeyTimes: {
      if (t <= kt_.front() || t >= kt_.back()) return 0.0;
      const std::size_t i = interval(kt_, t);
      const double h = kt_[i + 1] - kt_[i], w = (t - kt_[i]) / h, w2 = w * w;
      return ((6 * w2 - 6 * w) * ks_[i] + (3 * w2 - 4 * w + 1) * h * km_[i] + (-6 * w2 + 6 * w) * ks_[i + 1] +
              (3 * w2 - 2 * w) * h * km_[i + 1]) / h;
    }
    case TimingSpec::Mode::kSpeed: {
      if (t < 0.0 || t >= end_time_) return 0.0;
      if (t <= sp_t_.front()) return sp_v_.front();
      if (t >= sp_t_.back()) return sp_v_.back();
      const std::size_t j = interval(sp_t_, t);
      return sp_v_[j] + (sp_v_[j + 1] - sp_v_[j]) * (t - sp_t_[j]) / (sp_t_[j + 1] - sp_t_[j]);
    }
  }
  return 0.0;
}

double Timing::acceleration(double t) const {
  switch (spec_.mode) {
    case TimingSpec::Mode::kEase: return length_ * ease_accel(t);
    case TimingSpec::Mode::kKeyTimes: {
      if (t <= kt_.front() || t >= kt_.back()) return 0.0;
      const std::size_t i = interval(kt_, t);
      const double h = kt_[i + 1] - kt_[i], w = (t - kt_[i]) / h;
      return ((12 * w - 6) * ks_[i] + (6 * w - 4) * h * km_[i] + (-12 * w + 6) * ks_[i + 1] + (6 * w - 2) * h * km_[i + 1]) /
             (h * h);
    }
    case TimingSpec::Mode::kSpeed: {
      if (t < 0.0 || t >= end_time_ || t <= sp_t_.front() || t >= sp_t_.back()) return 0.0;
      const std::size_t j = interval(sp_t_, t);
      return (sp_v_[j + 1] - sp_v_[j]) / (sp_t_[j + 1] - sp_t_[j]);
    }
  }
  return 0.0;
}

}  // namespace animation

namespace animation {
namespace {

void validate_key_times(const std::vector<double>& times, std::size_t key_count, SpecProblems& p) {
  if (times.size() != key_count) {
    p.push_back({"/key_times", "expected " + std::to_string(key_count) + " times in seconds, got " + std::to_string(times.size())});
    return;
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    const std::string at = "/key_times/" + std::to_string(i);
    if (!std::isfinite(times[i])) p.push_back({at, "expected a finite number of seconds"});
    else if (times[i] < 0.0) p.push_back({at, "expected a time >= 0"});
    else if (i > 0 && !(times[i] - times[i - 1] >= kMinKeyGap)) p.push_back({at, key_gap_problem(times[i] - times[i - 1])});
  }
}

void validate_speed(const TimingSpec& s, SpecProblems& p) {
  if (s.duration != 0.0 && !(s.duration > 0.0)) p.push_back({"/duration", "expected a duration in seconds > 0"});
  if (s.speed.empty()) p.push_back({"/speed", "expected a non-empty array of [t, metres per second] keys"});
  for (std::size_t i = 0; i < s.speed.size(); ++i) {
    const std::string at = "/speed/" + std::to_string(i);
    const glm::dvec2 k = s.speed[i];
    if (!std::isfinite(k.x) || !std::isfinite(k.y)) p.push_back({at, "expected finite numbers"});
    else if (k.x < 0.0) p.push_back({at + "/0", "expected a finite time >= 0"});
    else if (i > 0 && !(k.x > s.speed[i - 1].x)) p.push_back({at + "/0", "expected key times to increase strictly"});
    else if (k.y < 0.0) p.push_back({at + "/1", "expected a speed >= 0 (the camera never moves backwards)"});
  }
}

}  // namespace

std::string key_gap_problem(double step) {
  char gap[64];
  std::snprintf(gap, sizeof gap, "%.3g", step);
  return std::string("expected key_times to increase by at least 1e-06 s (a microsecond), got a step of ") + gap + " s";
}

SpecProblems TimingSpec::validate(std::size_t key_count) const {
  SpecProblems p;
  switch (mode) {
    case Mode::kEase:
      if (!(duration > 0.0)) p.push_back({"/duration", "expected a duration in seconds > 0"});
      if (!(ease_in >= 0.0)) p.push_back({"/ease_in", "expected seconds >= 0"});
      if (!(ease_out >= 0.0)) p.push_back({"/ease_out", "expected seconds >= 0"});
      if (p.empty() && ease_in + ease_out > duration) {
        p.push_back({ease_out > 0.0 ? "/ease_out" : "/ease_in", "expected ease_in + ease_out <= duration"});
      }
      break;
    case Mode::kKeyTimes: validate_key_times(key_times, key_count, p); break;
    case Mode::kSpeed: validate_speed(*this, p); break;
  }
  return p;
}

}  // namespace animation
