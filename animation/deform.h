// animation/deform.h: space warps D: R^3 -> R^3 (twist, taper, bend, free-form deformation)
// relative to a reference box Q, each parameter keyable over time, composable in a stack.
//
//   animation::DeformSpec s;  s.type = animation::DeformType::kTwist;  s.angle = animation::ScalarTrack(1.2);
//   animation::Deformation d(s, animation::bounds_of(rest_positions), t);
//   d.apply(positions, normals);           // in place, float arrays (the renderer's buffers)
//
// Pure maths in double precision (float arrays are read and written at the edges only); no
// allocation per point, no exceptions. A Deformation is immutable and thread-safe: the caller
// parallelises apply() over chunks. Results per point do not depend on the chunking.
//
// Normals: n' = cof(J) n = det(J) J^-T n, then normalised, with J the analytic Jacobian of the
// deformation at the point. This is exactly what the deformed triangle gives: for edges e1, e2,
// (J e1) x (J e2) = cof(J) (e1 x e2), so normals keep their orientation relative to the winding
// (even where a lattice folds, det J < 0). A normal whose image is zero (singular J) is kept.
//
// Points outside the box: the formulas extend without clamping (twist angle and taper profile
// keep their formula in u beyond [-1, 1]; FFD Bernstein polynomials extrapolate), except bend,
// which follows Barr (1984): outside the axis range the bend angle stays at its end value and
// the shape continues straight along the end tangent (a rigid continuation).
#pragma once

