#include "animation/arc_length.h"
#include "tests/test_math.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>

namespace animation {
namespace {

// |B'(x)| of one Bezier segment in long double, straight from its control points.
long double segment_speed(const BezierSegment& b, long double x) {
  const long double y = 1.0L - x;
  long double sq = 0.0L;
  for (int k = 0; k < 3; ++k) {
    const long double d =
        3.0L * (y * y * (b[1][k] - b[0][k]) + 2.0L * y * x * (b[2][k] - b[1][k]) + x * x * (b[3][k] - b[2][k]));
    sq += d * d;
  }
  return std::sqrt(sq);
}

// Independent reference: composite Simpson in long double over [u0, u1] (global u).
long double reference_length(const Curve& c, double u0, double u1, int per_unit = 20000) {
  long double total = 0.0L;
  for (int s = 0; s < c.segment_count(); ++s) {
    const long double a = std::max<long double>(u0, s) - s, b = std::min<long double>(u1, s + 1) - s;
    if (b <= a) continue;
    const int n = std::max(2, 2 * static_cast<int>(std::ceil((b - a) * per_unit / 2)));
    const long double h = (b - a) / n;
    long double sum = 0.0L;
    for (int i = 0; i <= n; ++i) {
      const long double w = (i == 0 || i == n) ? 1.0L : (i % 2 ? 4.0L : 2.0L);
      sum += w * segment_speed(c.segments()[static_cast<size_t>(s)], a + i * h);
    }
    total += sum * h / 3.0L;
  }
  return total;
}

std::vector<glm::dvec3> uneven_points(std::mt19937_64& rng, int n) {
  return test_support::random_walk(rng, n, {.step_min = 0.5, .step_max = 20.0, .y_scale = 0.5, .bias = 1e-3});
}

struct Named {
  std::string name;
  Curve curve;
};

std::vector<Named> every_type(const std::vector<glm::dvec3>& p, bool closed) {
  std::vector<glm::dvec3> tcb;
  for (std::size_t i = 0; i < p.size(); ++i) tcb.push_back({0.3 * std::sin(i), 0.4 * std::cos(i), -0.2});
  std::vector<glm::dvec3> b(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(closed ? (p.size() / 3) * 3 : ((p.size() - 1) / 3) * 3 + 1));
  return {{"linear", Curve::linear(p, closed)},
          {"catmull-rom 0", Curve::catmull_rom(p, 0.0, closed)},
          {"catmull-rom 0.5", Curve::catmull_rom(p, 0.5, closed)},
          {"catmull-rom 1", Curve::catmull_rom(p, 1.0, closed)},
          {"kochanek-bartels", Curve::kochanek_bartels(p, tcb, closed)},
          {"bspline interpolating", Curve::bspline_interpolating(p, closed)},
          {"bspline approximating", Curve::bspline_approximating(p, closed)},
          {"bezier", Curve::bezier(b, closed)}};
}

TEST(ArcLength, StraightLinesHaveTheirClosedFormLength) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {3, 4, 0}, {3, 4, 12}};
  const ArcLength al(Curve::linear(p, false));
  EXPECT_LT(std::abs(al.length() - 17.0) / 17.0, 1e-9);
  // Collinear points give a straight curve (with varying speed) for every interpolating type.
  const std::vector<glm::dvec3> line = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {6, 0, 0}};
  for (const Curve& c : {Curve::catmull_rom(line, 0.5, false), Curve::kochanek_bartels(line, {}, false),
                         Curve::bspline_interpolating(line, false)}) {
    EXPECT_LT(std::abs(ArcLength(c).length() - 6.0) / 6.0, 1e-9);
  }
}

TEST(ArcLength, CircleLikePathsMatchHighPrecisionIntegration) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 9; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 9.0;
    p.push_back({10.0 * std::cos(a), 0.3 * i, 10.0 * std::sin(a)});
  }
  for (const Named& n : every_type(p, true)) {
    const ArcLength al(n.curve);
    const long double ref = reference_length(n.curve, 0.0, n.curve.u_max());
    EXPECT_LT(std::abs(static_cast<long double>(al.length()) - ref) / ref, 1e-9L) << n.name;
  }
}

