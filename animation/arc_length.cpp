#include "animation/arc_length.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace animation {
namespace {

// Gauss-Legendre nodes and weights on [-1, 1], symmetric halves.
constexpr std::array<double, 5> kNodes10 = {0.1488743389816312108848260, 0.4333953941292471907992659,
                                            0.6794095682990244062343274, 0.8650633666889845107320967,
                                            0.9739065285171717200779640};
constexpr std::array<double, 5> kWeights10 = {0.2955242247147528701738930, 0.2692667193099963550912269,
                                              0.2190863625159820439955349, 0.1494513491505805931457763,
                                              0.0666713443086881375935688};
constexpr std::array<double, 2> kNodes5 = {0.5384693101056830910363144, 0.9061798459386639927976269};
constexpr std::array<double, 2> kWeights5 = {0.4786286704993664680412915, 0.2369268850561890875142640};
constexpr double kWeight5Centre = 0.5688888888888888888888889;

constexpr int kMaxDepth = 30;

}  // namespace

double ArcLength::speed(int segment, double x) const {
  const Poly& p = poly_[static_cast<std::size_t>(segment)];
  return glm::length((p.a * x + p.b) * x + p.c);
}

double ArcLength::gauss5(int segment, double x0, double x1) const {
  const double mid = 0.5 * (x0 + x1), half = 0.5 * (x1 - x0);
  double sum = kWeight5Centre * speed(segment, mid);
  for (std::size_t i = 0; i < kNodes5.size(); ++i) {
    const double dx = half * kNodes5[i];
    sum += kWeights5[i] * (speed(segment, mid - dx) + speed(segment, mid + dx));
  }
  return sum * half;
}

double ArcLength::gauss10(int segment, double x0, double x1) const {
  const double mid = 0.5 * (x0 + x1), half = 0.5 * (x1 - x0);
  double sum = 0.0;
  for (std::size_t i = 0; i < kNodes10.size(); ++i) {
    const double dx = half * kNodes10[i];
    sum += kWeights10[i] * (speed(segment, mid - dx) + speed(segment, mid + dx));
  }
  return sum * half;
}

// Splits [x0, x1] of one segment until the 5-point rule is good to abs_tol_/2 on the whole
// interval and the 10-point rule to the interval's share of abs_tol_/2; appends its knots.
void ArcLength::subdivide(int segment, double x0, double x1, int depth) {
  const double xm = 0.5 * (x0 + x1);
  const double halves = gauss10(segment, x0, xm) + gauss10(segment, xm, x1);
  const double share = 0.5 * abs_tol_ * (x1 - x0) / std::max(curve_.u_max(), 1.0);
  const bool ok5 = std::abs(gauss5(segment, x0, x1) - halves) <= 0.5 * abs_tol_;
  const bool ok10 = std::abs(gauss10(segment, x0, x1) - halves) <= share;
  if (depth < kMaxDepth && !(ok5 && ok10 && x1 - x0 <= 0.25)) {
    subdivide(segment, x0, xm, depth + 1);
    subdivide(segment, xm, x1, depth + 1);
    return;
  }
  knot_u_.push_back(segment + x1);
  knot_s_.push_back(knot_s_.back() + halves);
  knot_seg_.push_back(segment);
}