#include "animation/scalar_track.h"
#include "animation/spec_problem.h"

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace animation {

enum class Axis : std::uint8_t { kX, kY, kZ };

// Reference box Q, world units. Precondition min <= max per axis (scenes/ validates; a
// reversed axis is swapped when a Deformation is built). An axis with max - min <= 1e-12 *
// max(1, |min|, |max|) is flat (e.g. a planar mesh's bounds): its normalised coordinate is 0
// everywhere and its derivative 0.
struct Box {
  glm::dvec3 min{-1.0}, max{1.0};
};

// True when axis `a` (0, 1, 2) of the box is flat in the sense above.
bool is_flat(const Box& box, int a);
// Normalised coordinates u = (2x - (min + max)) / (max - min), -1 at min, +1 at
// max, extended linearly outside; 0 on a flat axis.
glm::dvec3 to_normalised(const Box& box, const glm::dvec3& x);
// Inverse: x = ((1 - u) min + (1 + u) max) / 2 (on a flat axis: min = max, whatever u).
glm::dvec3 from_normalised(const Box& box, const glm::dvec3& u);
// Axis-aligned bounds of the points; an empty span gives the zero box at the origin.
Box bounds_of(std::span<const glm::vec3> points);
Box bounds_of(std::span<const glm::dvec3> points);

enum class DeformType : std::uint8_t { kTwist, kTaper, kBend, kFfd };

// Taper profile r(u) along the axis (u normalised, -1 at min, +1 at max).
enum class TaperProfile : std::uint8_t {
  kQuadratic,  // r(u) = 1 + amount (1 - u^2): the classic 2 - u^2 at amount 1
  kLinear,     // r(u) = 1 + (end_scale - 1) (u + 1) / 2: 1 at the min, end_scale at the max
  kKeyed,      // r(u) through profile_points (u, r): ScalarTrack interpolation in u, clamped
};

// One moved FFD control point: lattice index (i, j, k), i in [0, l] along x, j in [0, m] along
// y, k in [0, n] along z; delta in world units, each component keyable.
struct FfdOffset {
  std::array<int, 3> index{0, 0, 0};
  std::array<ScalarTrack, 3> delta{ScalarTrack(0.0), ScalarTrack(0.0), ScalarTrack(0.0)};
};

// Editable description of one deformer (the shot file's `deform` entry). Angles in radians.
struct DeformSpec {
  DeformType type = DeformType::kTwist;
  std::optional<Box> box{};   // empty: the caller supplies the target's rest bounds
  bool per_node_box = false;  // with an empty box and a target of several nodes: each node's own rest bounds
  Axis axis = Axis::kY;       // twist / taper / bend: the axis along which the parameter varies
  Axis toward = Axis::kX;     // bend: the axis the +axis end bends toward (must differ from axis)

  // twist: total angle alpha, phi(w) = (w + 1) alpha / 2, right-handed about +axis.
  // bend: the angle phi_max at the box's max end of the axis.
  ScalarTrack angle{0.0};
  // bend: the angle phi_min at the box's min end (default 0: the min end stays put). Bend angle
  // phi(u) = (1 - u)/2 phi_min + (1 + u)/2 phi_max, so the total bend is phi_max - phi_min.
  ScalarTrack angle_min{0.0};
  // bend: normalised coordinate v0 along `toward` of the neutral (unstretched) line; default 0,
  // the box centre. The radius r(v) = v - v0 is measured from it (the classic bend's centre).
  ScalarTrack neutral{0.0};

  TaperProfile profile = TaperProfile::kQuadratic;
  ScalarTrack amount{1.0};                  // quadratic
  ScalarTrack end_scale{1.0};               // linear
  std::vector<glm::dvec2> profile_points{};  // keyed: (u, r), u strictly increasing

  std::array<int, 3> degree{3, 3, 3};  // ffd: l, m, n, each in [1, kMaxFfdDegree]
  std::vector<FfdOffset> offsets{};    // ffd: distinct indices

  // True when some parameter has more than one key (the deformation changes over time).
  bool animated() const;

  // The rules (pointers relative to the shot file's deform entry): box max >= min on every
  // axis ("/box/1/k"); bend: toward != axis ("/toward"); keyed taper: at least 2 profile points
  // with u strictly increasing ("/points/i/0"); ffd: each degree in [1, kMaxFfdDegree]
  // ("/degree/k"), each offset index in [0, degree] ("/offsets/n/index/k") and no control point
  // moved twice ("/offsets/n/index").
  SpecProblems validate() const;
};

inline constexpr int kMaxFfdDegree = 16;

// A trivariate Bernstein (Bezier) volume over a box, the Sederberg-Parry form:
// D(x) = sum_ijk C_ijk B_i^l(s) B_j^m(t) B_k^n(r) with (s, t, r) = ((u, v, w) + 1) / 2 in
// [0, 1]^3 inside the box. identity() builds C_ijk = ((1 - i/l) min + i/l max, ...), which maps
// every point to itself (Bernstein linear precision, also outside the box), except on an axis
// where the box is flat (max = min): there evaluate() maps onto the plane; Deformation leaves
// such points where they are.
struct FfdLattice {
  Box box{};
  std::array<int, 3> degree{3, 3, 3};  // each in [1, kMaxFfdDegree]
  std::vector<glm::dvec3> points{};    // (l+1)(m+1)(n+1), index (i (m+1) + j) (n+1) + k

  static FfdLattice identity(const Box& box, std::array<int, 3> degree);
  glm::dvec3& at(int i, int j, int k) { return points[index(i, j, k)]; }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * (degree[1] + 1) + j) * (degree[2] + 1) + k;
  }
  // The direct triple sum (reference form; Deformation evaluates its own faster form).
  glm::dvec3 evaluate(const glm::dvec3& x) const;
};

// One DeformSpec evaluated at time t over a concrete box: immutable, thread-safe.
class Deformation {
 public:
  Deformation(const DeformSpec& spec, const Box& box, double t);

