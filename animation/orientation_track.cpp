#include "animation/orientation_track.h"

#include <algorithm>

namespace animation {
namespace {

double dot4(const glm::dquat& a, const glm::dquat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

// Shoemake's Double(p, q) = 2 (p.q) q - p (reflect p through q) and Bisect(p, q).
glm::dquat double_q(const glm::dquat& p, const glm::dquat& q) {
  const double d = 2.0 * dot4(p, q);
  return safe_normalize(glm::dquat(d * q.w - p.w, d * q.x - p.x, d * q.y - p.y, d * q.z - p.z));
}
glm::dquat bisect_q(const glm::dquat& p, const glm::dquat& q) { return safe_normalize(p + q); }

}  // namespace

OrientationTrack::OrientationTrack(std::vector<double> times, std::vector<glm::dquat> keys, Interpolation interpolation,
                                   EulerOrder order, std::vector<glm::dvec3> euler)
    : interpolation_(interpolation), order_(order) {
  const std::size_t n = std::min(times.size(), keys.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!t_.empty() && !(times[i] > t_.back())) continue;
    t_.push_back(times[i]);
    q_.push_back(safe_normalize(keys[i]));
    if (interpolation == Interpolation::kEuler) {
      euler_.push_back(i < euler.size() ? euler[i] : euler_from_quat(order, q_.back()));
    }
  }
  make_short_arcs(q_);
  const std::size_t m = q_.size();
  auto at = [&](std::ptrdiff_t i) { return q_[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(m) - 1))]; };
  if (interpolation == Interpolation::kSquad) {
    c_out_.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      const auto k = static_cast<std::ptrdiff_t>(i);
      const glm::dquat inv = glm::conjugate(q_[i]);
      const glm::dquat sum = quat_log(inv * at(k + 1)) + quat_log(inv * at(k - 1));
      c_out_[i] = safe_normalize(q_[i] * quat_exp(sum * -0.25));
    }
  } else if (interpolation == Interpolation::kSphericalCatmullRom) {
    c_out_.resize(m);
    c_in_.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      const auto k = static_cast<std::ptrdiff_t>(i);
      // At the ends the missing neighbour is reflected: double(q_1, q_0) before q_0.
      const glm::dquat prev = i == 0 ? (m > 1 ? double_q(at(1), q_[0]) : q_[0]) : at(k - 1);
      const glm::dquat next = i + 1 == m ? (m > 1 ? double_q(at(k - 1), q_[i]) : q_[i]) : at(k + 1);
      glm::dquat a = bisect_q(double_q(prev, q_[i]), next);
      if (dot4(a, q_[i]) < 0.0) a = -a;
      c_out_[i] = slerp(q_[i], a, 1.0 / 3.0);
      c_in_[i] = slerp(q_[i], double_q(a, q_[i]), 1.0 / 3.0);
    }
  }
}

glm::dquat OrientationTrack::value(double t) const {
  if (q_.empty()) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (!(t > t_.front()) || q_.size() == 1) return q_.front();
  if (t >= t_.back()) return q_.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double w = (t - t_[i]) / (t_[i + 1] - t_[i]);
  switch (interpolation_) {
    case Interpolation::kSlerp: return slerp(q_[i], q_[i + 1], w);
    case Interpolation::kSquad:
      return slerp(slerp(q_[i], q_[i + 1], w), slerp(c_out_[i], c_out_[i + 1], w), 2.0 * w * (1.0 - w));
    case Interpolation::kSphericalCatmullRom: {
      const glm::dquat p0 = q_[i], p1 = c_out_[i], p2 = c_in_[i + 1], p3 = q_[i + 1];
      const glm::dquat a = slerp(p0, p1, w), b = slerp(p1, p2, w), c = slerp(p2, p3, w);
      return slerp(slerp(a, b, w), slerp(b, c, w), w);
    }
    case Interpolation::kEuler: return quat_from_euler(order_, euler_[i] + w * (euler_[i + 1] - euler_[i]));
  }
  return q_[i];
}

}  // namespace animation
