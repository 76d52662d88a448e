#include "animation/curve.h"
#include "portable/math.h"
#include "portable/constants.h"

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

// Key parameters for an interpolating curve built over merged points: input point i sits at
// u = index[i]; a closed curve's closing duplicate maps to the end of the loop.
std::vector<double> keys_from_index(const std::vector<int>& index, std::size_t merged, bool closed) {
  std::vector<double> keys;
  keys.reserve(index.size());
  for (std::size_t i = 0; i < index.size(); ++i) {
    double u = index[i];
    if (closed && merged > 1 && i > 0 && index[i] == 0) u = static_cast<double>(merged);
    keys.push_back(u);
  }
  if (closed) keys.push_back(static_cast<double>(merged));  // the return to the first point
  return keys;
}

// Key parameters of a curve without segments: every key sits at u = 0.
std::vector<double> still_keys(std::size_t count, bool closed) { return std::vector<double>(count + (closed ? 1 : 0), 0.0); }

bool is_point(const BezierSegment& b, double eps) {
  return glm::length(b[1] - b[0]) <= eps && glm::length(b[2] - b[0]) <= eps && glm::length(b[3] - b[0]) <= eps;
}

// Solves the (cyclic when `cyclic`) tridiagonal system D_{i-1} + 4 D_i + D_{i+1} = rhs_i for
// i in [0, n) with the given first/last rows fixed when not cyclic (handled by the caller).
std::vector<glm::dvec3> solve_141(std::vector<glm::dvec3> rhs, bool cyclic) {
  const std::size_t n = rhs.size();
  if (n == 0) return rhs;
  if (!cyclic) {
    // Thomas algorithm for a = 1, b = 4, c = 1.
    std::vector<double> c(n, 0.0);
    c[0] = 1.0 / 4.0;
    rhs[0] /= 4.0;
    for (std::size_t i = 1; i < n; ++i) {
      const double m = 4.0 - c[i - 1];
      c[i] = 1.0 / m;
      rhs[i] = (rhs[i] - rhs[i - 1]) / m;
    }
    for (std::size_t i = n - 1; i-- > 0;) rhs[i] -= c[i] * rhs[i + 1];
    return rhs;
  }
  if (n == 1) return {rhs[0] / 6.0};
  if (n == 2) {  // D0 (4) + D1 (2) = r0; D0 (2) + D1 (4) = r1
    return {(4.0 * rhs[0] - 2.0 * rhs[1]) / 12.0, (4.0 * rhs[1] - 2.0 * rhs[0]) / 12.0};
  }
  // Sherman-Morrison on the cyclic matrix: A = B + u v^T with u = (g, 0.., 1), v = (1, 0.., 1/g).
  const double g = -4.0;
  auto thomas = [&](std::vector<glm::dvec3> r, double b0, double bn) {
    std::vector<double> c(n, 0.0), b(n, 4.0);
    b[0] = b0;
    b[n - 1] = bn;
    c[0] = 1.0 / b[0];
    r[0] /= b[0];
    for (std::size_t i = 1; i < n; ++i) {
      const double m = b[i] - c[i - 1];
      c[i] = 1.0 / m;
      r[i] = (r[i] - r[i - 1]) / m;
    }
    for (std::size_t i = n - 1; i-- > 0;) r[i] -= c[i] * r[i + 1];
    return r;
  };
  const double b0 = 4.0 - g, bn = 4.0 - 1.0 / g;
  const std::vector<glm::dvec3> y = thomas(rhs, b0, bn);
  std::vector<glm::dvec3> u(n, glm::dvec3(0.0));
  u[0] = glm::dvec3(g);
  u[n - 1] = glm::dvec3(1.0);
  const std::vector<glm::dvec3> z = thomas(u, b0, bn);
  const glm::dvec3 vy = y[0] + y[n - 1] / g, vz = z[0] + z[n - 1] / g;
  std::vector<glm::dvec3> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = y[i] - z[i] * (vy / (glm::dvec3(1.0) + vz));
  return x;
}