ArcLength::ArcLength(Curve curve, const ArcLengthSpec& spec) : curve_(std::move(curve)), spec_(spec) {
  spec_.tolerance = std::clamp(std::isfinite(spec_.tolerance) ? spec_.tolerance : 1e-10, 1e-15, 1e-2);
  const int n = curve_.segment_count();
  if (n == 0) return;
  const auto most_per_segment = static_cast<int>(std::min<std::size_t>(65536, kMaxTableEntries / static_cast<std::size_t>(n)));
  spec_.table_size = std::clamp(spec_.table_size, 2, std::max(2, most_per_segment));
  for (const BezierSegment& b : curve_.segments()) {
    // C'(x) = 3 [ (1-x)^2 (b1-b0) + 2 x (1-x) (b2-b1) + x^2 (b3-b2) ]
    const glm::dvec3 d0 = 3.0 * (b[1] - b[0]), d1 = 3.0 * (b[2] - b[1]), d2 = 3.0 * (b[3] - b[2]);
    poly_.push_back({d0 - 2.0 * d1 + d2, 2.0 * (d1 - d0), d0});
  }
  // A first estimate of the length sets the absolute tolerance.
  double estimate = 0.0;
  for (int i = 0; i < n; ++i)
    for (int q = 0; q < 4; ++q) estimate += gauss10(i, q * 0.25, (q + 1) * 0.25);
  abs_tol_ = spec_.tolerance * estimate;
  if (!(abs_tol_ > 0.0)) {  // a zero-length curve
    abs_tol_ = 0.0;
    return;
  }
  knot_u_ = {0.0};
  knot_s_ = {0.0};
  knot_seg_ = {0};
  for (int i = 0; i < n; ++i) subdivide(i, 0.0, 1.0, 0);
  length_ = knot_s_.back();
  abs_tol_ = spec_.tolerance * length_;

  // Bucket index over arc length for O(1) interval lookup.
  const std::size_t intervals = knot_u_.size() - 1;
  const std::size_t buckets = std::max<std::size_t>(intervals, 1);
  bucket_scale_ = static_cast<double>(buckets) / length_;
  bucket_.resize(buckets);
  std::size_t k = 0;
  for (std::size_t j = 0; j < buckets; ++j) {
    const double s = static_cast<double>(j) / bucket_scale_;
    while (k + 1 < intervals && knot_s_[k + 1] <= s) ++k;
    bucket_[j] = static_cast<int>(k);
  }

  switch (spec_.method) {
    case ArcLengthMethod::kNewton: break;
    case ArcLengthMethod::kTableU:
    case ArcLengthMethod::kTableS: build_tables(n); break;
    case ArcLengthMethod::kPolyline: build_polyline(n); break;
  }
}

// The look-up tables over the whole curve (kTableU: l at equidistant u; kTableS: u
// at equidistant l per segment), table_size entries per segment.
void ArcLength::build_tables(int n) {
  const std::size_t m = static_cast<std::size_t>(spec_.table_size) * static_cast<std::size_t>(n);
  // Variant 1: l(u_i) at equidistant u_i (exact to the tolerance).
  std::vector<double> u1(m + 1), s1(m + 1);
  for (std::size_t i = 0; i <= m; ++i) {
    u1[i] = curve_.u_max() * static_cast<double>(i) / static_cast<double>(m);
    s1[i] = quadrature_distance(u1[i]);
  }
  if (spec_.method == ArcLengthMethod::kTableU) {
    u_table_ = std::move(u1);
    s_table_ = std::move(s1);
    return;
  }
  // Variant 2: u at equidistant s, per segment so that no table interval straddles a
  // segment join (where |C'| may jump and u(s) has a kink that interpolation would smear).
  // The entries come from the exact inverse.
  const std::size_t per = static_cast<std::size_t>(spec_.table_size);
  u_table_.resize(m + 1);
  s_table_.resize(static_cast<std::size_t>(n) + 1);  // arc length at each segment start
  for (int seg = 0; seg <= n; ++seg) s_table_[static_cast<std::size_t>(seg)] = s1[static_cast<std::size_t>(seg) * per];
  for (int seg = 0; seg < n; ++seg) {
    const double a = s_table_[static_cast<std::size_t>(seg)], b = s_table_[static_cast<std::size_t>(seg) + 1];
    for (std::size_t j = 0; j <= per; ++j) {
      const double target = a + (b - a) * static_cast<double>(j) / static_cast<double>(per);
      u_table_[static_cast<std::size_t>(seg) * per + j] =
          j == 0 ? seg : (j == per ? seg + 1.0 : std::clamp(newton_inverse(target), double(seg), seg + 1.0));
    }
  }
}

