#include "animation/deform.h"
#include "tests/test_math.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace animation {
namespace {

using test_support::kTight;
constexpr double kPi = std::numbers::pi;

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol, const char* what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

DeformSpec twist(Axis axis, double angle) {
  DeformSpec s;
  s.type = DeformType::kTwist;
  s.axis = axis;
  s.angle = ScalarTrack(angle);
  return s;
}

DeformSpec taper_quadratic(Axis axis, double amount = 1.0) {
  DeformSpec s;
  s.type = DeformType::kTaper;
  s.axis = axis;
  s.amount = ScalarTrack(amount);
  return s;
}

DeformSpec bend(Axis axis, Axis toward, double angle, double angle_min = 0.0) {
  DeformSpec s;
  s.type = DeformType::kBend;
  s.axis = axis;
  s.toward = toward;
  s.angle = ScalarTrack(angle);
  s.angle_min = ScalarTrack(angle_min);
  return s;
}

FfdOffset offset(int i, int j, int k, glm::dvec3 d) {
  FfdOffset o;
  o.index = {i, j, k};
  o.delta = {ScalarTrack(d.x), ScalarTrack(d.y), ScalarTrack(d.z)};
  return o;
}

DeformSpec ffd(std::array<int, 3> degree, std::vector<FfdOffset> offsets) {
  DeformSpec s;
  s.type = DeformType::kFfd;
  s.degree = degree;
  s.offsets = std::move(offsets);
  return s;
}

// Random FFD offsets on a few control points.
std::vector<FfdOffset> random_offsets(std::array<int, 3> degree, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> d(-0.4, 0.4);
  std::vector<FfdOffset> out;
  for (int c = 0; c < count; ++c) {
    out.push_back(offset(static_cast<int>(rng() % (degree[0] + 1)), static_cast<int>(rng() % (degree[1] + 1)),
                         static_cast<int>(rng() % (degree[2] + 1)), {d(rng), d(rng), d(rng)}));
  }
  return out;
}

// The same offsets plus an explicit zero offset on every other control point: forces the
// whole-lattice contraction.
std::vector<FfdOffset> padded(std::array<int, 3> degree, std::vector<FfdOffset> offsets) {
  for (int i = 0; i <= degree[0]; ++i)
    for (int j = 0; j <= degree[1]; ++j)
      for (int k = 0; k <= degree[2]; ++k) offsets.push_back(offset(i, j, k, glm::dvec3(0.0)));
  return offsets;
}

const Box kTower{{-1.0, 0.0, -1.0}, {1.0, 10.0, 1.0}};
const Box kOdd{{-1.0, 0.5, -2.0}, {2.0, 3.0, 1.5}};

TEST(DeformBox, NormalisedCoordinatesFollowTheLecture) {
  const Box b{{2.0, -1.0, 0.0}, {6.0, 3.0, 10.0}};
  expect_near(to_normalised(b, {2.0, 3.0, 5.0}), {-1.0, 1.0, 0.0}, kTight);
  expect_near(to_normalised(b, {5.0, 0.0, 12.5}), {0.5, -0.5, 1.5}, kTight);  // extends outside
  expect_near(from_normalised(b, {0.5, -0.5, 1.5}), {5.0, 0.0, 12.5}, kTight);
  // A flat axis: coordinate 0, and back to the plane.
  const Box flat{{0.0, 2.0, 0.0}, {1.0, 2.0, 1.0}};
  EXPECT_TRUE(is_flat(flat, 1));
  EXPECT_FALSE(is_flat(flat, 0));
  EXPECT_EQ(to_normalised(flat, {0.5, 7.0, 0.5}).y, 0.0);
  EXPECT_EQ(from_normalised(flat, {0.0, 0.9, 0.0}).y, 2.0);
  const std::vector<glm::vec3> pts = {{1, 2, 3}, {-1, 5, 0}, {0, -4, 9}};
  const Box bb = bounds_of(std::span<const glm::vec3>(pts));
  expect_near(bb.min, {-1, -4, 0}, 0.0);
  expect_near(bb.max, {1, 5, 9}, 0.0);
  expect_near(bounds_of(std::span<const glm::vec3>()).max, glm::dvec3(0.0), 0.0);
}

TEST(DeformFfd, IdentityLatticeMapsEveryPointToItself) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> in(0.0, 1.0), out(-0.5, 1.5);
  for (const std::array<int, 3> deg : {std::array{1, 1, 1}, std::array{2, 2, 2}, std::array{3, 3, 3}, std::array{5, 4, 2},
                                       std::array{1, 3, 6}, std::array{8, 8, 8}}) {
    const FfdLattice lattice = FfdLattice::identity(kOdd, deg);
    ASSERT_EQ(lattice.points.size(), static_cast<std::size_t>((deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1)));
    const Deformation dense(ffd(deg, padded(deg, {})), kOdd, 0.0);
    EXPECT_FALSE(dense.ffd_sparse());
    for (int n = 0; n < 200; ++n) {
      const bool inside = n % 2 == 0;
      const glm::dvec3 f = inside ? glm::dvec3(in(rng), in(rng), in(rng)) : glm::dvec3(out(rng), out(rng), out(rng));
      const glm::dvec3 p = kOdd.min + f * (kOdd.max - kOdd.min);
      // Outside the box the Bernstein sum cancels large terms: the error grows like 3^degree.
      expect_near(lattice.evaluate(p), p, inside ? kTight : 1e-14 * std::pow(3.0, deg[0] + deg[1] + deg[2]), "lattice sum");
      expect_near(dense.apply(p), p, kTight, "deformation");
      const glm::dmat3 j = dense.jacobian(p);
      for (int c = 0; c < 3; ++c) expect_near(j[c], glm::dmat3(1.0)[c], kTight, "jacobian");
    }
  }
}

