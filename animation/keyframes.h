// animation/keyframes.h: sampled keyframe curves as glTF 2.0 animation samplers define them.
//
//   animation::KeyframeCurve c(KeyInterpolation::kLinear, times, values, 3, /*rotation=*/false);
//   double out[4];
//   c.sample(0.7, out);   // out[0..2]
//
// Interpolation (glTF 2.0 specification, Appendix C):
//   - kStep: the value of the last key at or before t.
//   - kLinear: (1 - s) v_k + s v_k+1 with s = (t - t_k) / (t_k+1 - t_k); rotations (4 components,
//     x y z w) by spherical linear interpolation along the shorter arc:
//     v = sin(a (1 - s)) / sin(a) q_k + sign(d) sin(a s) / sin(a) q_k+1, d = q_k . q_k+1,
//     a = acos(|d|) (linear blend, normalised, when a is tiny).
//   - kCubicSpline: values hold (in-tangent a_k, value v_k, out-tangent b_k) per key; with
//     td = t_k+1 - t_k, v(s) = (2s^3 - 3s^2 + 1) v_k + td (s^3 - 2s^2 + s) b_k
//     + (-2s^3 + 3s^2) v_k+1 + td (s^3 - s^2) a_k+1; rotations are normalised afterwards.
// Outside the key range the first / last value is held (clamped). Times must be strictly
// increasing (the loader validates); one key: constant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace animation {

enum class KeyInterpolation : std::uint8_t { kStep, kLinear, kCubicSpline };

class KeyframeCurve {
 public:
  KeyframeCurve() = default;
  // values: times.size() x components numbers (x3 for kCubicSpline); components in 1..64.
  // rotation: the values are unit quaternions (x, y, z, w): slerp and normalisation apply.
  KeyframeCurve(KeyInterpolation interpolation, std::vector<double> times, std::vector<double> values, int components,
                bool rotation);

  int components() const { return components_; }
  double start() const { return times_.empty() ? 0.0 : times_.front(); }
  double end() const { return times_.empty() ? 0.0 : times_.back(); }
  std::size_t key_count() const { return times_.size(); }
  // Writes components() values at time t (seconds) to out.
  void sample(double t, std::span<double> out) const;

 private:
  const double* value(std::size_t key) const;  // the key's value (skipping cubic tangents)
  KeyInterpolation interp_ = KeyInterpolation::kLinear;
  std::vector<double> times_, values_;
  int components_ = 1;
  bool rotation_ = false;
};

}  // namespace animation
