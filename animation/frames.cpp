#include "animation/frames.h"

#include "animation/arc_length.h"
#include "portable/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace animation {
namespace {

glm::dvec3 project_out(const glm::dvec3& v, const glm::dvec3& t) { return v - glm::dot(v, t) * t; }

// Rotates v about unit axis k by angle (Rodrigues).
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double angle) {
  const double c = portable::cos(angle), s = portable::sin(angle);
  return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

// One double-reflection step of the frame (x0, t0, r0) to the point x1 with tangent t1.
glm::dvec3 reflect_step(const glm::dvec3& x0, const glm::dvec3& t0, const glm::dvec3& r0, const glm::dvec3& x1,
                        const glm::dvec3& t1) {
  const glm::dvec3 v1 = x1 - x0;
  const double c1 = glm::dot(v1, v1);
  glm::dvec3 rl = r0, tl = t0;
  if (c1 > 0.0) {
    rl = r0 - (2.0 / c1) * glm::dot(v1, r0) * v1;
    tl = t0 - (2.0 / c1) * glm::dot(v1, t0) * v1;
  }
  const glm::dvec3 v2 = t1 - tl;
  const double c2 = glm::dot(v2, v2);
  glm::dvec3 r1 = c2 > 0.0 ? rl - (2.0 / c2) * glm::dot(v2, rl) * v2 : rl;
  return r1;
}

}  // namespace

glm::dvec3 perpendicular_to(const glm::dvec3& t, const glm::dvec3& v, const glm::dvec3& fallback) {
  for (const glm::dvec3& c : {v, fallback}) {
    const glm::dvec3 p = project_out(c, t);
    const double l = glm::length(p);
    if (l > 1e-9 * std::max(1.0, glm::length(c)) && std::isfinite(l)) return p / l;
  }
  const glm::dvec3 a = glm::abs(t);
  const glm::dvec3 axis = a.y <= a.x && a.y <= a.z ? glm::dvec3(0, 1, 0) : a.z <= a.x ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  return glm::normalize(project_out(axis, t));
}

FrenetFrames::FrenetFrames(Curve curve, const glm::dvec3& fallback_up) : curve_(std::move(curve)), fallback_up_(fallback_up) {
  const int segs = curve_.segment_count();
  if (segs == 0) return;
  const double length = ArcLength(curve_, {.tolerance = 1e-8}).length();
  threshold_ = length > 0.0 ? 1e-7 / length : 0.0;
  const int n = segs * kSamplesPerSegment;
  du_ = curve_.u_max() / n;
  std::vector<glm::dvec3> normals(static_cast<std::size_t>(n) + 1);
  std::vector<bool> defined(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    defined[static_cast<std::size_t>(k)] = exact_normal(k * du_, normals[static_cast<std::size_t>(k)]);
    any_defined_ = any_defined_ || defined[static_cast<std::size_t>(k)];
  }
  interval_region_.assign(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n;) {
    const auto sj = static_cast<std::size_t>(j);
    const bool marked = !defined[sj] || !defined[sj + 1] || glm::dot(normals[sj], normals[sj + 1]) < 0.0;
    if (!marked) {
      ++j;
      continue;
    }
    // A maximal run of marked intervals [j, e).
    int e = j;
    while (e < n) {
      const auto se = static_cast<std::size_t>(e);
      const bool m = !defined[se] || !defined[se + 1] || glm::dot(normals[se], normals[se + 1]) < 0.0;
      if (!m) break;
      ++e;
    }
    Region r;
    r.a = j * du_;
    r.b = e * du_;
    r.has_a = defined[sj];
    r.has_b = defined[static_cast<std::size_t>(e)];
    r.na = normals[sj];
    r.nb = normals[static_cast<std::size_t>(e)];
    if (r.has_a && r.has_b) {
      // The angle is fixed here, at the region's middle tangent: near 180 degrees (an
      // inflection) its sign would otherwise flip with rounding from one query to the next.
      const glm::dvec3 t = curve_.tangent(0.5 * (r.a + r.b));
      const glm::dvec3 na = perpendicular_to(t, r.na, fallback_up_), nb = perpendicular_to(t, r.nb, fallback_up_);
      r.phi = portable::atan2(glm::dot(t, glm::cross(na, nb)), glm::dot(na, nb));
    }
    regions_.push_back(r);
    for (int k = j; k < e; ++k) interval_region_[static_cast<std::size_t>(k)] = static_cast<int>(regions_.size()) - 1;
    j = e;
  }
}