TEST(DeformFfd, MovedControlPointsMatchTheBernsteinSum) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> f(-0.3, 1.3);
  for (const std::array<int, 3> deg : {std::array{1, 1, 1}, std::array{3, 3, 3}, std::array{2, 4, 3}}) {
    const int lattice = (deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1);
    const std::vector<FfdOffset> moved = random_offsets(deg, std::min(5, lattice / 3), rng);
    const Deformation sparse(ffd(deg, moved), kOdd, 0.0), dense(ffd(deg, padded(deg, moved)), kOdd, 0.0);
    EXPECT_TRUE(sparse.ffd_sparse());
    EXPECT_FALSE(dense.ffd_sparse());
    FfdLattice ref = FfdLattice::identity(kOdd, deg);
    for (const FfdOffset& o : moved) ref.at(o.index[0], o.index[1], o.index[2]) += glm::dvec3(o.delta[0].value(0), o.delta[1].value(0), o.delta[2].value(0));
    for (int n = 0; n < 200; ++n) {
      const glm::dvec3 p = kOdd.min + glm::dvec3(f(rng), f(rng), f(rng)) * (kOdd.max - kOdd.min);
      const glm::dvec3 a = sparse.apply(p);
      expect_near(a, dense.apply(p), kTight, "sparse vs dense");
      expect_near(a, ref.evaluate(p), 1e-10, "vs lattice sum");
      const glm::dmat3 ja = sparse.jacobian(p), jb = dense.jacobian(p);
      for (int c = 0; c < 3; ++c) expect_near(ja[c], jb[c], 1e-11, "jacobians");
    }
  }
}

TEST(DeformFfd, TrilinearCornerMoveByHand) {
  // Degree 1: moving corner (1, 1, 1) by d moves a point by s t r d.
  const Box b{{0, 0, 0}, {2, 4, 8}};
  const glm::dvec3 d(1.0, -2.0, 0.5);
  const Deformation def(ffd({1, 1, 1}, {offset(1, 1, 1, d)}), b, 0.0);
  expect_near(def.apply({2, 4, 8}), glm::dvec3(2, 4, 8) + d, kTight);
  expect_near(def.apply({0, 4, 8}), {0, 4, 8}, kTight);
  expect_near(def.apply({1, 2, 4}), glm::dvec3(1, 2, 4) + d / 8.0, kTight);
  // Outside the box the polynomial extrapolates: s = t = r = 2 gives 8 d.
  expect_near(def.apply({4, 8, 16}), glm::dvec3(4, 8, 16) + 8.0 * d, kTight);
}