// Walking at equal arc-length steps covers equal distances: the reference length between
// consecutive samples equals the step within 1e-7, for every type on random uneven keys.
TEST(ArcLength, EqualDistanceStepsCoverEqualArcsOnRandomUnevenPaths) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 3; ++trial) {
    const auto p = uneven_points(rng, 7);
    for (bool closed : {false, true}) {
      for (const Named& n : every_type(p, closed)) {
        const ArcLength al(n.curve);
        const int steps = 60;
        const double step = al.length() / steps;
        double u_prev = 0.0;
        for (int k = 1; k <= steps; ++k) {
          const double u = al.param_at_distance(k * step);
          ASSERT_GE(u, u_prev) << n.name;
          const long double arc = reference_length(n.curve, u_prev, u, 4000);
          EXPECT_LT(std::abs(arc - step) / step, 1e-7L) << n.name << " step " << k;
          u_prev = u;
        }
        EXPECT_NEAR(u_prev, n.curve.u_max(), 1e-9) << n.name;
      }
    }
  }
}

TEST(ArcLength, InverseMeetsItsBoundEverywhere) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 4; ++trial) {
    const auto p = uneven_points(rng, 8);
    for (const Named& n : every_type(p, trial % 2 == 1)) {
      const ArcLength al(n.curve);
      EXPECT_LE(al.max_relative_error(3000), 1e-10) << n.name;
      for (int k = 0; k <= 500; ++k) {
        const double s = al.length() * k / 500.0;
        EXPECT_LE(std::abs(al.distance_at_param(al.param_at_distance(s)) - s), al.absolute_tolerance()) << n.name;
      }
    }
  }
}

TEST(ArcLength, ChordsEqualTheStepOnPolylines) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 7, 0}, {1, 7, 2.5}};
  const ArcLength al(Curve::linear(p, false));
  const double step = al.length() / 41.0;
  glm::dvec3 prev = al.curve().position(0.0);
  for (int k = 1; k <= 41; ++k) {
    const glm::dvec3 x = al.curve().position(al.param_at_distance(k * step));
    // Steps that turn a corner are shorter as chords; straight ones must equal the step.
    const glm::dvec3 d = glm::abs(x - prev);
    if ((d.x > 0) + (d.y > 0) + (d.z > 0) == 1) {
      EXPECT_NEAR(glm::length(x - prev), step, 1e-7 * step) << k;
    }
    prev = x;
  }
}

TEST(ArcLength, TableModesAreFastApproximationsWithMeasuredError) {
  std::mt19937_64 rng(5);
  const Curve c = Curve::catmull_rom(uneven_points(rng, 10), 0.5, false);
  const ArcLength exact(c);
  for (ArcLengthMethod m : {ArcLengthMethod::kTableU, ArcLengthMethod::kTableS}) {
    const ArcLength coarse(c, {.method = m, .table_size = 8});
    const ArcLength fine(c, {.method = m, .table_size = 64});
    EXPECT_NEAR(coarse.length(), exact.length(), 1e-12 * exact.length());
    const double e8 = coarse.max_relative_error(), e64 = fine.max_relative_error();
    // Linear interpolation: error falls like 1 / size^2 (8x the size: ~64x less error).
    EXPECT_LT(e64, e8 / 20.0);
    EXPECT_LT(e64, 5e-4);
    EXPECT_GT(e64, 1e-12);  // a real approximation, measured
  }
}

TEST(ArcLength, PolylineReferenceConvergesToTheQuadratureLength) {
  std::mt19937_64 rng(6);
  const Curve c = Curve::bspline_interpolating(uneven_points(rng, 6), false);
  const ArcLength quad(c);
  const ArcLength poly(c, {.method = ArcLengthMethod::kPolyline, .tolerance = 1e-9});
  EXPECT_LE(poly.length(), quad.length());  // chords are never longer than the arc
  EXPECT_NEAR(poly.length(), quad.length(), 1e-6 * quad.length());
  EXPECT_NEAR(polyline_length(c, 1e-9 * quad.length()), poly.length(), 1e-7 * quad.length());
  EXPECT_LT(poly.max_relative_error(), 1e-5);
}

TEST(ArcLength, ZeroLengthCurveIsSafe) {
  const std::vector<glm::dvec3> p = {{1, 1, 1}, {1, 1, 1}};
  for (ArcLengthMethod m : {ArcLengthMethod::kNewton, ArcLengthMethod::kTableU, ArcLengthMethod::kTableS,
                            ArcLengthMethod::kPolyline}) {
    const ArcLength al(Curve::linear(p, false), {.method = m});
    EXPECT_EQ(al.length(), 0.0);
    EXPECT_EQ(al.param_at_distance(3.0), 0.0);
    EXPECT_EQ(al.distance_at_param(0.5), 0.0);
  }
}

}  // namespace
}  // namespace animation