bool FrenetFrames::exact_normal(double u, glm::dvec3& n) const {
  const glm::dvec3 d = curve_.derivative(u), dd = curve_.second_derivative(u);
  const double speed = glm::length(d);
  const glm::dvec3 b = glm::cross(d, dd);
  const double bl = glm::length(b);
  if (!(speed > 0.0) || !(bl > threshold_ * speed * speed * speed)) return false;
  n = glm::normalize(glm::cross(b, d));
  return true;
}

glm::dvec3 FrenetFrames::normal(double u) const {
  const glm::dvec3 t = curve_.tangent(u);
  if (!any_defined_ || interval_region_.empty()) return perpendicular_to(t, fallback_up_, glm::dvec3(0, 1, 0));
  u = std::clamp(u, 0.0, curve_.u_max());
  const std::size_t j = std::min(static_cast<std::size_t>(u / du_), interval_region_.size() - 1);
  const int ri = interval_region_[j];
  glm::dvec3 n;
  if (ri < 0) {
    if (exact_normal(u, n)) return n;
    // A vanishing curvature between two defined samples (measure zero): treat the interval as
    // a region of its own.
    Region r;
    r.a = j * du_;
    r.b = (j + 1) * du_;
    r.has_a = exact_normal(r.a, r.na);
    r.has_b = exact_normal(r.b, r.nb);
    const double w = (u - r.a) / (r.b - r.a);
    const glm::dvec3 na = perpendicular_to(t, r.na, fallback_up_), nb = perpendicular_to(t, r.nb, fallback_up_);
    const double phi = portable::atan2(glm::dot(t, glm::cross(na, nb)), glm::dot(na, nb));
    return perpendicular_to(t, rotate(na, t, w * phi), fallback_up_);
  }
  const Region& r = regions_[static_cast<std::size_t>(ri)];
  if (r.has_a && r.has_b) {
    const glm::dvec3 na = perpendicular_to(t, r.na, fallback_up_);
    const double w = std::clamp((u - r.a) / (r.b - r.a), 0.0, 1.0);
    return perpendicular_to(t, rotate(na, t, w * r.phi), fallback_up_);
  }
  return perpendicular_to(t, r.has_a ? r.na : r.nb, fallback_up_);
}

RotationMinimizingFrames::RotationMinimizingFrames(Curve curve, const glm::dvec3& start_up) : curve_(std::move(curve)) {
  const int segs = std::max(curve_.segment_count(), 1);
  const int n = segs * kSamplesPerSegment;
  du_ = std::max(curve_.u_max(), 1e-300) / n;
  x_.resize(static_cast<std::size_t>(n) + 1);
  t_.resize(x_.size());
  r_.resize(x_.size());
  for (int k = 0; k <= n; ++k) {
    x_[static_cast<std::size_t>(k)] = curve_.position(k * du_);
    t_[static_cast<std::size_t>(k)] = curve_.tangent(k * du_);
  }
  r_[0] = perpendicular_to(t_[0], start_up, glm::dvec3(0, 0, 1));
  for (std::size_t k = 0; k + 1 < x_.size(); ++k) {
    r_[k + 1] = perpendicular_to(t_[k + 1], reflect_step(x_[k], t_[k], r_[k], x_[k + 1], t_[k + 1]), r_[k]);
  }
}

glm::dvec3 RotationMinimizingFrames::up(double u) const {
  u = std::clamp(u, 0.0, curve_.u_max());
  const std::size_t k = std::min(static_cast<std::size_t>(u / du_), x_.size() - 2);
  const glm::dvec3 x = curve_.position(u), t = curve_.tangent(u);
  return perpendicular_to(t, reflect_step(x_[k], t_[k], r_[k], x, t), r_[k]);
}

}  // namespace animation