TEST(DeformTwist, KnownPointsMatchTheFormula) {
  const Box cube{glm::dvec3(-1.0), glm::dvec3(1.0)};
  const Deformation y(twist(Axis::kY, kPi / 2), cube, 0.0);
  // phi(w) = (w + 1) alpha / 2, right-handed about +y: x goes to -z.
  expect_near(y.apply({1, 1, 0}), {0, 1, -1}, kTight);
  expect_near(y.apply({1, -1, 0}), {1, -1, 0}, kTight);
  expect_near(y.apply({1, 0, 0}), {std::sqrt(0.5), 0, -std::sqrt(0.5)}, kTight);
  // Outside the box the angle keeps its formula: w = 3 gives phi = 2 alpha = pi.
  expect_near(y.apply({1, 3, 0.5}), {-1, 3, -0.5}, kTight);
  // About +x: y goes to z; about +z: x goes to y.
  expect_near(Deformation(twist(Axis::kX, kPi / 2), cube, 0.0).apply({1, 1, 0}), {1, 0, 1}, kTight);
  expect_near(Deformation(twist(Axis::kZ, kPi / 2), cube, 0.0).apply({1, 0, 1}), {0, 1, 1}, kTight);
  // An off-centre box rotates about its own centre line (x = 2, z = 0).
  const Box b{{0, 0, -2}, {4, 10, 2}};
  expect_near(Deformation(twist(Axis::kY, kPi), b, 0.0).apply({3, 10, 0}), {1, 10, 0}, kTight);
  expect_near(Deformation(twist(Axis::kY, kPi), b, 0.0).apply({3, 5, 0}), {2, 5, -1}, kTight);
}

TEST(DeformTaper, ProfilesMatchTheirFormulas) {
  const Box cube{glm::dvec3(-1.0), glm::dvec3(1.0)};
  // r(u) = 2 - u^2 at u = 0.5: 1.75.
  expect_near(Deformation(taper_quadratic(Axis::kY), cube, 0.0).apply({0.5, 0.5, -0.25}), {0.875, 0.5, -0.4375}, kTight);
  // Outside: u = 2 gives r = -2 (the formula, unclamped).
  expect_near(Deformation(taper_quadratic(Axis::kY), cube, 0.0).apply({0.5, 2.0, 0.0}), {-1.0, 2.0, 0.0}, kTight);
  // Linear from 1 at the min to 3 at the max: r(0.5) = 2.5; along x scales y and z.
  DeformSpec lin;
  lin.type = DeformType::kTaper;
  lin.axis = Axis::kX;
  lin.profile = TaperProfile::kLinear;
  lin.end_scale = ScalarTrack(3.0);
  expect_near(Deformation(lin, cube, 0.0).apply({0.5, 0.2, -0.4}), {0.5, 0.5, -1.0}, kTight);
  expect_near(Deformation(lin, cube, 0.0).apply({-1.0, 0.2, -0.4}), {-1.0, 0.2, -0.4}, kTight);
  // Keyed profile (u, r): (-1, 1), (0, 2), (1, 1) passes through its points; clamped outside.
  DeformSpec keyed;
  keyed.type = DeformType::kTaper;
  keyed.axis = Axis::kZ;
  keyed.profile = TaperProfile::kKeyed;
  keyed.profile_points = {{-1.0, 1.0}, {0.0, 2.0}, {1.0, 1.0}};
  const Deformation k(keyed, cube, 0.0);
  expect_near(k.apply({0.5, -0.5, 0.0}), {1.0, -1.0, 0.0}, kTight);
  expect_near(k.apply({0.5, -0.5, 1.0}), {0.5, -0.5, 1.0}, kTight);
  expect_near(k.apply({0.5, -0.5, 5.0}), {0.5, -0.5, 5.0}, kTight);
  // About the box centre: a box off the origin scales about its axis line.
  const Box b{{2, 0, 2}, {4, 2, 4}};
  expect_near(Deformation(taper_quadratic(Axis::kY), b, 0.0).apply({4, 1, 3}), {5, 1, 3}, kTight);
}

