#include "animation/arc_length.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace animation {
namespace {

// 10-point Gauss-Legendre nodes and weights on [-1, 1] (symmetric half).
constexpr std::array<double, 5> kNodes = {0.1488743389816312108848260, 0.4333953941292471907992659,
                                          0.6794095682990244062343274, 0.8650633666889845107320967,
                                          0.9739065285171717200779640};
constexpr std::array<double, 5> kWeights = {0.2955242247147528701738930, 0.2692667193099963550912269,
                                            0.2190863625159820439955349, 0.1494513491505805931457763,
                                            0.0666713443086881375935688};

double gauss10(const Curve& c, double a, double b) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (size_t i = 0; i < kNodes.size(); ++i) {
    const double dx = half * kNodes[i];
    sum += kWeights[i] * (glm::length(c.derivative(mid - dx)) + glm::length(c.derivative(mid + dx)));
  }
  return sum * half;
}

double adaptive(const Curve& c, double a, double b, double whole, double tol, int depth) {
  const double mid = 0.5 * (a + b);
  const double left = gauss10(c, a, mid), right = gauss10(c, mid, b);
  if (depth >= 40 || std::abs(left + right - whole) <= tol) return left + right;
  return adaptive(c, a, mid, left, 0.5 * tol, depth + 1) +
         adaptive(c, mid, b, right, 0.5 * tol, depth + 1);
}

}  // namespace

ArcLength::ArcLength(Curve curve, double relative_tolerance) : curve_(std::move(curve)) {
  relative_tolerance = std::clamp(relative_tolerance, 1e-15, 1e-2);
  const int n = curve_.segment_count();
  if (n == 0) return;
  u_step_ = 1.0 / kSubdivisions;
  const int intervals = n * kSubdivisions;
  // A first, fixed-rule estimate of the length sets the absolute tolerance.
  double estimate = 0.0;
  for (int k = 0; k < intervals; ++k) estimate += gauss10(curve_, k * u_step_, (k + 1) * u_step_);
  abs_tol_ = relative_tolerance * estimate;
  table_.assign(static_cast<size_t>(intervals) + 1, 0.0);
  for (int k = 0; k < intervals; ++k) {
    table_[static_cast<size_t>(k) + 1] =
        table_[static_cast<size_t>(k)] + integrate(k * u_step_, (k + 1) * u_step_);
  }
  // Report the exact count used so callers can trust the bound.
  abs_tol_ = relative_tolerance * length();
}

double ArcLength::integrate(double a, double b) const {
  if (b <= a) return 0.0;
  // Share the tolerance in proportion to the interval's parameter width.
  const double tol = std::max(abs_tol_ * (b - a) / std::max(curve_.u_max(), 1.0), 1e-300);
  return adaptive(curve_, a, b, gauss10(curve_, a, b), tol, 0);
}

double ArcLength::distance_at_param(double u) const {
  if (table_.empty()) return 0.0;
  u = std::clamp(u, 0.0, curve_.u_max());
  const size_t k = std::min(static_cast<size_t>(u / u_step_), table_.size() - 2);
  return table_[k] + integrate(static_cast<double>(k) * u_step_, u);
}

double ArcLength::param_at_distance(double s) const {
  if (table_.empty() || length() <= 0.0) return 0.0;
  s = std::clamp(s, 0.0, length());
  // Table interval holding s (variant 2 of the lecture's look-up tables, as a seed).
  const auto it = std::upper_bound(table_.begin(), table_.end(), s);
  size_t k = static_cast<size_t>(std::max<std::ptrdiff_t>(it - table_.begin() - 1, 0));
  k = std::min(k, table_.size() - 2);
  double lo = static_cast<double>(k) * u_step_, hi = lo + u_step_;
  const double s_lo = table_[k], s_hi = table_[k + 1];
  if (s_hi - s_lo <= 0.0) return lo;
  double u = lo + (s - s_lo) / (s_hi - s_lo) * u_step_;
  const double tol = std::max(abs_tol_ * 1e-2, length() * 1e-15);
  // Newton with bisection guard; l(u) measured from the interval start.
  const double a = static_cast<double>(k) * u_step_;
  for (int iter = 0; iter < 60; ++iter) {
    const double g = s_lo + integrate(a, u) - s;
    if (std::abs(g) <= tol) break;
    if (g > 0.0) hi = u; else lo = u;
    const double speed = glm::length(curve_.derivative(u));
    double next = speed > 0.0 ? u - g / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-16 * std::max(1.0, u)) break;
    u = next;
  }
  return u;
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
