#include "animation/deform.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace animation {
namespace {

double flat_tolerance(double lo, double hi) { return constants::kRelativeEpsilon * std::max({1.0, std::abs(lo), std::abs(hi)}); }

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// Bernstein basis of degree n at s (and, with kDerivative, d/ds), from precomputed binomials.
template <bool kDerivative>
inline void bernstein(int n, double s, const double* binom, const double* binom_low, double* b, double* db) {
  const double t = 1.0 - s;
  if (n == 3) {  // the cubic lattice, in closed form
    const double s2 = s * s, t2 = t * t, st = s * t;
    b[0] = t2 * t;
    b[1] = 3.0 * st * t;
    b[2] = 3.0 * st * s;
    b[3] = s2 * s;
    if constexpr (kDerivative) {
      db[0] = -3.0 * t2;
      db[1] = 3.0 * t2 - 6.0 * st;
      db[2] = 6.0 * st - 3.0 * s2;
      db[3] = 3.0 * s2;
    }
    return;
  }
  double ps[kMaxFfdDegree + 1], pt[kMaxFfdDegree + 1];
  ps[0] = 1.0;
  pt[0] = 1.0;
  for (int i = 1; i <= n; ++i) {
    ps[i] = ps[i - 1] * s;
    pt[i] = pt[i - 1] * t;
  }
  for (int i = 0; i <= n; ++i) b[i] = binom[i] * ps[i] * pt[n - i];
  if constexpr (kDerivative) {
    // B_i^n' = n (B_{i-1}^{n-1} - B_i^{n-1}).
    double prev = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double low = i < n ? binom_low[i] * ps[i] * pt[n - 1 - i] : 0.0;
      db[i] = n * (prev - low);
      prev = low;
    }
  }
}

// Rotates the normal by cof(J) (columns j1 x j2, j2 x j0, j0 x j1) and renormalises; a zero or
// non-finite image leaves the normal as it was.
inline glm::dvec3 transform_normal(const glm::dmat3& j, const glm::dvec3& n) {
  const glm::dvec3 r = n.x * glm::cross(j[1], j[2]) + n.y * glm::cross(j[2], j[0]) + n.z * glm::cross(j[0], j[1]);
  const double len2 = glm::dot(r, r);
  if (!(len2 > 0.0) || !std::isfinite(len2)) return n;
  return r * (1.0 / std::sqrt(len2));
}

}  // namespace

bool is_flat(const Box& box, int a) { return box.max[a] - box.min[a] <= flat_tolerance(box.min[a], box.max[a]); }

glm::dvec3 to_normalised(const Box& box, const glm::dvec3& x) {
  glm::dvec3 u(0.0);
  for (int a = 0; a < 3; ++a) {
    if (!is_flat(box, a)) u[a] = (2.0 * x[a] - (box.min[a] + box.max[a])) / (box.max[a] - box.min[a]);
  }
  return u;
}

glm::dvec3 from_normalised(const Box& box, const glm::dvec3& u) {
  glm::dvec3 x(0.0);
  for (int a = 0; a < 3; ++a) {
    x[a] = is_flat(box, a) ? 0.5 * (box.min[a] + box.max[a]) : 0.5 * ((1.0 - u[a]) * box.min[a] + (1.0 + u[a]) * box.max[a]);
  }
  return x;
}

namespace {
template <class V>
Box bounds_impl(std::span<const V> points) {
  if (points.empty()) return Box{glm::dvec3(0.0), glm::dvec3(0.0)};
  Box b{glm::dvec3(points[0]), glm::dvec3(points[0])};
  for (const V& p : points) {
    b.min = glm::min(b.min, glm::dvec3(p));
    b.max = glm::max(b.max, glm::dvec3(p));
  }
  return b;
}
}  // namespace

Box bounds_of(std::span<const glm::vec3> points) { return bounds_impl(points); }
Box bounds_of(std::span<const glm::dvec3> points) { return bounds_impl(points); }

bool DeformSpec::animated() const {
  switch (type) {
    case DeformType::kTwist: return angle.size() > 1;
    case DeformType::kTaper:
      return (profile == TaperProfile::kQuadratic && amount.size() > 1) || (profile == TaperProfile::kLinear && end_scale.size() > 1);
    case DeformType::kBend: return angle.size() > 1 || angle_min.size() > 1 || neutral.size() > 1;
    case DeformType::kFfd:
      for (const FfdOffset& o : offsets) {
        for (const ScalarTrack& d : o.delta) {
          if (d.size() > 1) return true;
        }
      }
      return false;
  }
  return false;
}

