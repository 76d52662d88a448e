#include "animation/ffd2d.h"
#include "portable/constants.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace animation {
namespace {

std::vector<double> binomials(int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 1.0);
  for (int k = 1; k <= n; ++k) c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k - 1)] * (n - k + 1) / k;
  return c;
}

// Bernstein polynomials B_k^n(x), k = 0..n, into b (size n + 1), with binomials c of degree n.
void bernstein(int n, double x, const double* c, double* b) {
  std::array<double, Ffd2d::kMaxDegree + 1> xp{}, yp{};
  xp[0] = yp[0] = 1.0;
  for (int k = 1; k <= n; ++k) {
    xp[static_cast<std::size_t>(k)] = xp[static_cast<std::size_t>(k - 1)] * x;
    yp[static_cast<std::size_t>(k)] = yp[static_cast<std::size_t>(k - 1)] * (1.0 - x);
  }
  for (int k = 0; k <= n; ++k) b[k] = c[k] * xp[static_cast<std::size_t>(k)] * yp[static_cast<std::size_t>(n - k)];
}

constexpr double kDomainSlack = 1e-9;  // parameters this far outside [0, 1] still count as inside

}  // namespace

Ffd2d::Ffd2d(int m, int n, std::vector<glm::dvec2> points)
    : m_(m), n_(n), points_(std::move(points)), binom_s_(binomials(m)), binom_t_(binomials(n)), binom_s1_(binomials(m - 1)), binom_t1_(binomials(n - 1)) {
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::dvec2& p : points_) lo = glm::min(lo, p), hi = glm::max(hi, p);
  tolerance_ = std::max(constants::kRelativeEpsilon, constants::kRelativeEpsilon * glm::length(hi - lo));
  grid_ = 4 * std::max(m_, n_);
  grid_values_.reserve(static_cast<std::size_t>((grid_ + 1) * (grid_ + 1)));
  for (int b = 0; b <= grid_; ++b) {
    for (int a = 0; a <= grid_; ++a) grid_values_.push_back(evaluate({static_cast<double>(a) / grid_, static_cast<double>(b) / grid_}));
  }
}

Ffd2d Ffd2d::identity(int m, int n, const glm::dvec2& lo, const glm::dvec2& hi) {
  m = std::clamp(m, 1, kMaxDegree);
  n = std::clamp(n, 1, kMaxDegree);
  std::vector<glm::dvec2> c(static_cast<std::size_t>((m + 1) * (n + 1)));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= m; ++i) {
      const double u = static_cast<double>(i) / m, v = static_cast<double>(j) / n;
      c[static_cast<std::size_t>(j * (m + 1) + i)] = {(1.0 - u) * lo.x + u * hi.x, (1.0 - v) * lo.y + v * hi.y};
    }
  }
  return Ffd2d(m, n, std::move(c));
}

std::optional<Ffd2d> Ffd2d::create(int m, int n, std::vector<glm::dvec2> points) {
  if (m < 1 || n < 1 || m > kMaxDegree || n > kMaxDegree) return std::nullopt;
  if (points.size() != static_cast<std::size_t>((m + 1) * (n + 1))) return std::nullopt;
  for (const glm::dvec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  }
  return Ffd2d(m, n, std::move(points));
}