TEST(DeformBend, KnownPointsMatchBarr) {
  // A 10 m tower bent by 90 degrees toward +x: the neutral line becomes a quarter circle of
  // radius R = L / A about (R, 0) and the top ends at (R, R); the base stays put.
  const double r = 10.0 / (kPi / 2);
  const Deformation d(bend(Axis::kY, Axis::kX, kPi / 2), kTower, 0.0);
  expect_near(d.apply({0, 0, 0}), {0, 0, 0}, kTight);
  expect_near(d.apply({0.3, 0, -0.7}), {0.3, 0, -0.7}, kTight);
  expect_near(d.apply({0, 10, 0}), {r, r, 0}, kTight);
  expect_near(d.apply({0, 5, 0}), {r * (1 - std::cos(kPi / 4)), r * std::sin(kPi / 4), 0}, kTight);
  // Off the neutral line at the top: the inner side (+x) lies on radius R - 0.5.
  expect_near(d.apply({0.5, 10, 0.25}), {r, r - 0.5, 0.25}, kTight);
  // Outside the axis range the shape continues straight along the end tangent (Barr).
  expect_near(d.apply({0, 12, 0}), {r + 2, r, 0}, kTight);
  expect_near(d.apply({0.5, -3, 0}), {0.5, -3, 0}, kTight);
  // The lecture's symmetric angle range keeps the middle cross-section fixed.
  const Deformation sym(bend(Axis::kY, Axis::kX, kPi / 4, -kPi / 4), kTower, 0.0);
  expect_near(sym.apply({0.5, 5, 0.1}), {0.5, 5, 0.1}, kTight);
  expect_near(sym.apply({0, 10, 0}), {r * (1 - std::cos(kPi / 4)), 5 + r * std::sin(kPi / 4), 0}, kTight);
  expect_near(sym.apply({0, 0, 0}), {r * (1 - std::cos(kPi / 4)), 5 - r * std::sin(kPi / 4), 0}, kTight);
  // Continuity at the range ends.
  for (const double y : {0.0, 10.0}) expect_near(d.apply({0.4, y - 1e-9, 0.2}), d.apply({0.4, y + 1e-9, 0.2}), 1e-8);
  // A bend of 0 is the identity; a bend along z toward y uses those axes.
  expect_near(Deformation(bend(Axis::kY, Axis::kX, 0.0), kTower, 0.0).apply({0.3, 7, 0.2}), {0.3, 7, 0.2}, kTight);
  const Box zbox{{-1, -1, 0}, {1, 1, 10}};
  expect_near(Deformation(bend(Axis::kZ, Axis::kY, kPi / 2), zbox, 0.0).apply({0.2, 0, 10}), {0.2, r, r}, kTight);
}

TEST(DeformBend, TinyAnglesAreStable) {
  // Near a zero bend the closed form has no 0/0: the result tends to the identity smoothly.
  for (const double a : {1e-3, 1e-8, 1e-14}) {
    const Deformation d(bend(Axis::kY, Axis::kX, a), kTower, 0.0);
    const glm::dvec3 p(0.3, 8.0, 0.1), q = d.apply(p);
    EXPECT_NEAR(q.x, 0.3 + 8.0 * 8.0 * a / 20.0, 1e-9 + 1e-3 * a);  // first order: (x + y^2 k / 2)
    EXPECT_NEAR(q.y, 8.0 - 0.3 * 0.8 * a, 1e-3 * a + 1e-12);
  }
}

TEST(DeformFlatBox, FlatAxesUseNormalisedCoordinateZero) {
  const Box plane{{-1, 2, -1}, {1, 2, 1}};  // a floor: flat in y
  // Twist about y over a flat box: phi(0) = alpha / 2 everywhere, even off the plane.
  const Deformation t(twist(Axis::kY, kPi), plane, 0.0);
  expect_near(t.apply({1, 2, 0}), {0, 2, -1}, kTight);
  expect_near(t.apply({1, 5, 0}), {0, 5, -1}, kTight);
  // Taper along y: r(0) = 2.
  expect_near(Deformation(taper_quadratic(Axis::kY), plane, 0.0).apply({0.5, 2, 0.25}), {1.0, 2, 0.5}, kTight);
  // Bend along the flat axis: a rigid rotation by phi(0) = A / 2 about the centre.
  expect_near(Deformation(bend(Axis::kY, Axis::kX, kPi), plane, 0.0).apply({0, 3, 0}), {1, 2, 0}, kTight);
  // FFD over a flat box: zero offsets are the identity, moving the middle lifts the plane.
  expect_near(Deformation(ffd({2, 1, 2}, padded({2, 1, 2}, {})), plane, 0.0).apply({0.3, 2, -0.6}), {0.3, 2, -0.6}, kTight);
  const Deformation lift(ffd({2, 1, 2}, {offset(1, 0, 1, {0, 1, 0}), offset(1, 1, 1, {0, 1, 0})}), plane, 0.0);
  expect_near(lift.apply({0, 2, 0}), {0, 2.25, 0}, kTight);  // B_1^2(0.5)^2 = 1/4, both j planes
  for (const Deformation& d : {t, lift}) {
    const glm::dmat3 j = d.jacobian({0.2, 2, 0.3});
    EXPECT_TRUE(std::isfinite(j[0][0] + j[1][1] + j[2][2]));
  }
}

