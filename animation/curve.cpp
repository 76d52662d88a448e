#include "animation/curve.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace animation {
namespace {

double extent(std::span<const glm::dvec3> points) {
  if (points.empty()) return 0.0;
  glm::dvec3 lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return glm::length(hi - lo);
}

}  // namespace

std::vector<glm::dvec3> merge_coincident(std::span<const glm::dvec3> points, bool closed) {
  const double eps = 1e-12 * extent(points);
  std::vector<glm::dvec3> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (out.empty() || glm::length(p - out.back()) > eps) out.push_back(p);
  }
  if (closed) {
    while (out.size() > 1 && glm::length(out.back() - out.front()) <= eps) out.pop_back();
  }
  return out;
}

Curve::Curve(std::vector<BezierSegment> segments, glm::dvec3 single_point)
    : segments_(std::move(segments)), single_point_(single_point) {}

Curve Curve::from_segments(std::vector<BezierSegment> segments) {
  const glm::dvec3 p = segments.empty() ? glm::dvec3(0.0) : segments.front()[0];
  return Curve(std::move(segments), p);
}

Curve Curve::linear(std::span<const glm::dvec3> input, bool closed) {
  const std::vector<glm::dvec3> p = merge_coincident(input, closed);
  std::vector<BezierSegment> segs;
  const size_t n = p.size();
  const size_t count = n < 2 ? 0 : (closed ? n : n - 1);
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3 a = p[i], b = p[(i + 1) % n];
    segs.push_back({a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b});
  }
  return Curve(std::move(segs), p.empty() ? glm::dvec3(0.0) : p.front());
}

Curve Curve::catmull_rom(std::span<const glm::dvec3> input, double alpha, bool closed) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  const std::vector<glm::dvec3> p = merge_coincident(input, closed);
  const int n = static_cast<int>(p.size());
  if (n < 2) return Curve({}, n == 1 ? p[0] : glm::dvec3(0.0));
  if (n == 2 && closed) return linear(p, true);

  // Point i of the extended sequence: wraps for closed curves, reflects for open ones.
  auto at = [&](int i) -> glm::dvec3 {
    if (closed) return p[static_cast<size_t>(((i % n) + n) % n)];
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= n) return 2.0 * p[static_cast<size_t>(n - 1)] - p[static_cast<size_t>(n - 2)];
    return p[static_cast<size_t>(i)];
  };
  auto knot_step = [&](const glm::dvec3& a, const glm::dvec3& b) {
    return std::pow(glm::length(b - a), alpha);
  };

  std::vector<BezierSegment> segs;
  const int count = closed ? n : n - 1;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
    const double d0 = knot_step(p0, p1), d1 = knot_step(p1, p2), d2 = knot_step(p2, p3);
    // Tangents of the Barry-Goldman pyramid, scaled to the local parameter x in [0, 1].
    const glm::dvec3 m1 = (p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1;
    const glm::dvec3 m2 = (p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2;
    segs.push_back({p1, p1 + m1 * d1 / 3.0, p2 - m2 * d1 / 3.0, p2});
  }
  return Curve(std::move(segs), p.front());
}

void Curve::locate(double u, int& segment, double& x) const {
  const double un = std::clamp(u, 0.0, u_max());
  segment = std::min(static_cast<int>(std::floor(un)), segment_count() - 1);
  x = un - segment;
}

glm::dvec3 Curve::position(double u) const {
  if (segments_.empty()) return single_point_;
  int i;
  double x;
  locate(u, i, x);
  const auto& b = segments_[static_cast<size_t>(i)];
  const double y = 1.0 - x;
  return y * y * y * b[0] + 3.0 * y * y * x * b[1] + 3.0 * y * x * x * b[2] + x * x * x * b[3];
}

glm::dvec3 Curve::derivative(double u) const {
  if (segments_.empty()) return glm::dvec3(0.0);
  int i;
  double x;
  locate(u, i, x);
  const auto& b = segments_[static_cast<size_t>(i)];
  const double y = 1.0 - x;
  return 3.0 * (y * y * (b[1] - b[0]) + 2.0 * y * x * (b[2] - b[1]) + x * x * (b[3] - b[2]));
}

glm::dvec3 Curve::second_derivative(double u) const {
  if (segments_.empty()) return glm::dvec3(0.0);
  int i;
  double x;
  locate(u, i, x);
  const auto& b = segments_[static_cast<size_t>(i)];
  return 6.0 * ((1.0 - x) * (b[2] - 2.0 * b[1] + b[0]) + x * (b[3] - 2.0 * b[2] + b[1]));
}

}  // namespace animation
