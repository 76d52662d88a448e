// animation/ffd2d.h: 2D free-form deformation, a Bezier-surface lattice over a rectangle
// (techniques.md section 5: the planar form of Sederberg & Parry's FFD, used for image morphing).
//
//   auto f = animation::Ffd2d::identity(3, 3, {0, 0}, {640, 360});   // F(s, t) = the rectangle
//   std::vector<glm::dvec2> c = f.points();  c[f.index(1, 2)] += glm::dvec2(12, -5);
//   animation::Ffd2d g = *animation::Ffd2d::create(3, 3, c);
//   glm::dvec2 x = g.evaluate({0.25, 0.5});                          // (s, t) in [0, 1]^2
//   animation::Ffd2dInverse r = g.invert(x);                         // r.ok, r.st ~ (0.25, 0.5)
//
// F(s, t) = sum_i sum_j C_ij B_i^m(s) B_j^n(t), Bernstein polynomials of degree m along s (x) and
// n along t (y), (m + 1)(n + 1) control points C_ij stored at index(i, j) = j (m + 1) + i.
// The identity lattice over [lo, hi] has C_ij = ((1 - i/m) lo.x + i/m hi.x, (1 - j/n) lo.y +
// j/n hi.y), so that F(s, t) = lo + (s, t) (hi - lo) (Bernstein polynomials reproduce linear
// functions). Immutable and thread-safe; evaluation is pure and never throws.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

#include <optional>
#include <vector>

namespace animation {

// The result of Ffd2d::invert.
struct Ffd2dInverse {
  glm::dvec2 st{0.0};   // the parameters found, in [0, 1]^2 when ok
  bool ok = false;      // |F(st) - x| <= tolerance() with st in [0, 1]^2
  double residual = 0;  // |F(st) - x| of the best candidate, in the lattice's units
  int iterations = 0;   // Newton steps taken over all starts
};

class Ffd2d {
 public:
  static constexpr int kMaxDegree = 16;

  // The identity lattice of degree (m, n) over the rectangle [lo, hi] (1 <= m, n <= kMaxDegree;
  // lo < hi componentwise is the useful case, but any corners are accepted).
  static Ffd2d identity(int m, int n, const glm::dvec2& lo, const glm::dvec2& hi);
  // A lattice from its control points (index(i, j) order). nullopt when a degree is outside
  // [1, kMaxDegree], the count is not (m + 1)(n + 1), or a point is not finite.
  static std::optional<Ffd2d> create(int m, int n, std::vector<glm::dvec2> points);
  // C(t) = (1 - t) a + t b per control point: the in-between lattice of image morphing.
  // a and b must have the same degrees (else a is returned unchanged).
  static Ffd2d lerp(const Ffd2d& a, const Ffd2d& b, double t);

  int degree_s() const { return m_; }
  int degree_t() const { return n_; }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(m_ + 1) + static_cast<std::size_t>(i); }
  const std::vector<glm::dvec2>& points() const { return points_; }

  // F(s, t); defined for any (s, t), the deformation proper is (s, t) in [0, 1]^2.
  glm::dvec2 evaluate(const glm::dvec2& st) const;
  // The Jacobian dF/d(s, t): column 0 is dF/ds, column 1 is dF/dt.
  glm::dmat2 jacobian(const glm::dvec2& st) const;

  // Absolute tolerance of invert(): 1e-12 x the diagonal of the control points' bounding box
  // (at least 1e-12), e.g. 7e-10 pixels for a lattice over a 640 x 360 image.
  double tolerance() const { return tolerance_; }
  // Finds (s, t) in [0, 1]^2 with F(s, t) = x by damped Newton iteration (backtracking on
  // |F - x|), first from `guess` when given (e.g. the neighbouring pixel's solution), then, as
  // the fallback, from the nearest points of a precomputed (4 max(m, n) + 1)^2 parameter grid.
  // Fails (ok = false) when x is not covered by F([0, 1]^2), or no start converges (a singular
  // Jacobian, or more than 40 steps). Where the lattice folds over itself a point has several
  // preimages; the one reached first is returned. Never NaN: non-finite x fails.
  Ffd2dInverse invert(const glm::dvec2& x, const std::optional<glm::dvec2>& guess = std::nullopt) const;

 private:
  Ffd2d(int m, int n, std::vector<glm::dvec2> points);
  bool newton(const glm::dvec2& x, glm::dvec2 st, Ffd2dInverse& out) const;

  int m_ = 1, n_ = 1;
  std::vector<glm::dvec2> points_;
  std::vector<double> binom_s_, binom_t_, binom_s1_, binom_t1_;  // C(m, i), C(n, j), C(m - 1, i), C(n - 1, j)
  double tolerance_ = 1e-12;
  int grid_ = 1;                            // grid cells per side
  std::vector<glm::dvec2> grid_values_;     // F at (a / grid_, b / grid_), index b (grid_ + 1) + a
};

}  // namespace animation
