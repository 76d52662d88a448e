#include "animation/arc_length.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace animation {
namespace {

// |B'(x)| of one Bezier segment, evaluated from its control points (not through Curve, so
// segment ends are never attributed to the neighbouring segment).
long double segment_speed(const BezierSegment& b, long double x) {
  const long double y = 1.0L - x;
  long double sq = 0.0L;
  for (int k = 0; k < 3; ++k) {
    const long double d = 3.0L * (y * y * (b[1][k] - b[0][k]) + 2.0L * y * x * (b[2][k] - b[1][k]) + x * x * (b[3][k] - b[2][k]));
    sq += d * d;
  }
  return std::sqrt(sq);
}

// Reference length by composite Simpson in long double with many intervals per segment.
long double reference_length(const Curve& c, int n = 100000) {
  long double total = 0.0L;
  for (const BezierSegment& b : c.segments()) {
    const long double h = 1.0L / n;
    long double sum = 0.0L;
    for (int i = 0; i <= n; ++i) {
      const long double w = (i == 0 || i == n) ? 1.0L : (i % 2 ? 4.0L : 2.0L);
      sum += w * segment_speed(b, i * h);
    }
    total += sum * h / 3.0L;
  }
  return total;
}

TEST(ArcLength, StraightLineLengthIsExact) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {3, 4, 0}, {3, 4, 12}};
  // Catmull-Rom through collinear-ish points is not straight; a linear path is.
  const ArcLength al(Curve::linear(p, false));
  EXPECT_LT(std::abs(al.length() - 17.0) / 17.0, 1e-9);
  // A Catmull-Rom through collinear points is a straight segment with varying speed.
  const std::vector<glm::dvec3> line = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {6, 0, 0}};
  const ArcLength cr(Curve::catmull_rom(line, 0.5, false));
  EXPECT_LT(std::abs(cr.length() - 6.0) / 6.0, 1e-9);
}

TEST(ArcLength, CircleLikePathMatchesHighPrecisionIntegration) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 8.0;
    p.push_back({10.0 * std::cos(a), 0.3 * i, 10.0 * std::sin(a)});
  }
  for (double alpha : {0.0, 0.5, 1.0}) {
    const Curve c = Curve::catmull_rom(p, alpha, true);
    const ArcLength al(c);
    const long double ref = reference_length(c);
    EXPECT_LT(std::abs(static_cast<long double>(al.length()) - ref) / ref, 1e-9L) << alpha;
    EXPECT_NEAR(polyline_length(c, 1e-9), al.length(), 1e-6 * al.length());
  }
}

TEST(ArcLength, InverseIsConsistentOnRandomUnevenPaths) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-20.0, 20.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<glm::dvec3> p;
    for (int i = 0; i < 6; ++i) p.push_back({coord(rng), coord(rng) * 0.3, coord(rng)});
    for (double alpha : {0.0, 0.5, 1.0}) {
      const ArcLength al(Curve::catmull_rom(p, alpha, false));
      const double L = al.length();
      double last_u = 0.0;
      for (int k = 0; k <= 200; ++k) {
        const double s = L * k / 200.0;
        const double u = al.param_at_distance(s);
        EXPECT_GE(u, last_u);  // monotone
        last_u = u;
        EXPECT_LT(std::abs(al.distance_at_param(u) - s), 2.0 * al.absolute_tolerance() + 1e-12 * L) << trial;
      }
    }
  }
}

TEST(ArcLength, EqualDistanceStepsGiveEqualChordsOnAPolyline) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 7, 0}, {1, 7, 2.5}};
  const ArcLength al(Curve::linear(p, false));
  const double step = al.length() / 41.0;
  glm::dvec3 prev = al.curve().position(0.0);
  for (int k = 1; k <= 41; ++k) {
    const glm::dvec3 x = al.curve().position(al.param_at_distance(k * step));
    const double chord = glm::length(x - prev);
    // Steps that turn a corner are shorter as chords; straight ones must equal the step.
    if (std::abs(x.x - prev.x) + std::abs(x.y - prev.y) + std::abs(x.z - prev.z) - chord < 1e-12) {
      EXPECT_NEAR(chord, step, 1e-7 * step) << k;
    }
    prev = x;
  }
}

TEST(ArcLength, ZeroLengthCurveIsSafe) {
  const std::vector<glm::dvec3> p = {{1, 1, 1}};
  const ArcLength al(Curve::linear(p, false));
  EXPECT_EQ(al.length(), 0.0);
  EXPECT_EQ(al.param_at_distance(3.0), 0.0);
}

}  // namespace
}  // namespace animation
