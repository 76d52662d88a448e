#include "animation/curve.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace animation {
namespace {

constexpr double kTight = 1e-12;

std::vector<glm::dvec3> random_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> step(0.2, 12.0), coord(-1.0, 1.0);
  std::vector<glm::dvec3> p;
  glm::dvec3 at(0.0);
  for (int i = 0; i < n; ++i) {
    p.push_back(at);
    at += glm::normalize(glm::dvec3(coord(rng), coord(rng), coord(rng)) + glm::dvec3(0.1)) * step(rng);
  }
  return p;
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