// The polyline of 2^k samples per segment, doubled until the gain is below the tolerance or the
// next doubling would pass kMaxTableEntries (converged_ false).
void ArcLength::build_polyline(int n) {
  const double eps = abs_tol_;
  std::vector<double> u, s;
  double previous = -1.0;
  converged_ = false;
  for (int k2 = 0; k2 <= 16; ++k2) {
    const std::size_t samples = (std::size_t{1} << k2) * static_cast<std::size_t>(n);
    if (k2 > 0 && samples > kMaxTableEntries) break;
    u.assign(samples + 1, 0.0);
    s.assign(samples + 1, 0.0);
    glm::dvec3 last = curve_.position(0.0);
    for (std::size_t i = 1; i <= samples; ++i) {
      u[i] = curve_.u_max() * static_cast<double>(i) / static_cast<double>(samples);
      const glm::dvec3 p = curve_.position(u[i]);
      s[i] = s[i - 1] + glm::length(p - last);
      last = p;
    }
    if (previous >= 0.0 && s.back() - previous < eps) {
      converged_ = true;
      break;
    }
    previous = s.back();
  }
  u_table_ = std::move(u);
  s_table_ = std::move(s);
  length_ = s_table_.back();
}

double ArcLength::quadrature_distance(double u) const {
  if (knot_u_.empty()) return 0.0;
  u = std::clamp(u, 0.0, curve_.u_max());
  const auto it = std::upper_bound(knot_u_.begin(), knot_u_.end(), u);
  const std::size_t k = std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - knot_u_.begin() - 1, 0)),
                                 knot_u_.size() - 2);
  const int seg = knot_seg_[k + 1];
  const double x0 = knot_u_[k] - seg, x1 = std::min(u - seg, 1.0);
  return knot_s_[k] + (x1 > x0 ? gauss5(seg, x0, x1) : 0.0);
}

double ArcLength::distance_at_param(double u) const {
  if (spec_.method != ArcLengthMethod::kPolyline) return quadrature_distance(u);
  if (u_table_.size() < 2) return 0.0;
  u = u > 0.0 ? std::min(u, curve_.u_max()) : 0.0;  // NaN to 0, not through a cast to an index
  const double f = u / curve_.u_max() * static_cast<double>(u_table_.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(f), u_table_.size() - 2);
  return s_table_[i] + (f - static_cast<double>(i)) * (s_table_[i + 1] - s_table_[i]);
}

double ArcLength::newton_inverse(double s) const {
  const std::size_t intervals = knot_u_.size() - 1;
  std::size_t k = static_cast<std::size_t>(
      bucket_[std::min(static_cast<std::size_t>(s * bucket_scale_), bucket_.size() - 1)]);
  while (k + 1 < intervals && knot_s_[k + 1] <= s) ++k;
  const int seg = knot_seg_[k + 1];
  const double s0 = knot_s_[k], s1 = knot_s_[k + 1];
  double lo = knot_u_[k] - seg, hi = knot_u_[k + 1] - seg;  // local x of the interval
  const double h = s1 - s0;
  if (!(h > 0.0)) return knot_u_[k];
  // Seed: cubic Hermite interpolation of x(s) with slopes 1 / |C'| at the knots (when finite).
  const double w = (s - s0) / h;
  const double v0 = speed(seg, lo), v1 = speed(seg, hi);
  double x;
  if (v0 > 0.0 && v1 > 0.0) {
    const double m0 = h / v0, m1 = h / v1;
    const double w2 = w * w, w3 = w2 * w;
    x = (2 * w3 - 3 * w2 + 1) * lo + (w3 - 2 * w2 + w) * m0 + (-2 * w3 + 3 * w2) * hi + (w3 - w2) * m1;
  } else {
    x = lo + w * (hi - lo);
  }
  if (!(x > lo && x < hi)) x = lo + w * (hi - lo);
  const double x_start = lo;
  const double tol = 0.5 * abs_tol_;
  for (int iter = 0; iter < 60; ++iter) {
    const double g = s0 + gauss5(seg, x_start, x) - s;
    if (std::abs(g) <= tol) break;
    if (g > 0.0) hi = x;
    else lo = x;
    const double v = speed(seg, x);
    double next = v > 0.0 ? x - g / v : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 4e-16) break;
    x = next;
  }
  return seg + x;
}