BezierSegment bspline_segment(const glm::dvec3& d0, const glm::dvec3& d1, const glm::dvec3& d2, const glm::dvec3& d3) {
  return {(d0 + 4.0 * d1 + d2) / 6.0, (2.0 * d1 + d2) / 3.0, (d1 + 2.0 * d2) / 3.0, (d1 + 4.0 * d2 + d3) / 6.0};
}

// Interpolating cubic Hermite chain with outgoing tangent m_out[i] at point i and incoming
// tangent m_in[i + 1] at point i + 1 (per unit u).
std::vector<BezierSegment> hermite_chain(const std::vector<glm::dvec3>& p, const std::vector<glm::dvec3>& m_out,
                                         const std::vector<glm::dvec3>& m_in) {
  std::vector<BezierSegment> segs;
  const std::size_t n = p.size();
  const std::size_t count = m_out.size();
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3& a = p[i];
    const glm::dvec3& b = p[(i + 1) % n];
    segs.push_back({a, a + m_out[i] / 3.0, b - m_in[(i + 1) % m_in.size()] / 3.0, b});
  }
  return segs;
}

}  // namespace

std::vector<glm::dvec3> merge_coincident(std::span<const glm::dvec3> points, bool closed, std::vector<int>* index) {
  const double eps = constants::kRelativeEpsilon * extent(points);
  std::vector<glm::dvec3> out;
  out.reserve(points.size());
  if (index) index->clear();
  for (const auto& p : points) {
    if (out.empty() || glm::length(p - out.back()) > eps) out.push_back(p);
    if (index) index->push_back(static_cast<int>(out.size()) - 1);
  }
  if (closed) {
    while (out.size() > 1 && glm::length(out.back() - out.front()) <= eps) {
      const int gone = static_cast<int>(out.size()) - 1;
      out.pop_back();
      if (index) std::replace(index->begin(), index->end(), gone, 0);
    }
  }
  return out;
}

Curve::Curve(std::vector<BezierSegment> segments, glm::dvec3 single_point, std::vector<double> key_params)
    : segments_(std::move(segments)), single_point_(single_point), key_params_(std::move(key_params)) {}

Curve Curve::from_segments(std::vector<BezierSegment> segments) {
  const glm::dvec3 p = segments.empty() ? glm::dvec3(0.0) : segments.front()[0];
  return Curve(std::move(segments), p, {});
}

Curve Curve::linear(std::span<const glm::dvec3> input, bool closed) {
  std::vector<int> index;
  const std::vector<glm::dvec3> p = merge_coincident(input, closed, &index);
  std::vector<BezierSegment> segs;
  const size_t n = p.size();
  const size_t count = n < 2 ? 0 : (closed ? n : n - 1);
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3 a = p[i], b = p[(i + 1) % n];
    segs.push_back({a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b});
  }
  return Curve(std::move(segs), p.empty() ? glm::dvec3(0.0) : p.front(),
               count == 0 ? still_keys(input.size(), closed) : keys_from_index(index, n, closed));
}

Curve Curve::catmull_rom(std::span<const glm::dvec3> input, double alpha, bool closed) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  std::vector<int> index;
  const std::vector<glm::dvec3> p = merge_coincident(input, closed, &index);
  const int n = static_cast<int>(p.size());
  if (n < 2) return Curve({}, n == 1 ? p[0] : glm::dvec3(0.0), still_keys(input.size(), closed));
  if (n == 2 && closed) return linear(input, true);  // a two-point loop is a back-and-forth line

  auto at = [&](int i) -> glm::dvec3 {
    if (closed) return p[static_cast<size_t>(((i % n) + n) % n)];
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= n) return 2.0 * p[static_cast<size_t>(n - 1)] - p[static_cast<size_t>(n - 2)];
    return p[static_cast<size_t>(i)];
  };
  auto knot_step = [&](const glm::dvec3& a, const glm::dvec3& b) { return portable::pow(glm::length(b - a), alpha); };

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
  return Curve(std::move(segs), p.front(), keys_from_index(index, p.size(), closed));
}

