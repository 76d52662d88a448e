#include "animation/curve.h"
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

std::vector<glm::dvec3> random_points(std::mt19937_64& rng, int n) {
  return test_support::random_walk(rng, n, {.step_min = 0.2, .step_max = 12.0, .y_scale = 1.0, .bias = 0.1});
}

// A NaN parameter (from a degenerate timing) evaluates at the start instead of indexing outside
// the segments; infinities clamp to the ends.
TEST(Curve, NonFiniteParametersStayInsideTheCurve) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 1, 1}};
  const Curve c = Curve::catmull_rom(p, 0.5, false);
  EXPECT_EQ(c.position(std::nan("")), c.position(0.0));
  EXPECT_EQ(c.derivative(std::nan("")), c.derivative(0.0));
  EXPECT_EQ(c.position(-std::numeric_limits<double>::infinity()), c.position(0.0));
  EXPECT_EQ(c.position(std::numeric_limits<double>::infinity()), c.position(c.u_max()));
}

TEST(Curve, CatmullRomInterpolatesEveryPointForAllAlphas) {
  std::mt19937_64 rng(7);
  for (double alpha : {0.0, 0.5, 1.0}) {
    for (bool closed : {false, true}) {
      const auto pts = random_points(rng, 7);
      const Curve c = Curve::catmull_rom(pts, alpha, closed);
      ASSERT_EQ(c.segment_count(), closed ? 7 : 6);
      for (int i = 0; i < 7; ++i) {
        if (!closed && i == 6) {
          EXPECT_LT(glm::length(c.position(6.0) - pts[6]), kTight);
          continue;
        }
        EXPECT_LT(glm::length(c.position(i) - pts[static_cast<size_t>(i)]), kTight) << alpha << " " << i;
      }
      if (closed) {
        EXPECT_LT(glm::length(c.position(7.0) - pts[0]), kTight);
      }
    }
  }
}

TEST(Curve, CatmullRomTangentDirectionIsContinuousAtKeys) {
  std::mt19937_64 rng(11);
  for (double alpha : {0.0, 0.5, 1.0}) {
    const auto pts = random_points(rng, 6);
    const Curve c = Curve::catmull_rom(pts, alpha, false);
    for (int i = 1; i < 5; ++i) {
      const glm::dvec3 before = glm::normalize(c.derivative(i - 1e-13));
      const glm::dvec3 after = glm::normalize(c.derivative(i + 1e-13));
      EXPECT_GT(glm::dot(before, after), 1.0 - 1e-9) << "alpha " << alpha << " key " << i;
    }
  }
}

TEST(Curve, UniformCatmullRomUsesHalfTheNeighbourChord) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {3, 2, 0}, {4, 0, 1}};
  const Curve c = Curve::catmull_rom(p, 0.0, false);
  // Interior key 1: tangent (P2 - P0) / 2 per unit u.
  const glm::dvec3 expected = (p[2] - p[0]) * 0.5;
  EXPECT_LT(glm::length(c.derivative(1.0 + 1e-15) - expected), 1e-9);
  EXPECT_LT(glm::length(c.derivative(2.0 - 1e-15) - (p[3] - p[1]) * 0.5), 1e-9);
}

TEST(Curve, CoincidentPointsAreMergedAndNeverNaN) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {0, 0, 0}, {5, 0, 0}, {5, 0, 0}, {5, 0, 0}, {5, 5, 0}};
  for (double alpha : {0.0, 0.5, 1.0}) {
    const Curve c = Curve::catmull_rom(p, alpha, false);
    EXPECT_EQ(c.segment_count(), 2);
    for (double u = 0.0; u <= c.u_max(); u += 0.01) {
      const glm::dvec3 x = c.position(u), d = c.derivative(u), dd = c.second_derivative(u);
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(std::isfinite(x[k]) && std::isfinite(d[k]) && std::isfinite(dd[k])) << u;
      }
    }
  }
  const std::vector<glm::dvec3> same = {{1, 2, 3}, {1, 2, 3}};
  const Curve point = Curve::catmull_rom(same, 0.5, false);
  EXPECT_EQ(point.segment_count(), 0);
  EXPECT_EQ(point.position(0.3), glm::dvec3(1, 2, 3));
  EXPECT_EQ(point.derivative(0.3), glm::dvec3(0.0));
}