// Central differences of D at p: column c = (D(p + h e_c) - D(p - h e_c)) / 2h.
template <class D>
glm::dmat3 numeric_jacobian(const D& d, const glm::dvec3& p, double h = 1e-6) {
  glm::dmat3 j(0.0);
  for (int c = 0; c < 3; ++c) {
    glm::dvec3 e(0.0);
    e[c] = h;
    j[c] = (d.apply(p + e) - d.apply(p - e)) / (2 * h);
  }
  return j;
}

std::vector<std::pair<std::string, DeformSpec>> all_kinds() {
  std::mt19937_64 rng(3);
  DeformSpec lin;
  lin.type = DeformType::kTaper;
  lin.axis = Axis::kZ;
  lin.profile = TaperProfile::kLinear;
  lin.end_scale = ScalarTrack(0.3);
  DeformSpec keyed = lin;
  keyed.profile = TaperProfile::kKeyed;
  keyed.profile_points = {{-1.0, 1.0}, {-0.2, 1.6}, {0.5, 0.8}, {1.0, 1.2}};
  DeformSpec neutral = bend(Axis::kX, Axis::kZ, -1.3, 0.4);
  neutral.neutral = ScalarTrack(0.6);
  return {{"twist y", twist(Axis::kY, 2.5)},
          {"twist x", twist(Axis::kX, -1.0)},
          {"taper quadratic", taper_quadratic(Axis::kY, 0.7)},
          {"taper linear", lin},
          {"taper keyed", keyed},
          {"bend", bend(Axis::kY, Axis::kX, 1.4)},
          {"bend range", bend(Axis::kY, Axis::kZ, 0.8, -0.5)},
          {"bend one sign", bend(Axis::kZ, Axis::kX, 1.1, 0.3)},
          {"bend neutral", neutral},
          {"ffd sparse", ffd({3, 3, 3}, random_offsets({3, 3, 3}, 6, rng))},
          {"ffd dense", ffd({2, 3, 4}, padded({2, 3, 4}, random_offsets({2, 3, 4}, 6, rng)))}};
}

TEST(DeformJacobian, AnalyticMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> f(-0.5, 1.5);
  for (const auto& [name, spec] : all_kinds()) {
    const Deformation d(spec, kOdd, 0.0);
    for (int n = 0; n < 100; ++n) {
      const glm::dvec3 p = kOdd.min + glm::dvec3(f(rng), f(rng), f(rng)) * (kOdd.max - kOdd.min);
      const glm::dmat3 a = d.jacobian(p), num = numeric_jacobian(d, p);
      for (int c = 0; c < 3; ++c) expect_near(a[c], num[c], 1e-6 * (1.0 + glm::length(num[c])), name.c_str());
    }
  }
}

