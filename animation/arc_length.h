// animation/arc_length.h: true arc length of a Curve and its inverse u(s), with an error bound.
//
//   animation::ArcLength al(curve);            // method kNewton, relative tolerance 1e-10
//   double L = al.length();
//   double u = al.param_at_distance(0.5 * L);  // |l(u) - L/2| <= al.absolute_tolerance()
//
// Methods (ArcLengthSpec::method):
//   kNewton   (default) Lengths by adaptive Gauss-Legendre quadrature: every segment is split
//             into intervals until a 5-point rule over the interval agrees with the 10-point rule
//             on its halves to tolerance/2, and the 10-point rule agrees with itself on halves to
//             the interval's share of tolerance/2. u(s) then runs Newton on l(u) - s
//             (l'(u) = |C'(u)|), kept in its interval by bisection, seeded by cubic Hermite
//             interpolation of the inverse, its interval found through a bucket index over
//             arc length (O(1) on average; docs/techniques.md 2.2). Bound: |l(u(s)) - s| and
//             the length error are within tolerance x length.
//   kTableU   look-up table variant 1 alone: l(u_i) at table_size equidistant u_i per segment
//             (exact to the tolerance), u(s) by binary search and linear interpolation. Fast, less
//             accurate; max_table_error() measures it.
//   kTableS   variant 2 alone: u at table_size equidistant arc lengths per segment (found at
//             build time by the exact inverse), u(s) by a binary search for the segment, one
//             lookup and linear interpolation.
//   kPolyline the reference estimate: polyline length with N = 2^k samples per segment,
//             doubling N until the gain is below tolerance x length (at most 2^16 per segment and
//             kMaxTableEntries in all; converged() says whether the tolerance was reached);
//             u(s) by linear interpolation along that polyline. Always underestimates.
// Immutable after construction; thread-safe; never NaN (a zero-length curve gives u = 0).
#pragma once

#include "animation/curve.h"
#include "animation/spec_problem.h"

#include <cstddef>
#include <vector>

namespace animation {

enum class ArcLengthMethod { kNewton, kTableU, kTableS, kPolyline };

// The most entries a table (kTableU, kTableS) or polyline (kPolyline) holds over the whole
// curve: segments x table_size, or segments x 2^k polyline samples. 2^22 entries of two
// doubles are 64 MiB. Tables are clamped to it (scenes/ refuses larger specs by name); the
// polyline stops doubling there and reports converged() false.
inline constexpr std::size_t kMaxTableEntries = std::size_t{1} << 22;

struct ArcLengthSpec {
  ArcLengthMethod method = ArcLengthMethod::kNewton;
  double tolerance = 1e-10;  // relative to the path length, clamped to [1e-15, 1e-2]
  int table_size = 32;       // kTableU / kTableS entries per segment, clamped to [2, 65536] and
                             // to kMaxTableEntries / segments

  // The rules: tolerance in [1e-15, 1e-2] ("/tolerance"), table_size in [2, 65536] ("/table_size").
  SpecProblems validate() const;
};

class ArcLength {
 public:
  explicit ArcLength(Curve curve, const ArcLengthSpec& spec = {});

  const Curve& curve() const { return curve_; }
  const ArcLengthSpec& spec() const { return spec_; }
  double length() const { return length_; }
  // tolerance x the quadrature length: the bound of kNewton's length and inverse (for kPolyline,
  // length() is the polyline's, slightly shorter).
  double absolute_tolerance() const { return abs_tol_; }
  // False only for kPolyline when kMaxTableEntries samples did not reach the tolerance.
  bool converged() const { return converged_; }

  // Arc length from u = 0 to u (clamped to the domain), by quadrature for every method but
  // kPolyline (which uses its polyline).
  double distance_at_param(double u) const;
  // u with distance_at_param(u) == s (s clamped to [0, length()]), by the spec's method.
  double param_at_distance(double s) const;

  // Largest |l(u(s)) - s| / length() over `samples` equidistant s, with l by quadrature:
  // the measured error of the chosen method (for kNewton it stays below the tolerance).
  double max_relative_error(int samples = 10000) const;

 private:
  struct Poly {  // C'(x) = a x^2 + b x + c on one segment
    glm::dvec3 a, b, c;
  };
  double speed(int segment, double x) const;
  double gauss5(int segment, double x0, double x1) const;
  double gauss10(int segment, double x0, double x1) const;
  void subdivide(int segment, double x0, double x1, int depth);
  void build_tables(int segments);
  void build_polyline(int segments);
  double newton_inverse(double s) const;
  double quadrature_distance(double u) const;

  Curve curve_;
  ArcLengthSpec spec_;
  std::vector<Poly> poly_;
  double length_ = 0.0;
  double abs_tol_ = 0.0;
  bool converged_ = true;
  // Quadrature intervals (kNewton and the tables' ground truth): knot_u_[k] global u and
  // knot_s_[k] the arc length there; interval k (knots k, k + 1) lies in segment knot_seg_[k + 1].
  std::vector<double> knot_u_, knot_s_;
  std::vector<int> knot_seg_;
  std::vector<int> bucket_;   // bucket j -> first interval k with knot_s_[k + 1] > j * length / buckets
  double bucket_scale_ = 0.0; // buckets / length
  // Tables. kTableU: u_table_ equidistant in u with s_table_ = l(u). kTableS: u_table_ at
  // table_size + 1 equidistant s per segment (segment i's entries start at i * table_size, the
  // last of one segment shared with the next), s_table_ = arc length at segment starts.
  // kPolyline: u_table_ and s_table_ of the final polyline.
  std::vector<double> u_table_, s_table_;
};

// The reference estimate on its own (see kPolyline): polyline length with N = 2^k
// samples per segment, doubling N until the gain is below epsilon (absolute) or k reaches max_k.
double polyline_length(const Curve& curve, double epsilon, int max_k = 24);

}  // namespace animation