Ffd2d Ffd2d::lerp(const Ffd2d& a, const Ffd2d& b, double t) {
  if (a.m_ != b.m_ || a.n_ != b.n_) return a;
  std::vector<glm::dvec2> c(a.points_.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = (1.0 - t) * a.points_[k] + t * b.points_[k];
  return Ffd2d(a.m_, a.n_, std::move(c));
}

glm::dvec2 Ffd2d::evaluate(const glm::dvec2& st) const {
  std::array<double, kMaxDegree + 1> bs{}, bt{};
  bernstein(m_, st.x, binom_s_.data(), bs.data());
  bernstein(n_, st.y, binom_t_.data(), bt.data());
  glm::dvec2 out(0.0);
  for (int j = 0; j <= n_; ++j) {
    glm::dvec2 row(0.0);
    for (int i = 0; i <= m_; ++i) row += bs[static_cast<std::size_t>(i)] * points_[index(i, j)];
    out += bt[static_cast<std::size_t>(j)] * row;
  }
  return out;
}

glm::dmat2 Ffd2d::jacobian(const glm::dvec2& st) const {
  // dB_i^m/ds = m (B_{i-1}^{m-1} - B_i^{m-1}): sums of control point differences.
  std::array<double, kMaxDegree + 1> bs{}, bt{}, ds{}, dt{};
  bernstein(m_, st.x, binom_s_.data(), bs.data());
  bernstein(n_, st.y, binom_t_.data(), bt.data());
  bernstein(m_ - 1, st.x, binom_s1_.data(), ds.data());
  bernstein(n_ - 1, st.y, binom_t1_.data(), dt.data());
  glm::dvec2 fs(0.0), ft(0.0);
  for (int j = 0; j <= n_; ++j) {
    for (int i = 0; i < m_; ++i) {
      fs += (bt[static_cast<std::size_t>(j)] * ds[static_cast<std::size_t>(i)]) * (points_[index(i + 1, j)] - points_[index(i, j)]);
    }
  }
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i <= m_; ++i) {
      ft += (bs[static_cast<std::size_t>(i)] * dt[static_cast<std::size_t>(j)]) * (points_[index(i, j + 1)] - points_[index(i, j)]);
    }
  }
  return glm::dmat2(static_cast<double>(m_) * fs, static_cast<double>(n_) * ft);
}

bool Ffd2d::newton(const glm::dvec2& x, glm::dvec2 st, Ffd2dInverse& out) const {
  glm::dvec2 r = evaluate(st) - x;
  double e = glm::length(r);
  for (int it = 0; it < 40 && e > tolerance_; ++it) {
    const glm::dmat2 j = jacobian(st);
    const double det = glm::determinant(j);
    const double scale = glm::length(j[0]) * glm::length(j[1]);
    if (!(std::abs(det) > 1e-14 * scale) || !std::isfinite(det)) break;
    const glm::dvec2 step = -(glm::inverse(j) * r);
    double lambda = 1.0;
    bool accepted = false;
    for (int k = 0; k < 16; ++k, lambda *= 0.5) {
      const glm::dvec2 cand = st + lambda * step;
      const glm::dvec2 rc = evaluate(cand) - x;
      const double ec = glm::length(rc);
      if (ec < e) {
        st = cand, r = rc, e = ec, accepted = true;
        break;
      }
    }
    ++out.iterations;
    if (!accepted) break;
  }
  const bool inside = st.x >= -kDomainSlack && st.x <= 1.0 + kDomainSlack && st.y >= -kDomainSlack && st.y <= 1.0 + kDomainSlack;
  if (e < out.residual) out.st = st, out.residual = e;
  if (e <= tolerance_ && inside) {
    out.st = st, out.residual = e, out.ok = true;
    return true;
  }
  return false;
}

Ffd2dInverse Ffd2d::invert(const glm::dvec2& x, const std::optional<glm::dvec2>& guess) const {
  Ffd2dInverse out;
  out.residual = std::numeric_limits<double>::infinity();
  if (!std::isfinite(x.x) || !std::isfinite(x.y)) return out;
  if (guess && std::isfinite(guess->x) && std::isfinite(guess->y) && newton(x, *guess, out)) return out;
  // Fallback: the nearest grid samples of F as starts, closest first.
  constexpr std::size_t kStarts = 4;
  std::array<std::pair<double, std::size_t>, kStarts> best{};
  best.fill({std::numeric_limits<double>::infinity(), 0});
  for (std::size_t k = 0; k < grid_values_.size(); ++k) {
    const glm::dvec2 d = grid_values_[k] - x;
    const double d2 = glm::dot(d, d);
    if (d2 >= best.back().first) continue;
    best.back() = {d2, k};
    std::sort(best.begin(), best.end());
  }
  for (const auto& [d2, k] : best) {
    if (!std::isfinite(d2)) break;
    const auto a = static_cast<int>(k % static_cast<std::size_t>(grid_ + 1)), b = static_cast<int>(k / static_cast<std::size_t>(grid_ + 1));
    if (newton(x, {static_cast<double>(a) / grid_, static_cast<double>(b) / grid_}, out)) return out;
  }
  return out;
}

}  // namespace animation