// Deformed normals agree with the normal of a tiny deformed triangle around the point (the
// "recomputed from the deformed triangles" normal), orientation included.
TEST(DeformNormals, CofactorNormalsMatchDeformedTriangles) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> f(-0.3, 1.3);
  std::normal_distribution<double> g(0.0, 1.0);
  auto kinds = all_kinds();
  // A lattice that folds over (det J < 0 in places): normals must still follow the winding.
  kinds.push_back({"ffd fold", ffd({1, 1, 1}, {offset(1, 0, 0, {-5.0, 0, 0}), offset(1, 1, 0, {-5.0, 0, 0})})});
  for (const auto& [name, spec] : kinds) {
    const Deformation d(spec, kOdd, 0.0);
    int flipped = 0;
    for (int n = 0; n < 100; ++n) {
      const glm::dvec3 p = kOdd.min + glm::dvec3(f(rng), f(rng), f(rng)) * (kOdd.max - kOdd.min);
      const glm::dvec3 nrm = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      // Two edges spanning the tangent plane with e1 x e2 along +n.
      glm::dvec3 e1 = glm::normalize(glm::cross(nrm, std::abs(nrm.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
      glm::dvec3 e2 = glm::cross(nrm, e1);
      const double h = 1e-5;
      const glm::dvec3 a = d.apply(p - h * (e1 + e2) / 3.0), b = d.apply(p + h * (2.0 * e1 - e2) / 3.0),
                       c = d.apply(p + h * (2.0 * e2 - e1) / 3.0);
      const glm::dvec3 tri = glm::normalize(glm::cross(b - a, c - a));
      std::vector<glm::vec3> pos = {glm::vec3(p)}, nor = {glm::vec3(nrm)};
      d.apply(pos, nor);
      expect_near(glm::dvec3(nor[0]), tri, 1e-4, name.c_str());
      EXPECT_NEAR(glm::length(glm::dvec3(nor[0])), 1.0, 1e-6);
      expect_near(glm::dvec3(pos[0]), d.apply(glm::dvec3(glm::vec3(p))), 1e-5 * (1.0 + glm::length(p)), name.c_str());
      if (glm::determinant(d.jacobian(p)) < 0.0) ++flipped;
    }
    if (name == "ffd fold") {
      EXPECT_GT(flipped, 0);
    }
  }
}

TEST(DeformStackTest, ComposesInOrder) {
  const Box rest{{-1, 0, -1}, {1, 4, 1}};
  DeformSpec tw = twist(Axis::kY, 1.2), tp = taper_quadratic(Axis::kX, 0.8);
  const std::vector<DeformSpec> a = {tw, tp}, b = {tp, tw};
  const DeformStack ab(a, rest, 0.0), ba(b, rest, 0.0);
  const Deformation dtw(tw, rest, 0.0), dtp(tp, rest, 0.0);
  int different = 0;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> f(-0.2, 1.2);
  std::vector<glm::vec3> pos, nor;
  for (int n = 0; n < 100; ++n) {
    const glm::dvec3 p = rest.min + glm::dvec3(f(rng), f(rng), f(rng)) * (rest.max - rest.min);
    EXPECT_EQ(ab.apply(p), dtp.apply(dtw.apply(p)));  // twist first, then taper
    EXPECT_EQ(ba.apply(p), dtw.apply(dtp.apply(p)));
    if (glm::length(ab.apply(p) - ba.apply(p)) > 1e-3) ++different;
    const glm::dmat3 j = ab.jacobian(p), num = numeric_jacobian(ab, p);
    for (int c = 0; c < 3; ++c) expect_near(j[c], num[c], 1e-6 * (1.0 + glm::length(num[c])));
    pos.push_back(glm::vec3(p));
    nor.push_back(glm::vec3(0, 0, 1));
  }
  EXPECT_GT(different, 90);
  // The batch path: each point through every step in double, one float rounding.
  std::vector<glm::vec3> pos2 = pos, nor2 = nor;
  ab.apply(pos, nor);
  dtw.apply(pos2, nor2);
  dtp.apply(pos2, nor2);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    expect_near(glm::dvec3(pos[i]), glm::dvec3(pos2[i]), 1e-5);
    expect_near(glm::dvec3(nor[i]), glm::dvec3(nor2[i]), 1e-5);
  }
}

TEST(DeformStackTest, DefaultBoxIsTheRestBoundsNotTheDeformedOnes) {
  const Box rest{{-1, 0, -1}, {1, 4, 1}};
  DeformSpec first = taper_quadratic(Axis::kY, 1.0);
  first.box = Box{{-5, -5, -5}, {5, 5, 5}};  // its own box
  const DeformSpec second = twist(Axis::kY, 2.0);
  const std::vector<DeformSpec> specs = {first, second};
  const DeformStack stack(specs, rest, 0.0);
  EXPECT_EQ(stack[0].box().max, glm::dvec3(5.0));
  EXPECT_EQ(stack[1].box().max, rest.max);
  const glm::dvec3 p(0.5, 3.0, 0.2);
  EXPECT_EQ(stack.apply(p), Deformation(second, rest, 0.0).apply(Deformation(first, *first.box, 0.0).apply(p)));
}

TEST(DeformKeys, KeyedParametersInterpolateAndClamp) {
  const Box cube{glm::dvec3(-1.0), glm::dvec3(1.0)};
  DeformSpec s = twist(Axis::kY, 0.0);
  const std::vector<glm::dvec2> keys = {{1.0, 0.0}, {3.0, kPi}};
  s.angle = ScalarTrack(keys);
  EXPECT_TRUE(s.animated());
  EXPECT_FALSE(twist(Axis::kY, 1.0).animated());
  const glm::dvec3 p(1, 1, 0);  // w = 1: rotated by the whole angle
  expect_near(Deformation(s, cube, 0.0).apply(p), p, kTight);                  // before the keys
  expect_near(Deformation(s, cube, 2.0).apply(p), {0, 1, -1}, kTight);         // halfway: pi / 2
  expect_near(Deformation(s, cube, 3.0).apply(p), {-1, 1, 0}, kTight);         // last key
  expect_near(Deformation(s, cube, 10.0).apply(p), {-1, 1, 0}, kTight);        // clamped
  // A keyed FFD offset (warping).
  const std::vector<glm::dvec2> dk = {{0.0, 0.0}, {1.0, 2.0}};
  FfdOffset o = offset(1, 1, 1, glm::dvec3(0.0));
  o.delta[1] = ScalarTrack(dk);
  DeformSpec f = ffd({1, 1, 1}, {o});
  EXPECT_TRUE(f.animated());
  expect_near(Deformation(f, cube, 0.5).apply({1, 1, 1}), {1, 2, 1}, kTight);
  expect_near(Deformation(f, cube, 7.0).apply({1, 1, 1}), {1, 3, 1}, kTight);
}

TEST(DeformBatch, ChunkingDoesNotChangeResults) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<float> f(-1.0f, 2.0f);
  std::vector<glm::vec3> pos(1000), nor(1000);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    pos[i] = {f(rng), f(rng), f(rng)};
    nor[i] = glm::normalize(glm::vec3(f(rng), f(rng), f(rng)) + 0.01f);
  }
  for (const auto& [name, spec] : all_kinds()) {
    const Deformation d(spec, kOdd, 0.0);
    std::vector<glm::vec3> p1 = pos, n1 = nor, p2 = pos, n2 = nor, p3 = pos;
    d.apply(p1, n1);
    for (std::size_t at = 0; at < pos.size(); at += 77) {
      const std::size_t len = std::min<std::size_t>(77, pos.size() - at);
      d.apply(std::span(p2).subspan(at, len), std::span(n2).subspan(at, len));
    }
    d.apply(p3, {});
    EXPECT_EQ(p1, p2) << name;
    EXPECT_EQ(n1, n2) << name;
    EXPECT_EQ(p1, p3) << name;
    EXPECT_NE(p1, pos) << name;
  }
}

}  // namespace
}  // namespace animation

