// animation/arc_length.h: true arc length of a Curve and its inverse u(s).
//
//   animation::ArcLength al(curve);            // default relative tolerance 1e-10
//   double L = al.length();
//   double u = al.param_at_distance(0.5 * L);  // curve.position(u) is half way along
//
// Lengths are integrated per segment by adaptive Gauss-Legendre quadrature (10-point rule,
// interval halving until the two estimates agree to the tolerance). The inverse runs Newton on
// l(u) - s with l'(u) = |C'(u)|, kept inside a bracket by bisection, seeded from a table of
// sub-interval lengths (kSubdivisions per segment). Immutable after construction; thread-safe.
#pragma once

#include "animation/curve.h"

#include <vector>

namespace animation {

class ArcLength {
 public:
  static constexpr double kDefaultRelativeTolerance = 1e-10;
  static constexpr int kSubdivisions = 8;

  // Keeps a copy of the curve. relative_tolerance is relative to the total length and bounds
  // both the length and the inverse's |l(u(s)) - s|; clamped to [1e-15, 1e-2].
  explicit ArcLength(Curve curve, double relative_tolerance = kDefaultRelativeTolerance);

  const Curve& curve() const { return curve_; }
  double length() const { return table_.empty() ? 0.0 : table_.back(); }
  // The absolute tolerance actually used: relative tolerance times length().
  double absolute_tolerance() const { return abs_tol_; }

  // Arc length from u = 0 to u (u clamped to the curve's domain).
  double distance_at_param(double u) const;
  // Parameter u with distance_at_param(u) == s to within absolute_tolerance(); s is clamped to
  // [0, length()]. A zero-length curve returns 0.
  double param_at_distance(double s) const;

 private:
  double integrate(double a, double b) const;  // adaptive, to abs_tol_ scaled by (b - a)

  Curve curve_;
  double abs_tol_ = 0.0;
  double u_step_ = 1.0;        // parameter width of one table interval
  std::vector<double> table_;  // table_[k] = length from 0 to u = k * u_step_
};

// The lecture's reference estimate: polyline length with N = 2^k samples per segment, doubling
// N until the gain is below epsilon (absolute) or k reaches max_k. For comparison and tests.
double polyline_length(const Curve& curve, double epsilon, int max_k = 24);

}  // namespace animation