TEST(Curve, LinearIsThePolyline) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {2, 0, 0}, {2, 4, 0}};
  const Curve c = Curve::linear(p, false);
  EXPECT_LT(glm::length(c.position(0.5) - glm::dvec3(1, 0, 0)), kTight);
  EXPECT_LT(glm::length(c.position(1.75) - glm::dvec3(2, 3, 0)), kTight);
  EXPECT_LT(glm::length(c.derivative(1.5) - glm::dvec3(0, 4, 0)), kTight);
  EXPECT_LT(glm::length(c.second_derivative(0.3)), kTight);
  const Curve loop = Curve::linear(p, true);
  EXPECT_EQ(loop.segment_count(), 3);
  EXPECT_LT(glm::length(loop.position(3.0) - p[0]), kTight);
}

TEST(Curve, SecondDerivativeMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  const Curve c = Curve::catmull_rom(random_points(rng, 5), 0.5, false);
  for (double u = 0.05; u < 3.95; u += 0.1) {
    const double h = 1e-5;
    const glm::dvec3 fd = (c.derivative(u + h) - c.derivative(u - h)) / (2 * h);
    EXPECT_LT(glm::length(fd - c.second_derivative(u)), 1e-5 * (1.0 + glm::length(fd))) << u;
  }
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

std::vector<glm::dvec3> uneven_points(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  return test_support::random_walk(rng, n, {.step_min = 0.3, .step_max = 15.0, .y_scale = 0.4, .bias = 1e-3});
}

TEST(KochanekBartels, ZeroTcbIsUniformCatmullRom) {
  const auto p = uneven_points(1, 6);
  for (bool closed : {false, true}) {
    const Curve kb = Curve::kochanek_bartels(p, {}, closed);
    const Curve cr = Curve::catmull_rom(p, 0.0, closed);
    ASSERT_EQ(kb.segment_count(), cr.segment_count());
    for (double u = 0.0; u <= kb.u_max(); u += 0.07) EXPECT_LT(glm::length(kb.position(u) - cr.position(u)), 1e-12);
  }
}

TEST(KochanekBartels, TangentsFollowTheFormulas) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {2, 1, 0}, {5, 1, 1}, {6, -2, 3}};
  const std::vector<glm::dvec3> tcb = {{0, 0, 0}, {0.3, -0.5, 0.7}, {-0.2, 0.4, -0.6}, {0, 0, 0}};
  const Curve c = Curve::kochanek_bartels(p, tcb, false);
  for (int i = 1; i <= 2; ++i) {
    const double T = tcb[static_cast<size_t>(i)].x, C = tcb[static_cast<size_t>(i)].y, B = tcb[static_cast<size_t>(i)].z;
    const glm::dvec3 before = p[static_cast<size_t>(i)] - p[static_cast<size_t>(i - 1)];
    const glm::dvec3 after = p[static_cast<size_t>(i + 1)] - p[static_cast<size_t>(i)];
    const glm::dvec3 d_in = (1 - T) * (1 + B) * (1 - C) / 2 * before + (1 - T) * (1 - B) * (1 + C) / 2 * after;
    const glm::dvec3 d_out = (1 - T) * (1 + B) * (1 + C) / 2 * before + (1 - T) * (1 - B) * (1 - C) / 2 * after;
    EXPECT_LT(glm::length(c.derivative(i - 1e-14) - d_in), 1e-9) << i;
    EXPECT_LT(glm::length(c.derivative(i + 1e-14) - d_out), 1e-9) << i;
    EXPECT_LT(glm::length(c.position(i) - p[static_cast<size_t>(i)]), kTight);
  }
  // Tension 1 everywhere: zero tangents at the keys.
  const std::vector<glm::dvec3> tight(4, glm::dvec3(1, 0, 0));
  const Curve t = Curve::kochanek_bartels(p, tight, false);
  EXPECT_LT(glm::length(t.derivative(1.0 + 1e-15)), 1e-12);
}

TEST(BSpline, InterpolatingPassesThroughPointsIsC2AndNaturalAtTheEnds) {
  for (bool closed : {false, true}) {
    const auto p = uneven_points(2, 7);
    const Curve c = Curve::bspline_interpolating(p, closed);
    ASSERT_EQ(c.segment_count(), closed ? 7 : 6);
    for (int i = 0; i < 7; ++i) EXPECT_LT(glm::length(c.position(i) - p[static_cast<size_t>(i)]), 1e-9) << i;
    const int joins = closed ? 7 : 6;
    for (int i = 1; i < joins; ++i) {
      EXPECT_LT(glm::length(c.derivative(i - 1e-13) - c.derivative(i + 1e-13)), 1e-8) << i;
      EXPECT_LT(glm::length(c.second_derivative(i - 1e-13) - c.second_derivative(i + 1e-13)), 1e-7) << i;
    }
    if (closed) {
      EXPECT_LT(glm::length(c.derivative(0.0) - c.derivative(c.u_max())), 1e-8);
      EXPECT_LT(glm::length(c.second_derivative(0.0) - c.second_derivative(c.u_max())), 1e-7);
    } else {
      EXPECT_LT(glm::length(c.second_derivative(0.0)), 1e-9);
      EXPECT_LT(glm::length(c.second_derivative(c.u_max())), 1e-9);
    }
  }
}