namespace animation {
namespace {

std::string first_problem_at(const DeformSpec& s) {
  const SpecProblems p = s.validate();
  return p.empty() ? "" : p.front().where;
}

TEST(DeformSpecValidate, NamesEachBrokenRuleByItsPointer) {
  DeformSpec bend;
  bend.type = DeformType::kBend;
  bend.axis = Axis::kY;
  bend.toward = Axis::kX;
  EXPECT_EQ(first_problem_at(bend), "");
  bend.toward = Axis::kY;
  EXPECT_EQ(first_problem_at(bend), "/toward");
  DeformSpec box;
  box.box = Box{{0, 0, 0}, {1, -1, 1}};
  EXPECT_EQ(first_problem_at(box), "/box/1/1");
  box.box = Box{{0, 0, 0}, {1, 0, 1}};  // flat is fine
  EXPECT_EQ(first_problem_at(box), "");
  DeformSpec taper;
  taper.type = DeformType::kTaper;
  taper.profile = TaperProfile::kKeyed;
  taper.profile_points = {{-1, 1}, {0.5, 2}, {0.5, 1}};
  EXPECT_EQ(first_problem_at(taper), "/points/2/0");
  taper.profile_points = {{-1, 1}};
  EXPECT_EQ(first_problem_at(taper), "/points");
  DeformSpec ffd;
  ffd.type = DeformType::kFfd;
  ffd.degree = {2, 17, 2};
  EXPECT_EQ(first_problem_at(ffd), "/degree/1");
  ffd.degree = {2, 2, 2};
  ffd.offsets.resize(2);
  ffd.offsets[0].index = {1, 1, 1};
  ffd.offsets[1].index = {1, 1, 1};
  EXPECT_EQ(first_problem_at(ffd), "/offsets/1/index");
  ffd.offsets[1].index = {0, 3, 0};
  EXPECT_EQ(first_problem_at(ffd), "/offsets/1/index/1");
  ffd.offsets[1].index = {0, 2, 0};
  EXPECT_EQ(first_problem_at(ffd), "");
}

}  // namespace
}  // namespace animation
