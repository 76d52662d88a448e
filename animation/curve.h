// animation/curve.h: camera paths as piecewise cubic curves C(u).
//
//   animation::Curve c = animation::Curve::catmull_rom(points, 0.5, /*closed=*/false);
//   glm::dvec3 p = c.position(1.25);   // u in [0, c.segment_count()]
//
// Every supported path type is stored as a chain of cubic Bezier segments; segment i covers
// u in [i, i+1]. Evaluation is exact (no tessellation) and gives C, C' and C'' (per unit u).
// Consecutive coincident points (closer than 1e-12 of the points' extent) are merged before the
// curve is built, so no segment has zero length and no tangent is NaN; a curve whose points all
// coincide has zero segments and evaluates to that point with zero derivatives.
#pragma once

#include <glm/vec3.hpp>

#include <array>
#include <span>
#include <vector>

namespace animation {

// A cubic Bezier segment: B(x) = sum_k b_k * Bernstein_k(x), x in [0, 1].
using BezierSegment = std::array<glm::dvec3, 4>;

class Curve {
 public:
  // Polyline through the points (C0, constant speed per segment). Needs >= 1 point.
  static Curve linear(std::span<const glm::dvec3> points, bool closed);

  // Catmull-Rom spline through the points with knot spacing |P_{i+1} - P_i|^alpha
  // (alpha 0 uniform, 0.5 centripetal, 1 chordal; Yuksel et al. 2011, written as cubic Hermite
  // segments with the Barry-Goldman tangents). Open curves use reflected phantom end points
  // P_{-1} = 2 P_0 - P_1 and P_{n+1} = 2 P_n - P_{n-1}; closed curves wrap around.
  // alpha is clamped to [0, 1]. Needs >= 1 point.
  static Curve catmull_rom(std::span<const glm::dvec3> points, double alpha, bool closed);

  // Curve made of the given Bezier segments, used as they are.
  static Curve from_segments(std::vector<BezierSegment> segments);

  // Number of segments n; the parameter domain is [0, n] (a single point for n == 0).
  int segment_count() const { return static_cast<int>(segments_.size()); }
  double u_max() const { return static_cast<double>(segments_.size()); }

  // Position, first and second derivative with respect to u. u is clamped to [0, u_max()].
  glm::dvec3 position(double u) const;
  glm::dvec3 derivative(double u) const;
  glm::dvec3 second_derivative(double u) const;

  const std::vector<BezierSegment>& segments() const { return segments_; }

 private:
  explicit Curve(std::vector<BezierSegment> segments, glm::dvec3 single_point);
  // Maps u to (segment index, local x in [0, 1]).
  void locate(double u, int& segment, double& x) const;

  std::vector<BezierSegment> segments_;
  glm::dvec3 single_point_{0.0};  // the point of a zero-segment curve
};

// Removes consecutive points closer than 1e-12 times the points' bounding-box diagonal (and the
// closing duplicate of a closed list). Exposed for tests and for validation messages.
std::vector<glm::dvec3> merge_coincident(std::span<const glm::dvec3> points, bool closed);

}  // namespace animation