FfdLattice FfdLattice::identity(const Box& box, std::array<int, 3> degree) {
  FfdLattice f;
  f.box = box;
  for (int a = 0; a < 3; ++a) f.degree[a] = std::clamp(degree[a], 1, kMaxFfdDegree);
  const auto& d = f.degree;
  f.points.resize(static_cast<std::size_t>(d[0] + 1) * (d[1] + 1) * (d[2] + 1));
  for (int i = 0; i <= d[0]; ++i) {
    for (int j = 0; j <= d[1]; ++j) {
      for (int k = 0; k <= d[2]; ++k) {
        const glm::dvec3 f3(static_cast<double>(i) / d[0], static_cast<double>(j) / d[1], static_cast<double>(k) / d[2]);
        f.at(i, j, k) = (1.0 - f3) * box.min + f3 * box.max;
      }
    }
  }
  return f;
}

glm::dvec3 FfdLattice::evaluate(const glm::dvec3& x) const {
  // (s, t, r) in [0, 1]^3 inside the box; 0.5 on a flat axis.
  const glm::dvec3 s = 0.5 * (to_normalised(box, x) + 1.0);
  auto basis = [&](int n, int i, double v) { return binomial(n, i) * portable::pow(v, i) * portable::pow(1.0 - v, n - i); };
  glm::dvec3 sum(0.0);
  for (int i = 0; i <= degree[0]; ++i) {
    for (int j = 0; j <= degree[1]; ++j) {
      for (int k = 0; k <= degree[2]; ++k) {
        sum += points[index(i, j, k)] * (basis(degree[0], i, s.x) * basis(degree[1], j, s.y) * basis(degree[2], k, s.z));
      }
    }
  }
  return sum;
}

Deformation::Deformation(const DeformSpec& spec, const Box& box, double t) : type_(spec.type), box_(box) {
  for (int c = 0; c < 3; ++c) {
    if (box_.min[c] > box_.max[c]) std::swap(box_.min[c], box_.max[c]);
    centre_[c] = 0.5 * (box_.min[c] + box_.max[c]);
    inv_half_[c] = is_flat(box_, c) ? 0.0 : 2.0 / (box_.max[c] - box_.min[c]);
  }
  a_ = static_cast<int>(spec.axis);
  p_ = (a_ + 1) % 3;
  q_ = (a_ + 2) % 3;
  switch (type_) {
    case DeformType::kTwist: alpha_ = spec.angle.value(t); break;
    case DeformType::kTaper:
      profile_ = spec.profile;
      if (profile_ == TaperProfile::kQuadratic) taper_c_ = spec.amount.value(t);
      else if (profile_ == TaperProfile::kLinear) taper_c_ = 0.5 * (spec.end_scale.value(t) - 1.0);
      else profile_track_ = spec.profile_points.empty() ? ScalarTrack(1.0) : ScalarTrack(std::span<const glm::dvec2>(spec.profile_points));
      break;
    case DeformType::kBend: {
      p_ = static_cast<int>(spec.toward);  // b: the toward axis
      if (p_ == a_) p_ = (a_ + 1) % 3;
      q_ = 3 - a_ - p_;
      phi_min_ = spec.angle_min.value(t);
      phi_max_ = spec.angle.value(t);
      b0_ = centre_[p_] + spec.neutral.value(t) * (is_flat(box_, p_) ? 0.0 : 0.5 * (box_.max[p_] - box_.min[p_]));
      if (is_flat(box_, a_)) {
        // Nothing to bend along: a rigid rotation by phi(0) about the neutral line at the centre.
        amin_ = amax_ = a_fixed_ = centre_[a_];
        kappa_ = 0.0;
        alpha_ = 0.5 * (phi_min_ + phi_max_);
      } else {
        amin_ = box_.min[a_];
        amax_ = box_.max[a_];
        kappa_ = (phi_max_ - phi_min_) / (amax_ - amin_);
        if (phi_min_ * phi_max_ <= 0.0) {
          // The pivot is where phi = 0: that cross-section stays put (Barr's y0).
          a_fixed_ = kappa_ != 0.0 ? amin_ - phi_min_ / kappa_ : amin_;
          alpha_ = 0.0;
        } else if (std::abs(phi_min_) <= std::abs(phi_max_)) {
          a_fixed_ = amin_;  // phi never 0 in the box: pivot at the end nearest to 0, rotated by phi there
          alpha_ = phi_min_;
        } else {
          a_fixed_ = amax_;
          alpha_ = phi_max_;
        }
      }
      cos_alpha_ = portable::cos(alpha_);
      sin_alpha_ = portable::sin(alpha_);
      break;
    }
    case DeformType::kFfd: {
      for (int c = 0; c < 3; ++c) {
        degree_[c] = std::clamp(spec.degree[c], 1, kMaxFfdDegree);
        for (int i = 0; i <= degree_[c]; ++i) {
          binom_[c][i] = binomial(degree_[c], i);
          binom_low_[c][i] = i < degree_[c] ? binomial(degree_[c] - 1, i) : 0.0;
        }
      }
      const std::size_t size = static_cast<std::size_t>(degree_[0] + 1) * (degree_[1] + 1) * (degree_[2] + 1);
      delta_.assign(size, glm::dvec3(0.0));
      for (const FfdOffset& o : spec.offsets) {
        const auto& ix = o.index;
        if (ix[0] < 0 || ix[1] < 0 || ix[2] < 0 || ix[0] > degree_[0] || ix[1] > degree_[1] || ix[2] > degree_[2]) continue;
        const glm::dvec3 d(o.delta[0].value(t), o.delta[1].value(t), o.delta[2].value(t));
        moved_.push_back({ix[0], ix[1], ix[2], d});
        delta_[(static_cast<std::size_t>(ix[0]) * (degree_[1] + 1) + ix[1]) * (degree_[2] + 1) + ix[2]] += d;
      }
      // Per point, the sparse sum costs ~25 flops per moved point, the lattice contraction ~9 per
      // lattice point: sum the moved points while they are under a third of the lattice.
      sparse_ = moved_.size() * 3 <= size;
      if (sparse_) delta_.clear();
      else moved_.clear();
      break;
    }
  }
}