Curve Curve::kochanek_bartels(std::span<const glm::dvec3> input, std::span<const glm::dvec3> tcb_in, bool closed) {
  std::vector<int> index;
  const std::vector<glm::dvec3> p = merge_coincident(input, closed, &index);
  const int n = static_cast<int>(p.size());
  if (n < 2) return Curve({}, n == 1 ? p[0] : glm::dvec3(0.0), still_keys(input.size(), closed));
  // Parameters of merged points: the first input point of each run.
  std::vector<glm::dvec3> tcb(static_cast<size_t>(n), glm::dvec3(0.0));
  for (std::size_t i = input.size(); i-- > 0;) {
    if (i < tcb_in.size()) tcb[static_cast<size_t>(index[i])] = glm::clamp(tcb_in[i], -1.0, 1.0);
  }
  auto at = [&](int i) -> glm::dvec3 {
    if (closed) return p[static_cast<size_t>(((i % n) + n) % n)];
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= n) return 2.0 * p[static_cast<size_t>(n - 1)] - p[static_cast<size_t>(n - 2)];
    return p[static_cast<size_t>(i)];
  };
  std::vector<glm::dvec3> d_in(static_cast<size_t>(n)), d_out(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double T = tcb[static_cast<size_t>(i)].x, c = tcb[static_cast<size_t>(i)].y, b = tcb[static_cast<size_t>(i)].z;
    const glm::dvec3 before = at(i) - at(i - 1), after = at(i + 1) - at(i);
    d_in[static_cast<size_t>(i)] = (1 - T) * (1 + b) * (1 - c) / 2 * before + (1 - T) * (1 - b) * (1 + c) / 2 * after;
    d_out[static_cast<size_t>(i)] = (1 - T) * (1 + b) * (1 + c) / 2 * before + (1 - T) * (1 - b) * (1 - c) / 2 * after;
  }
  if (!closed) d_out.pop_back();
  return Curve(hermite_chain(p, d_out, d_in), p.front(), keys_from_index(index, p.size(), closed));
}

Curve Curve::bspline_interpolating(std::span<const glm::dvec3> input, bool closed) {
  std::vector<int> index;
  const std::vector<glm::dvec3> p = merge_coincident(input, closed, &index);
  const std::size_t n = p.size();
  if (n < 2) return Curve({}, n == 1 ? p[0] : glm::dvec3(0.0), still_keys(input.size(), closed));
  std::vector<BezierSegment> segs;
  if (closed) {
    std::vector<glm::dvec3> rhs(n);
    for (std::size_t i = 0; i < n; ++i) rhs[i] = 6.0 * p[i];
    const std::vector<glm::dvec3> d = solve_141(rhs, true);
    for (std::size_t i = 0; i < n; ++i) {
      segs.push_back(bspline_segment(d[(i + n - 1) % n], d[i], d[(i + 1) % n], d[(i + 2) % n]));
      segs.back()[0] = p[i];  // exact interpolation despite rounding
      segs.back()[3] = p[(i + 1) % n];
    }
  } else {
    // D_0 = P_0, D_{n-1} = P_{n-1}; interior rows D_{i-1} + 4 D_i + D_{i+1} = 6 P_i.
    std::vector<glm::dvec3> d(n);
    d[0] = p[0];
    d[n - 1] = p[n - 1];
    if (n > 2) {
      std::vector<glm::dvec3> rhs(n - 2);
      for (std::size_t i = 1; i + 1 < n; ++i) rhs[i - 1] = 6.0 * p[i];
      rhs.front() -= d[0];
      rhs.back() -= d[n - 1];
      const std::vector<glm::dvec3> inner = solve_141(rhs, false);
      for (std::size_t i = 1; i + 1 < n; ++i) d[i] = inner[i - 1];
    }
    // Natural ends: phantom D_{-1} = 2 D_0 - D_1, D_n = 2 D_{n-1} - D_{n-2}.
    auto at = [&](std::ptrdiff_t i) -> glm::dvec3 {
      if (i < 0) return 2.0 * d[0] - d[1];
      if (i >= static_cast<std::ptrdiff_t>(n)) return 2.0 * d[n - 1] - d[n - 2];
      return d[static_cast<std::size_t>(i)];
    };
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const auto k = static_cast<std::ptrdiff_t>(i);
      segs.push_back(bspline_segment(at(k - 1), at(k), at(k + 1), at(k + 2)));
      segs.back()[0] = p[i];
      segs.back()[3] = p[i + 1];
    }
  }
  return Curve(std::move(segs), p.front(), keys_from_index(index, n, closed));
}