  glm::dvec3 apply(const glm::dvec3& p) const;
  // Analytic Jacobian dD/dx at p (column c = derivative with respect to coordinate c).
  glm::dmat3 jacobian(const glm::dvec3& p) const;
  // In place on float arrays (read as double, written rounded to float). normals: empty, or
  // as many as positions (transformed by cof(J), see above); any other size leaves them alone.
  void apply(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const;

  DeformType type() const { return type_; }
  const Box& box() const { return box_; }
  // FFD: true when apply() sums only the listed offsets (few moved points), false when it
  // contracts the whole lattice; both give the same values (to rounding).
  bool ffd_sparse() const { return sparse_; }

 private:
  template <bool kJacobian>
  glm::dvec3 eval(const glm::dvec3& p, glm::dmat3* jac) const;
  template <DeformType kType, bool kJacobian, int kA, int kP>
  glm::dvec3 eval_as(const glm::dvec3& p, glm::dmat3* jac) const;
  template <bool kJacobian>
  glm::dvec3 eval_ffd(const glm::dvec3& p, glm::dmat3* jac) const;
  template <DeformType kType, bool kNormals, class V, int kA, int kP>
  void apply_batch(std::span<V> positions, std::span<V> normals) const;
  template <DeformType kType, bool kNormals, class V>
  void apply_axes(std::span<V> positions, std::span<V> normals) const;
  template <bool kNormals, class V>
  void apply_typed(std::span<V> positions, std::span<V> normals) const;

  DeformType type_;
  Box box_;
  int a_ = 1, p_ = 2, q_ = 0;           // axis, and the (p, q) pair: p -> q is +rotation about a
  glm::dvec3 centre_{0.0};              // box centre
  glm::dvec3 inv_half_{0.0};            // du/dx per axis (0 on a flat axis)
  double alpha_ = 0.0;                  // twist total angle; bend: the pivot's angle
  double cos_alpha_ = 1.0, sin_alpha_ = 0.0;
  TaperProfile profile_ = TaperProfile::kQuadratic;
  double taper_c_ = 0.0;                // quadratic: amount; linear: (end_scale - 1) / 2
  ScalarTrack profile_track_;           // keyed profile r(u)
  double phi_min_ = 0.0, phi_max_ = 0.0;  // bend
  double b0_ = 0.0;                     // bend: neutral line, world coordinate along toward
  double amin_ = 0.0, amax_ = 0.0;      // bend: axis range (world)
  double a_fixed_ = 0.0, kappa_ = 0.0;  // bend: where phi = 0 (world, along axis), curvature
  // FFD: offsets relative to the identity lattice (D(x) = x + sum B delta).
  std::array<int, 3> degree_{3, 3, 3};
  std::array<std::array<double, kMaxFfdDegree + 1>, 3> binom_{};      // C(n, i)
  std::array<std::array<double, kMaxFfdDegree + 1>, 3> binom_low_{};  // C(n-1, i)
  std::vector<glm::dvec3> delta_;       // dense delta lattice (FfdLattice index order)
  struct Moved {
    int i = 0, j = 0, k = 0;
    glm::dvec3 delta{0.0};
  };
  std::vector<Moved> moved_;
  bool sparse_ = true;

  friend class DeformStack;
};

// Deformations applied in order: apply(p) = D_n(... D_1(p)); the Jacobian is the chain-rule
// product J_n ... J_1. Each deformation keeps its own box; a spec without a box gets the
// target's REST bounds (not the bounds after the earlier deformers), as the shot format says
// ("default: the target's world bounds at rest").
class DeformStack {
 public:
  DeformStack() = default;
  DeformStack(std::span<const DeformSpec> specs, const Box& rest_bounds, double t);
  void push_back(Deformation d) { steps_.push_back(std::move(d)); }

  bool empty() const { return steps_.empty(); }
  std::size_t size() const { return steps_.size(); }
  const Deformation& operator[](std::size_t i) const { return steps_[i]; }

  glm::dvec3 apply(const glm::dvec3& p) const;
  glm::dmat3 jacobian(const glm::dvec3& p) const;
  // Each point goes through every step in double precision (one float rounding at the end).
  void apply(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const;

 private:
  template <bool kNormals>
  void apply_batch(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const;

  std::vector<Deformation> steps_;
};

}  // namespace animation