template <bool kJacobian>
glm::dvec3 Deformation::eval_ffd(const glm::dvec3& x, glm::dmat3* jac) const {
  double bu[kMaxFfdDegree + 1], bv[kMaxFfdDegree + 1], bw[kMaxFfdDegree + 1];
  double du[kMaxFfdDegree + 1], dv[kMaxFfdDegree + 1], dw[kMaxFfdDegree + 1];
  glm::dvec3 s;
  for (int c = 0; c < 3; ++c) s[c] = 0.5 * ((x[c] - centre_[c]) * inv_half_[c] + 1.0);
  bernstein<kJacobian>(degree_[0], s.x, binom_[0].data(), binom_low_[0].data(), bu, du);
  bernstein<kJacobian>(degree_[1], s.y, binom_[1].data(), binom_low_[1].data(), bv, dv);
  bernstein<kJacobian>(degree_[2], s.z, binom_[2].data(), binom_low_[2].data(), bw, dw);
  glm::dvec3 d(0.0), gx(0.0), gy(0.0), gz(0.0);  // displacement and its derivatives in s, t, r
  if (sparse_) {
    for (const Moved& m : moved_) {
      const double vw = bv[m.j] * bw[m.k];
      d += (bu[m.i] * vw) * m.delta;
      if constexpr (kJacobian) {
        gx += (du[m.i] * vw) * m.delta;
        gy += (bu[m.i] * dv[m.j] * bw[m.k]) * m.delta;
        gz += (bu[m.i] * bv[m.j] * dw[m.k]) * m.delta;
      }
    }
  } else {
    const int l = degree_[0], mm = degree_[1], n = degree_[2];
    const glm::dvec3* c = delta_.data();
    for (int i = 0; i <= l; ++i) {
      glm::dvec3 ui(0.0), uvi(0.0), uwi(0.0);
      for (int j = 0; j <= mm; ++j, c += n + 1) {
        glm::dvec3 tk(0.0), twk(0.0);
        for (int k = 0; k <= n; ++k) {
          tk += bw[k] * c[k];
          if constexpr (kJacobian) twk += dw[k] * c[k];
        }
        ui += bv[j] * tk;
        if constexpr (kJacobian) {
          uvi += dv[j] * tk;
          uwi += bv[j] * twk;
        }
      }
      d += bu[i] * ui;
      if constexpr (kJacobian) {
        gx += du[i] * ui;
        gy += bu[i] * uvi;
        gz += bu[i] * uwi;
      }
    }
  }
  if constexpr (kJacobian) {
    // ds/dx = inv_half / 2 (0 on a flat axis).
    *jac = glm::dmat3(1.0);
    (*jac)[0] += gx * (0.5 * inv_half_.x);
    (*jac)[1] += gy * (0.5 * inv_half_.y);
    (*jac)[2] += gz * (0.5 * inv_half_.z);
  }
  return x + d;
}

