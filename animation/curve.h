// animation/curve.h: camera paths as piecewise cubic curves C(u).
//
//   animation::Curve c = animation::Curve::catmull_rom(points, 0.5, /*closed=*/false);
//   glm::dvec3 p = c.position(1.25);   // u in [0, c.u_max()], segment i covers [i, i+1]
//
// Every path type is stored as a chain of cubic Bezier segments, so evaluation is exact (no
// tessellation) and gives C, C' and C'' per unit u. The factories below build each type:
//   linear                 polyline, constant speed per segment (C0)
//   catmull_rom            interpolating, C1; knots |P_{i+1} - P_i|^alpha (Yuksel et al. 2011)
//   kochanek_bartels       interpolating, per-key tension / continuity / bias (techniques.md 1)
//   bspline_interpolating  uniform cubic B-spline through the points (C2): the de Boor points
//                          solve D_{i-1} + 4 D_i + D_{i+1} = 6 P_i with natural ends
//                          (C'' = 0 at both ends: D_0 = P_0, D_n = P_n), cyclic when closed
//   bspline_approximating  uniform cubic B-spline over the points as de Boor points (C2); an open
//                          curve has n - 3 segments and starts near, not at, the first points
//   bezier                 cubic segments over points 0-3, 3-6, ...; closed: 3k points, the last
//                          segment ends at point 0
// End conditions of open interpolating curves (catmull_rom, kochanek_bartels): reflected phantom
// points P_{-1} = 2 P_0 - P_1 and P_{n+1} = 2 P_n - P_{n-1}.
//
// Degenerate input never yields NaN. Consecutive coincident points (closer than 1e-12 of the
// points' extent) are merged before interpolating types are built (their key parameters then
// coincide: see key_params()), Bezier and approximating B-spline segments of zero length are
// dropped, and a curve with no segment left evaluates to its first point with zero derivatives.
#pragma once

#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace animation {

// A cubic Bezier segment: B(x) = sum_k b_k * Bernstein_k(x), x in [0, 1].
using BezierSegment = std::array<glm::dvec3, 4>;

class Curve {
 public:
  static Curve linear(std::span<const glm::dvec3> points, bool closed);
  // alpha is clamped to [0, 1].
  static Curve catmull_rom(std::span<const glm::dvec3> points, double alpha, bool closed);
  // tcb: one (tension, continuity, bias) per point, each in [-1, 1]; missing entries are 0.
  static Curve kochanek_bartels(std::span<const glm::dvec3> points, std::span<const glm::dvec3> tcb, bool closed);
  static Curve bspline_interpolating(std::span<const glm::dvec3> points, bool closed);
  static Curve bspline_approximating(std::span<const glm::dvec3> points, bool closed);
  // Needs 3k + 1 points (open) or 3k points (closed); extra trailing points are ignored.
  static Curve bezier(std::span<const glm::dvec3> points, bool closed);
  // The given segments, as they are (no key parameters).
  static Curve from_segments(std::vector<BezierSegment> segments);

  int segment_count() const { return static_cast<int>(segments_.size()); }
  double u_max() const { return static_cast<double>(segments_.size()); }

  // Position, first and second derivative with respect to u. u is clamped to [0, u_max()].
  glm::dvec3 position(double u) const;
  glm::dvec3 derivative(double u) const;
  glm::dvec3 second_derivative(double u) const;
  // Unit direction of travel at u: C'/|C'|, or where C' vanishes (a Bezier end with a doubled
  // control point) the direction of C'' or of the segment's chord; (0, 0, -1) on a still curve.
  glm::dvec3 tangent(double u) const;

  // For curves through their points: the parameter of each input point (input order, merged
  // duplicates sharing one value; for bezier the on-curve points 0, 3, 6, ...), and for closed
  // curves one more, u_max(), for the return to the first point. Empty for approximating
  // B-splines and from_segments().
  const std::vector<double>& key_params() const { return key_params_; }
  const std::vector<BezierSegment>& segments() const { return segments_; }

 private:
  Curve(std::vector<BezierSegment> segments, glm::dvec3 single_point, std::vector<double> key_params);
  void locate(double u, int& segment, double& x) const;

  std::vector<BezierSegment> segments_;
  glm::dvec3 single_point_{0.0};
  std::vector<double> key_params_;
};

// Consecutive points closer than 1e-12 times the points' bounding-box diagonal are merged (and
// a closed list's closing duplicate of the first point). `index` receives, for every input
// point, the index of the point it was merged into.
std::vector<glm::dvec3> merge_coincident(std::span<const glm::dvec3> points, bool closed,
                                         std::vector<int>* index = nullptr);

}  // namespace animation
