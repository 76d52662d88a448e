// tests/test_math.h: the tolerances and random inputs the tests share.
//
//   using test_support::kTight;
//   std::mt19937_64 rng(7);
//   const auto points = test_support::random_walk(rng, 8, {.step_min = 0.5, .step_max = 20.0});
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <random>
#include <vector>

namespace test_support {

// Tolerance of identities that hold exactly in real arithmetic, relative to the values' scale
// (in double: a few thousand ulps of accumulated rounding).
inline constexpr double kTight = 1e-12;

// The shape of a random walk: step lengths uniform in [step_min, step_max) metres; directions
// uniform in the cube [-1, 1]^3 with y scaled by y_scale (flatter paths) and shifted by `bias`
// along (1, 1, 1), so that no step is zero.
struct WalkShape {
  double step_min = 0.5, step_max = 20.0;
  double y_scale = 1.0;
  double bias = 1e-3;
};

// n points of a random walk from the origin: unevenly spaced, never coincident, a curve's
// worst ordinary input. The same rng state gives the same points.
inline std::vector<glm::dvec3> random_walk(std::mt19937_64& rng, int n, const WalkShape& shape) {
  std::uniform_real_distribution<double> step(shape.step_min, shape.step_max), coord(-1.0, 1.0);
  std::vector<glm::dvec3> p;
  glm::dvec3 at(0.0);
  for (int i = 0; i < n; ++i) {
    p.push_back(at);
    at += glm::normalize(glm::dvec3(coord(rng), shape.y_scale * coord(rng), coord(rng)) + glm::dvec3(shape.bias)) * step(rng);
  }
  return p;
}

}  // namespace test_support