template <DeformType kType, bool kJacobian, int kA, int kP>
inline glm::dvec3 Deformation::eval_as(const glm::dvec3& x, glm::dmat3* jac) const {
  // Axes fixed at compile time in the batch loops (kA >= 0), read from the object otherwise.
  const int a = kA < 0 ? a_ : kA, p = kA < 0 ? p_ : kP, q = kA < 0 ? q_ : 3 - kA - kP;
  glm::dvec3 y = x;
  if constexpr (kType == DeformType::kTwist) {
      const double w = (x[a] - centre_[a]) * inv_half_[a];
      const double phi = 0.5 * alpha_ * (w + 1.0);
      const double c = portable::cos(phi), s = portable::sin(phi);
      const double dp = x[p] - centre_[p], dq = x[q] - centre_[q];
      y[p] = centre_[p] + c * dp - s * dq;
      y[q] = centre_[q] + s * dp + c * dq;
      if constexpr (kJacobian) {
        const double dphi = 0.5 * alpha_ * inv_half_[a];
        glm::dmat3& j = *jac;
        j = glm::dmat3(0.0);
        j[a][a] = 1.0;
        j[a][p] = (-s * dp - c * dq) * dphi;
        j[a][q] = (c * dp - s * dq) * dphi;
        j[p][p] = c;
        j[p][q] = s;
        j[q][p] = -s;
        j[q][q] = c;
      }
      return y;
  } else if constexpr (kType == DeformType::kTaper) {
      const double u = (x[a] - centre_[a]) * inv_half_[a];
      double r, dr;
      if (profile_ == TaperProfile::kQuadratic) {
        r = 1.0 + taper_c_ * (1.0 - u * u);
        dr = -2.0 * taper_c_ * u;
      } else if (profile_ == TaperProfile::kLinear) {
        r = 1.0 + taper_c_ * (u + 1.0);
        dr = taper_c_;
      } else {
        r = profile_track_.value(u);
        dr = profile_track_.derivative(u);
      }
      const double dp = x[p] - centre_[p], dq = x[q] - centre_[q];
      y[p] = centre_[p] + r * dp;
      y[q] = centre_[q] + r * dq;
      if constexpr (kJacobian) {
        glm::dmat3& j = *jac;
        j = glm::dmat3(0.0);
        j[a][a] = 1.0;
        j[a][p] = dr * inv_half_[a] * dp;
        j[a][q] = dr * inv_half_[a] * dq;
        j[p][p] = r;
        j[q][q] = r;
      }
      return y;
  } else if constexpr (kType == DeformType::kBend) {
      // Barr's bend relative to the pivot a_fixed_ (where the local angle is 0), then the rigid
      // rotation by alpha_ (the pivot's own angle; 0 unless phi keeps one sign over the box).
      // p = toward (b), q = the third axis (unchanged).
      const double ab = std::clamp(x[a], amin_, amax_);
      const double s = ab - a_fixed_;
      const double th = kappa_ * s;
      const double cs = portable::cos(th), sn = portable::sin(th);
      // X = sin(th) / kappa, Y = (1 - cos th) / kappa, without cancellation near th = 0.
      double bx = s, by = 0.0;
      if (kappa_ != 0.0) {
        bx = sn / kappa_;
        by = (cs > 0.0 ? sn * sn / (1.0 + cs) : 1.0 - cs) / kappa_;
      }
      const double db = x[p] - b0_, out = x[a] - ab;
      const double la = bx - db * sn + out * cs;
      const double lb = by + db * cs + out * sn;
      const double cp = cos_alpha_, sp = sin_alpha_;
      y[a] = a_fixed_ + cp * la - sp * lb;
      y[p] = b0_ + sp * la + cp * lb;
      if constexpr (kJacobian) {
        const bool inside = x[a] > amin_ && x[a] < amax_;
        const double f = inside ? 1.0 - kappa_ * db : 1.0;
        const double laa = f * cs, lba = f * sn, lab = -sn, lbb = cs;  // d(la, lb) / d(a, b)
        glm::dmat3& j = *jac;
        j = glm::dmat3(0.0);
        j[q][q] = 1.0;
        j[a][a] = cp * laa - sp * lba;
        j[a][p] = sp * laa + cp * lba;
        j[p][a] = cp * lab - sp * lbb;
        j[p][p] = sp * lab + cp * lbb;
      }
      return y;
  } else {
    return eval_ffd<kJacobian>(x, jac);
  }
}

