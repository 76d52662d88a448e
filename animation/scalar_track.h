// animation/scalar_track.h: a number keyed over time, e.g. roll or field of view.
//
//   animation::ScalarTrack roll({{0.0, 0.0}, {2.0, 15.0}, {4.0, 0.0}});
//   double r = roll.value(1.3);
//
// Interpolation: cubic Hermite through the keys with Catmull-Rom tangents for uneven times,
// m_i = (v_{i+1} - v_{i-1}) / (t_{i+1} - t_{i-1}) (one-sided at the ends), C1; clamped to the
// first / last value outside the keys. One key: constant. No keys: 0. Keys must have strictly
// increasing, finite times (scenes/ validates); others are skipped.
#pragma once

#include <glm/vec2.hpp>

#include <algorithm>
#include <span>
#include <vector>

namespace animation {

class ScalarTrack {
 public:
  ScalarTrack() = default;
  explicit ScalarTrack(double constant) : t_{0.0}, v_{constant}, m_{0.0} {}
  explicit ScalarTrack(std::span<const glm::dvec2> keys) {
    for (const auto& k : keys) {
      if (!t_.empty() && !(k.x > t_.back())) continue;
      t_.push_back(k.x);
      v_.push_back(k.y);
    }
    const std::size_t n = t_.size();
    m_.assign(n, 0.0);
    for (std::size_t i = 0; i < n && n > 1; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
      m_[i] = (v_[b] - v_[a]) / (t_[b] - t_[a]);
    }
  }

  bool empty() const { return t_.empty(); }
  std::size_t size() const { return t_.size(); }  // number of keys (1 for a constant)
  double value(double t) const {
    if (t_.empty()) return 0.0;
    if (!(t > t_.front())) return v_.front();
    if (t >= t_.back()) return v_.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    const double h = t_[i + 1] - t_[i], w = (t - t_[i]) / h, w2 = w * w, w3 = w2 * w;
    return (2 * w3 - 3 * w2 + 1) * v_[i] + (w3 - 2 * w2 + w) * h * m_[i] + (-2 * w3 + 3 * w2) * v_[i + 1] +
           (w3 - w2) * h * m_[i + 1];
  }
  // d value / dt: the Hermite derivative between keys, 0 outside the keys (clamped) and for
  // fewer than two keys.
  double derivative(double t) const {
    if (t_.size() < 2 || !(t > t_.front()) || t >= t_.back()) return 0.0;
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    const double h = t_[i + 1] - t_[i], w = (t - t_[i]) / h, w2 = w * w;
    return ((6 * w2 - 6 * w) * v_[i] + (-6 * w2 + 6 * w) * v_[i + 1]) / h + (3 * w2 - 4 * w + 1) * m_[i] +
           (3 * w2 - 2 * w) * m_[i + 1];
  }

 private:
  std::vector<double> t_, v_, m_;
};

}  // namespace animation
