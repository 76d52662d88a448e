#include "animation/ffd2d.h"
#include "tests/test_math.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace animation {
namespace {

using test_support::kTight;

// A curved but not folded lattice over [0, w] x [0, h]: every control point moved by up to
// `amount` of a cell in a seeded random direction.
Ffd2d curved(int m, int n, double w, double h, double amount, std::mt19937_64& rng) {
  const Ffd2d id = Ffd2d::identity(m, n, {0.0, 0.0}, {w, h});
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<glm::dvec2> c = id.points();
  for (glm::dvec2& p : c) p += amount * glm::dvec2(d(rng) * w / m, d(rng) * h / n);
  return *Ffd2d::create(m, n, c);
}

TEST(Ffd2d, IdentityControlPointsFollowTheLectureFormula) {
  const Ffd2d f = Ffd2d::identity(3, 2, {-2.0, 1.0}, {6.0, 5.0});
  ASSERT_EQ(f.points().size(), 12u);
  for (int j = 0; j <= 2; ++j) {
    for (int i = 0; i <= 3; ++i) {
      const glm::dvec2 p = f.points()[f.index(i, j)];
      EXPECT_DOUBLE_EQ(p.x, (1.0 - i / 3.0) * -2.0 + i / 3.0 * 6.0);
      EXPECT_DOUBLE_EQ(p.y, (1.0 - j / 2.0) * 1.0 + j / 2.0 * 5.0);
    }
  }
}

TEST(Ffd2d, IdentityLatticeMapsTheUnitSquareOntoTheRectangle) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto [m, n] : {std::pair{1, 1}, std::pair{3, 3}, std::pair{2, 5}, std::pair{7, 4}}) {
    const glm::dvec2 lo(-3.0, 2.0), hi(5.0, 9.0);
    const Ffd2d f = Ffd2d::identity(m, n, lo, hi);
    for (int k = 0; k < 200; ++k) {
      const glm::dvec2 st(u(rng), u(rng));
      const glm::dvec2 expect = lo + st * (hi - lo);
      EXPECT_LT(glm::length(f.evaluate(st) - expect), kTight * 10) << m << "x" << n;
      const glm::dmat2 j = f.jacobian(st);
      EXPECT_NEAR(j[0].x, hi.x - lo.x, kTight * 10);
      EXPECT_NEAR(j[0].y, 0.0, kTight * 10);
      EXPECT_NEAR(j[1].x, 0.0, kTight * 10);
      EXPECT_NEAR(j[1].y, hi.y - lo.y, kTight * 10);
    }
  }
}

TEST(Ffd2d, CornersAreInterpolatedAndBernsteinSumsToOne) {
  std::mt19937_64 rng(5);
  const Ffd2d f = curved(3, 4, 10.0, 8.0, 0.4, rng);
  EXPECT_LT(glm::length(f.evaluate({0, 0}) - f.points()[f.index(0, 0)]), kTight);
  EXPECT_LT(glm::length(f.evaluate({1, 0}) - f.points()[f.index(3, 0)]), kTight);
  EXPECT_LT(glm::length(f.evaluate({0, 1}) - f.points()[f.index(0, 4)]), kTight);
  EXPECT_LT(glm::length(f.evaluate({1, 1}) - f.points()[f.index(3, 4)]), kTight);
  // Moving every control point by d moves the whole surface by d (partition of unity).
  std::vector<glm::dvec2> c = f.points();
  for (glm::dvec2& p : c) p += glm::dvec2(1.5, -2.5);
  const Ffd2d g = *Ffd2d::create(3, 4, c);
  for (double s : {0.0, 0.3, 0.77, 1.0}) {
    for (double t : {0.0, 0.5, 0.91}) EXPECT_LT(glm::length(g.evaluate({s, t}) - f.evaluate({s, t}) - glm::dvec2(1.5, -2.5)), 1e-12);
  }
}

TEST(Ffd2d, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (auto [m, n] : {std::pair{1, 2}, std::pair{3, 3}, std::pair{5, 2}}) {
    const Ffd2d f = curved(m, n, 64.0, 36.0, 0.45, rng);
    for (int k = 0; k < 50; ++k) {
      const glm::dvec2 st(u(rng), u(rng));
      const double h = 1e-6;
      const glm::dvec2 ds = (f.evaluate(st + glm::dvec2(h, 0)) - f.evaluate(st - glm::dvec2(h, 0))) / (2 * h);
      const glm::dvec2 dt = (f.evaluate(st + glm::dvec2(0, h)) - f.evaluate(st - glm::dvec2(0, h))) / (2 * h);
      const glm::dmat2 j = f.jacobian(st);
      EXPECT_LT(glm::length(j[0] - ds), 1e-6);
      EXPECT_LT(glm::length(j[1] - dt), 1e-6);
    }
  }
}