TEST(BSpline, ApproximatingUsesConsecutiveDeBoorPointsAndIsC2) {
  const auto d = uneven_points(3, 6);
  const Curve open = Curve::bspline_approximating(d, false);
  ASSERT_EQ(open.segment_count(), 3);
  EXPECT_LT(glm::length(open.position(0.0) - (d[0] + 4.0 * d[1] + d[2]) / 6.0), kTight);
  for (int i = 1; i < 3; ++i) EXPECT_LT(glm::length(open.second_derivative(i - 1e-13) - open.second_derivative(i + 1e-13)), 1e-7);
  const Curve loop = Curve::bspline_approximating(d, true);
  EXPECT_EQ(loop.segment_count(), 6);
  EXPECT_LT(glm::length(loop.position(0.0) - loop.position(6.0)), kTight);
  EXPECT_TRUE(loop.key_params().empty());
}

TEST(Bezier, ChainsCubicSegmentsThroughEveryThirdPoint) {
  const auto p = uneven_points(4, 7);
  const Curve c = Curve::bezier(p, false);
  ASSERT_EQ(c.segment_count(), 2);
  EXPECT_LT(glm::length(c.position(0.0) - p[0]), kTight);
  EXPECT_LT(glm::length(c.position(1.0) - p[3]), kTight);
  EXPECT_LT(glm::length(c.position(2.0) - p[6]), kTight);
  EXPECT_LT(glm::length(c.derivative(0.0) - 3.0 * (p[1] - p[0])), 1e-12);
  EXPECT_EQ(c.key_params(), (std::vector<double>{0.0, 1.0, 2.0}));
  const std::vector<glm::dvec3> six(p.begin(), p.begin() + 6);
  const Curve loop = Curve::bezier(six, true);
  ASSERT_EQ(loop.segment_count(), 2);
  EXPECT_LT(glm::length(loop.position(2.0) - p[0]), kTight);
  // A doubled end control point gives C' = 0 there, but the tangent stays defined.
  std::vector<glm::dvec3> q = {{0, 0, 0}, {0, 0, 0}, {1, 1, 0}, {2, 0, 0}};
  const Curve cusp = Curve::bezier(q, false);
  const glm::dvec3 t = cusp.tangent(0.0);
  EXPECT_NEAR(glm::length(t), 1.0, 1e-12);
  EXPECT_GT(glm::dot(t, glm::normalize(glm::dvec3(1, 1, 0))), 0.99);
  q = {{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {2, 0, 0}};
  EXPECT_GT(glm::dot(Curve::bezier(q, false).tangent(1.0), glm::normalize(glm::dvec3(1, -1, 0))), 0.99);
}

TEST(Curve, EveryTypeSurvivesCoincidentPointsWithoutNaN) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {0, 0, 0}, {4, 0, 0}, {4, 0, 0}, {4, 0, 0}, {4, 3, 0}, {4, 3, 0}};
  const std::vector<glm::dvec3> same(7, glm::dvec3(1, 2, 3));
  for (const auto* pts : {&p, &same}) {
    for (bool closed : {false, true}) {
      const Curve curves[] = {Curve::linear(*pts, closed), Curve::catmull_rom(*pts, 0.5, closed),
                              Curve::catmull_rom(*pts, 1.0, closed), Curve::kochanek_bartels(*pts, {}, closed),
                              Curve::bspline_interpolating(*pts, closed), Curve::bspline_approximating(*pts, closed),
                              Curve::bezier(*pts, closed)};
      for (const Curve& c : curves) {
        for (double u = 0.0; u <= std::max(c.u_max(), 0.5); u += 0.01) {
          const glm::dvec3 v[] = {c.position(u), c.derivative(u), c.second_derivative(u), c.tangent(u)};
          for (const auto& x : v) ASSERT_TRUE(std::isfinite(x.x + x.y + x.z)) << u;
          EXPECT_NEAR(glm::length(c.tangent(u)), 1.0, 1e-9);
        }
      }
    }
  }
  // Key parameters of merged points coincide.
  const Curve c = Curve::catmull_rom(p, 0.5, false);
  EXPECT_EQ(c.key_params(), (std::vector<double>{0, 0, 1, 1, 1, 2, 2}));
}

}  // namespace
}  // namespace animation
