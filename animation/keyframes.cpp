#include "animation/keyframes.h"
#include "portable/math.h"

#include <algorithm>
#include <cmath>

namespace animation {

KeyframeCurve::KeyframeCurve(KeyInterpolation interpolation, std::vector<double> times, std::vector<double> values, int components,
                             bool rotation)
    : interp_(interpolation), times_(std::move(times)), values_(std::move(values)), components_(std::clamp(components, 1, 64)),
      rotation_(rotation && components == 4) {}

const double* KeyframeCurve::value(std::size_t key) const {
  const std::size_t n = static_cast<std::size_t>(components_);
  return interp_ == KeyInterpolation::kCubicSpline ? values_.data() + (3 * key + 1) * n : values_.data() + key * n;
}

void KeyframeCurve::sample(double t, std::span<double> out) const {
  const std::size_t n = static_cast<std::size_t>(components_);
  if (times_.empty() || out.size() < n) return;
  auto normalise = [&] {
    if (!rotation_) return;
    double len = 0.0;
    for (std::size_t c = 0; c < 4; ++c) len += out[c] * out[c];
    len = std::sqrt(len);
    if (len > 0.0)
      for (std::size_t c = 0; c < 4; ++c) out[c] /= len;
  };
  auto copy_key = [&](std::size_t k) {
    std::copy(value(k), value(k) + n, out.begin());
    normalise();
  };
  if (times_.size() == 1 || !(t > times_.front())) return copy_key(0);
  if (t >= times_.back()) return copy_key(times_.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const double td = times_[k + 1] - times_[k], s = (t - times_[k]) / td;
  const double* a = value(k);
  const double* b = value(k + 1);
  switch (interp_) {
    case KeyInterpolation::kStep:
      return copy_key(k);
    case KeyInterpolation::kLinear:
      if (rotation_) {
        double d = 0.0;
        for (std::size_t c = 0; c < 4; ++c) d += a[c] * b[c];
        const double sign = d < 0.0 ? -1.0 : 1.0;
        const double angle = portable::acos(std::min(std::abs(d), 1.0));
        double wa = 1.0 - s, wb = sign * s;
        if (angle > 1e-6) {
          wa = portable::sin(angle * (1.0 - s)) / portable::sin(angle);
          wb = sign * portable::sin(angle * s) / portable::sin(angle);
        }
        for (std::size_t c = 0; c < 4; ++c) out[c] = wa * a[c] + wb * b[c];
        return normalise();
      }
      for (std::size_t c = 0; c < n; ++c) out[c] = (1.0 - s) * a[c] + s * b[c];
      return;
    case KeyInterpolation::kCubicSpline: {
      const double* out_tangent = values_.data() + (3 * k + 2) * n;      // b_k
      const double* in_tangent = values_.data() + (3 * (k + 1)) * n;     // a_k+1
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = td * (s3 - 2 * s2 + s), h01 = -2 * s3 + 3 * s2, h11 = td * (s3 - s2);
      for (std::size_t c = 0; c < n; ++c) out[c] = h00 * a[c] + h10 * out_tangent[c] + h01 * b[c] + h11 * in_tangent[c];
      return normalise();
    }
  }
}

}  // namespace animation