Curve Curve::bspline_approximating(std::span<const glm::dvec3> d, bool closed) {
  const std::size_t n = d.size();
  const double eps = constants::kRelativeEpsilon * extent(d);
  std::vector<BezierSegment> segs;
  const std::size_t count = closed ? (n >= 3 ? n : 0) : (n >= 4 ? n - 3 : 0);
  for (std::size_t i = 0; i < count; ++i) {
    const BezierSegment s = bspline_segment(d[i % n], d[(i + 1) % n], d[(i + 2) % n], d[(i + 3) % n]);
    if (!is_point(s, eps)) segs.push_back(s);
  }
  const glm::dvec3 first = segs.empty() ? (n ? d[0] : glm::dvec3(0.0)) : segs.front()[0];
  return Curve(std::move(segs), first, {});
}

Curve Curve::bezier(std::span<const glm::dvec3> p, bool closed) {
  const std::size_t n = p.size();
  const double eps = constants::kRelativeEpsilon * extent(p);
  const std::size_t count = closed ? n / 3 : (n >= 4 ? (n - 1) / 3 : 0);
  std::vector<BezierSegment> segs;
  std::vector<double> keys;
  keys.push_back(0.0);
  for (std::size_t i = 0; i < count; ++i) {
    const BezierSegment s = {p[3 * i], p[3 * i + 1], p[3 * i + 2], p[(3 * i + 3) % (closed ? n : n + 1)]};
    if (!is_point(s, eps)) segs.push_back(s);
    keys.push_back(static_cast<double>(segs.size()));
  }
  const glm::dvec3 first = n ? p[0] : glm::dvec3(0.0);
  return Curve(std::move(segs), first, count ? keys : std::vector<double>{});
}

void Curve::locate(double u, int& segment, double& x) const {
  // NaN goes to 0 (std::clamp would pass it through, and a NaN cast to int indexes anywhere).
  const double un = u > 0.0 ? std::min(u, u_max()) : 0.0;
  segment = std::min(static_cast<int>(un), segment_count() - 1);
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

glm::dvec3 Curve::tangent(double u) const {
  if (segments_.empty()) return glm::dvec3(0.0, 0.0, -1.0);
  const glm::dvec3 d = derivative(u);
  int i;
  double x;
  locate(u, i, x);
  const auto& b = segments_[static_cast<size_t>(i)];
  const double scale = glm::length(b[3] - b[0]) + glm::length(b[1] - b[0]) + glm::length(b[2] - b[1]);
  const double dl = glm::length(d);
  if (dl > constants::kRelativeEpsilon * scale) return d / dl;
  // C' vanishes: the direction of travel is that of C'' (towards the inside of the segment).
  // Near x = 0 the curve leaves along C''; near x = 1 it arrives from -C''.
  const glm::dvec3 dd = x < 0.5 ? second_derivative(u) : -second_derivative(u);
  const double ddl = glm::length(dd);
  if (ddl > constants::kRelativeEpsilon * scale) return dd / ddl;
  const glm::dvec3 chord = b[3] - b[0];
  const double cl = glm::length(chord);
  return cl > 0.0 ? chord / cl : glm::dvec3(0.0, 0.0, -1.0);
}

}  // namespace animation