TEST(Ffd2d, CreateRejectsBadDegreesCountsAndNonFinitePoints) {
  const std::vector<glm::dvec2> nine(9, glm::dvec2(0.0));
  EXPECT_TRUE(Ffd2d::create(2, 2, nine).has_value());
  EXPECT_FALSE(Ffd2d::create(3, 2, nine).has_value());
  EXPECT_FALSE(Ffd2d::create(0, 8, nine).has_value());
  EXPECT_FALSE(Ffd2d::create(Ffd2d::kMaxDegree + 1, 1, std::vector<glm::dvec2>(2 * (Ffd2d::kMaxDegree + 2))).has_value());
  std::vector<glm::dvec2> bad = nine;
  bad[4].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Ffd2d::create(2, 2, bad).has_value());
}

TEST(Ffd2d, LerpReachesBothEndsExactly) {
  std::mt19937_64 rng(2);
  const Ffd2d a = curved(3, 3, 32, 18, 0.3, rng), b = curved(3, 3, 32, 18, 0.3, rng);
  EXPECT_EQ(Ffd2d::lerp(a, b, 0.0).points(), a.points());
  EXPECT_EQ(Ffd2d::lerp(a, b, 1.0).points(), b.points());
  const Ffd2d half = Ffd2d::lerp(a, b, 0.5);
  for (std::size_t k = 0; k < a.points().size(); ++k) EXPECT_LT(glm::length(half.points()[k] - 0.5 * (a.points()[k] + b.points()[k])), kTight);
}

TEST(Ffd2d, NewtonInversionRoundTripsOnCurvedLattices) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int total = 0;
  for (auto [m, n] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{3, 3}, std::pair{4, 2}, std::pair{6, 6}}) {
    for (int lattice = 0; lattice < 4; ++lattice) {
      const Ffd2d f = curved(m, n, 640.0, 360.0, 0.35, rng);
      for (int k = 0; k < 250; ++k, ++total) {
        const glm::dvec2 st(u(rng), u(rng));
        const glm::dvec2 x = f.evaluate(st);
        const Ffd2dInverse r = f.invert(x);
        ASSERT_TRUE(r.ok) << m << "x" << n << " st " << st.x << "," << st.y << " residual " << r.residual;
        EXPECT_LE(glm::length(f.evaluate(r.st) - x), f.tolerance());
        EXPECT_LT(f.tolerance(), 2e-9);  // pixels, for a lattice over about 640 x 360
        // The lattice does not fold, so the preimage is the one we started from.
        EXPECT_LT(glm::length(r.st - st), 1e-9);
        // With a neighbouring guess too (the image morph's row chain).
        const Ffd2dInverse g = f.invert(x, st + glm::dvec2(0.01, -0.01));
        ASSERT_TRUE(g.ok);
        EXPECT_LE(glm::length(f.evaluate(g.st) - x), f.tolerance());
      }
    }
  }
  EXPECT_EQ(total, 5000);
}

TEST(Ffd2d, InversionReportsPointsOutsideTheLatticeAndNonFiniteInput) {
  // A lattice covering only the left half of [0, 100]^2: points on the right have no preimage.
  const Ffd2d f = Ffd2d::identity(3, 3, {0.0, 0.0}, {50.0, 100.0});
  const Ffd2dInverse in = f.invert({25.0, 40.0});
  ASSERT_TRUE(in.ok);
  EXPECT_NEAR(in.st.x, 0.5, 1e-12);
  EXPECT_NEAR(in.st.y, 0.4, 1e-12);
  const Ffd2dInverse out = f.invert({75.0, 40.0});
  EXPECT_FALSE(out.ok);
  EXPECT_GT(out.st.x, 1.0);  // the best candidate, outside the domain
  EXPECT_FALSE(f.invert({std::numeric_limits<double>::quiet_NaN(), 1.0}).ok);
  EXPECT_FALSE(f.invert({std::numeric_limits<double>::infinity(), 1.0}).ok);
  // A fully collapsed lattice (every point the same) has a singular Jacobian: no crash, no NaN.
  const Ffd2d flat = *Ffd2d::create(2, 2, std::vector<glm::dvec2>(9, glm::dvec2(3.0, 3.0)));
  const Ffd2dInverse r = flat.invert({4.0, 4.0});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(std::isfinite(r.st.x) && std::isfinite(r.st.y));
}

}  // namespace
}  // namespace animation