double ArcLength::param_at_distance(double s) const {
  if (!(length_ > 0.0)) return 0.0;
  if (s >= length_) return curve_.u_max();
  if (!(s > 0.0)) s = 0.0;  // also NaN: every lookup below casts s to an index
  switch (spec_.method) {
    case ArcLengthMethod::kNewton: return newton_inverse(s);
    case ArcLengthMethod::kTableS: {
      // Segment by binary search over the segment start lengths, then one table lookup.
      const auto it = std::upper_bound(s_table_.begin(), s_table_.end(), s);
      const std::size_t seg = std::clamp<std::size_t>(static_cast<std::size_t>(it - s_table_.begin()), 1, s_table_.size() - 1) - 1;
      const double a = s_table_[seg], b = s_table_[seg + 1];
      const std::size_t per = static_cast<std::size_t>(spec_.table_size);
      const double f = b > a ? std::clamp((s - a) / (b - a), 0.0, 1.0) * static_cast<double>(per) : 0.0;
      const std::size_t j = std::min(static_cast<std::size_t>(f), per - 1);
      const double* u = &u_table_[seg * per];
      return u[j] + (f - static_cast<double>(j)) * (u[j + 1] - u[j]);
    }
    case ArcLengthMethod::kTableU:
    case ArcLengthMethod::kPolyline: {
      const auto it = std::upper_bound(s_table_.begin(), s_table_.end(), s);
      const std::size_t i =
          std::clamp<std::size_t>(static_cast<std::size_t>(it - s_table_.begin()), 1, s_table_.size() - 1) - 1;
      const double ds = s_table_[i + 1] - s_table_[i];
      const double w = ds > 0.0 ? std::clamp((s - s_table_[i]) / ds, 0.0, 1.0) : 0.0;
      return u_table_[i] + w * (u_table_[i + 1] - u_table_[i]);
    }
  }
  return newton_inverse(s);
}

double ArcLength::max_relative_error(int samples) const {
  if (!(length_ > 0.0)) return 0.0;
  samples = std::max(samples, 2);
  double worst = 0.0;
  for (int i = 0; i <= samples; ++i) {
    const double s = length_ * i / samples;
    worst = std::max(worst, std::abs(quadrature_distance(param_at_distance(s)) - s));
  }
  return worst / length_;
}

double polyline_length(const Curve& curve, double epsilon, int max_k) {
  const int n = curve.segment_count();
  if (n == 0) return 0.0;
  double previous = 0.0;
  for (int k = 0; k <= max_k; ++k) {
    const long samples = (1L << k) * n;
    double len = 0.0;
    glm::dvec3 last = curve.position(0.0);
    for (long i = 1; i <= samples; ++i) {
      const glm::dvec3 p = curve.position(static_cast<double>(i) * n / static_cast<double>(samples));
      len += glm::length(p - last);
      last = p;
    }
    if (k > 0 && len - previous < epsilon) return len;
    previous = len;
  }
  return previous;
}

}  // namespace animation

namespace animation {

SpecProblems ArcLengthSpec::validate() const {
  SpecProblems p;
  if (!(tolerance >= 1e-15 && tolerance <= 1e-2)) p.push_back({"/tolerance", "expected a relative tolerance in [1e-15, 1e-2]"});
  if (table_size < 2 || table_size > 65536) p.push_back({"/table_size", "expected table entries per segment in [2, 65536]"});
  return p;
}

}  // namespace animation