template <bool kJacobian>
glm::dvec3 Deformation::eval(const glm::dvec3& x, glm::dmat3* jac) const {
  switch (type_) {
    case DeformType::kTwist: return eval_as<DeformType::kTwist, kJacobian, -1, -1>(x, jac);
    case DeformType::kTaper: return eval_as<DeformType::kTaper, kJacobian, -1, -1>(x, jac);
    case DeformType::kBend: return eval_as<DeformType::kBend, kJacobian, -1, -1>(x, jac);
    case DeformType::kFfd: break;
  }
  return eval_ffd<kJacobian>(x, jac);
}


glm::dvec3 Deformation::apply(const glm::dvec3& p) const { return eval<false>(p, nullptr); }

glm::dmat3 Deformation::jacobian(const glm::dvec3& p) const {
  glm::dmat3 j(1.0);
  eval<true>(p, &j);
  return j;
}

template <DeformType kType, bool kNormals, class V, int kA, int kP>
void Deformation::apply_batch(std::span<V> positions, std::span<V> normals) const {
  glm::dmat3 j(1.0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if constexpr (kNormals) {
      positions[i] = V(eval_as<kType, true, kA, kP>(glm::dvec3(positions[i]), &j));
      normals[i] = V(transform_normal(j, glm::dvec3(normals[i])));
    } else {
      positions[i] = V(eval_as<kType, false, kA, kP>(glm::dvec3(positions[i]), nullptr));
    }
  }
}

template <DeformType kType, bool kNormals, class V>
void Deformation::apply_axes(std::span<V> positions, std::span<V> normals) const {
  switch (a_ * 3 + p_) {
    case 1: return apply_batch<kType, kNormals, V, 0, 1>(positions, normals);
    case 2: return apply_batch<kType, kNormals, V, 0, 2>(positions, normals);
    case 3: return apply_batch<kType, kNormals, V, 1, 0>(positions, normals);
    case 5: return apply_batch<kType, kNormals, V, 1, 2>(positions, normals);
    case 6: return apply_batch<kType, kNormals, V, 2, 0>(positions, normals);
    case 7: return apply_batch<kType, kNormals, V, 2, 1>(positions, normals);
    default: return apply_batch<kType, kNormals, V, -1, -1>(positions, normals);
  }
}

template <bool kNormals, class V>
void Deformation::apply_typed(std::span<V> positions, std::span<V> normals) const {
  switch (type_) {
    case DeformType::kTwist: return apply_axes<DeformType::kTwist, kNormals, V>(positions, normals);
    case DeformType::kTaper: return apply_axes<DeformType::kTaper, kNormals, V>(positions, normals);
    case DeformType::kBend: return apply_axes<DeformType::kBend, kNormals, V>(positions, normals);
    case DeformType::kFfd: return apply_batch<DeformType::kFfd, kNormals, V, -1, -1>(positions, normals);
  }
}

void Deformation::apply(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const {
  if (normals.size() == positions.size() && !normals.empty()) apply_typed<true, glm::vec3>(positions, normals);
  else apply_typed<false, glm::vec3>(positions, {});
}

template <bool kNormals>
void DeformStack::apply_batch(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const {
  // Blocks of points in double precision go through every step (each step's own tight loop).
  constexpr std::size_t kBlock = 256;
  std::array<glm::dvec3, kBlock> p, n;
  for (std::size_t at = 0; at < positions.size(); at += kBlock) {
    const std::size_t len = std::min(kBlock, positions.size() - at);
    for (std::size_t i = 0; i < len; ++i) p[i] = glm::dvec3(positions[at + i]);
    if constexpr (kNormals) {
      for (std::size_t i = 0; i < len; ++i) n[i] = glm::dvec3(normals[at + i]);
    }
    const std::span<glm::dvec3> ps(p.data(), len), ns(n.data(), kNormals ? len : 0);
    for (const Deformation& d : steps_) d.apply_typed<kNormals, glm::dvec3>(ps, ns);
    for (std::size_t i = 0; i < len; ++i) positions[at + i] = glm::vec3(p[i]);
    if constexpr (kNormals) {
      for (std::size_t i = 0; i < len; ++i) normals[at + i] = glm::vec3(n[i]);
    }
  }
}

DeformStack::DeformStack(std::span<const DeformSpec> specs, const Box& rest_bounds, double t) {
  steps_.reserve(specs.size());
  for (const DeformSpec& s : specs) steps_.emplace_back(s, s.box ? *s.box : rest_bounds, t);
}

glm::dvec3 DeformStack::apply(const glm::dvec3& p) const {
  glm::dvec3 x = p;
  for (const Deformation& d : steps_) x = d.apply(x);
  return x;
}

glm::dmat3 DeformStack::jacobian(const glm::dvec3& p) const {
  glm::dvec3 x = p;
  glm::dmat3 j(1.0);
  for (const Deformation& d : steps_) {
    j = d.jacobian(x) * j;
    x = d.apply(x);
  }
  return j;
}

void DeformStack::apply(std::span<glm::vec3> positions, std::span<glm::vec3> normals) const {
  if (steps_.size() == 1) return steps_[0].apply(positions, normals);
  if (normals.size() == positions.size() && !normals.empty()) apply_batch<true>(positions, normals);
  else apply_batch<false>(positions, {});
}

}  // namespace animation

namespace animation {
namespace {

void validate_ffd(const DeformSpec& s, SpecProblems& p) {
  for (int k = 0; k < 3; ++k) {
    if (s.degree[k] < 1 || s.degree[k] > kMaxFfdDegree) p.push_back({"/degree/" + std::to_string(k), "expected an integer degree in [1, 16]"});
  }
  if (!p.empty()) return;
  for (std::size_t n = 0; n < s.offsets.size(); ++n) {
    const std::string at = "/offsets/" + std::to_string(n) + "/index";
    const std::array<int, 3>& ix = s.offsets[n].index;
    for (int k = 0; k < 3; ++k) {
      if (ix[k] < 0 || ix[k] > s.degree[k]) {
        p.push_back({at + "/" + std::to_string(k), "expected an integer in [0, " + std::to_string(s.degree[k]) + "] (the degree along " +
                                                       std::string(1, "xyz"[k]) + ")"});
      }
    }
    for (std::size_t m = 0; m < n; ++m) {
      if (s.offsets[m].index == ix) {
        p.push_back({at, "this control point is already moved by an earlier offset"});
        break;
      }
    }
  }
}

}  // namespace

SpecProblems DeformSpec::validate() const {
  SpecProblems p;
  if (box) {
    for (int k = 0; k < 3; ++k) {
      if (box->min[k] > box->max[k]) p.push_back({"/box/1/" + std::to_string(k), "expected max >= min on every axis (equal for a flat box)"});
    }
  }
  if (type == DeformType::kBend && toward == axis) p.push_back({"/toward", "expected an axis other than the bend axis"});
  if (type == DeformType::kTaper && profile == TaperProfile::kKeyed) {
    if (profile_points.size() < 2) p.push_back({"/points", "expected at least 2 profile points [[u, r], ...] (u: -1 at the box min, +1 at its max)"});
    for (std::size_t i = 1; i < profile_points.size(); ++i) {
      if (!(profile_points[i].x > profile_points[i - 1].x)) p.push_back({"/points/" + std::to_string(i) + "/0", "expected u to increase strictly"});
    }
  }
  if (type == DeformType::kFfd) validate_ffd(*this, p);
  return p;
}

}  // namespace animation
