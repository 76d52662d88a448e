#include "animation/compose.h"

#include "animation/rotation.h"
#include "portable/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace animation {
namespace {

double tan_half(double fov_y) { return portable::tan(0.5 * fov_y); }

// The roots T > 0 of a T^2 + b T + c = 0 (a linear equation when a is negligible).
std::vector<double> positive_roots(double a, double b, double c) {
  std::vector<double> out;
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (!(scale > 0.0)) return out;
  if (std::abs(a) <= 1e-14 * scale) {
    if (std::abs(b) > 0.0) out.push_back(-c / b);
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      // The stable pair: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q.
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      out.push_back(q / a);
      if (q != 0.0) out.push_back(c / q);
    }
  }
  std::erase_if(out, [](double T) { return !(T > 0.0) || !std::isfinite(T); });
  return out;
}

// The rotation taking the pair (d1, d2) onto (w1, w2) (unit vectors): bisector onto bisector,
// plane normal onto plane normal; exact when the angles between the pairs agree.
glm::dquat align_pairs(const glm::dvec3& d1, const glm::dvec3& d2, const glm::dvec3& w1, const glm::dvec3& w2) {
  const glm::dvec3 md = glm::normalize(d1 + d2), nd = glm::normalize(glm::cross(d1, d2));
  const glm::dvec3 mw = glm::normalize(w1 + w2), nw = glm::normalize(glm::cross(w1, w2));
  const glm::dquat from = quat_from_basis(md, nd, glm::cross(md, nd));
  const glm::dquat to = quat_from_basis(mw, nw, glm::cross(mw, nw));
  return safe_normalize(to * glm::conjugate(from));
}

}  // namespace

glm::dvec3 screen_direction(const glm::dvec2& s, double fov_y, double aspect) {
  const double t = tan_half(fov_y);
  return glm::normalize(glm::dvec3(s.x * aspect * t, s.y * t, -1.0));
}

std::optional<glm::dvec2> screen_position(const glm::dvec3& d, double fov_y, double aspect) {
  if (!(d.z < 0.0)) return std::nullopt;
  const double t = tan_half(fov_y);
  return glm::dvec2(d.x / (-d.z * aspect * t), d.y / (-d.z * t));
}

double screen_error(const glm::dquat& orientation, const glm::dvec3& to_subject, const glm::dvec2& wanted, double fov_y, double aspect) {
  const glm::dvec3 d = unit_vector(to_subject);
  if (d == glm::dvec3(0.0)) return 0.0;
  const auto at = screen_position(glm::conjugate(orientation) * d, fov_y, aspect);
  return at ? glm::length(*at - wanted) : std::numeric_limits<double>::infinity();
}

std::optional<ComposedView> compose_view(const glm::dvec3& to_subject, const glm::dvec3& up_raw, const glm::dvec2& s, double fov_y, double aspect) {
  const glm::dvec3 w = unit_vector(to_subject), u = unit_vector(up_raw);
  if (w == glm::dvec3(0.0) || u == glm::dvec3(0.0)) return std::nullopt;
  const glm::dvec3 d = screen_direction(s, fov_y, aspect);
  const double c = -d.z, dx = d.x, dy = d.y;
  // Elevation: with the view at angle theta above the plane normal to u, w . u must equal
  // dy cos(theta) + c sin(theta) = rho sin(theta + beta).
  const double rho = std::sqrt(dy * dy + c * c), beta = portable::atan2(dy, c);
  const double sin_e = glm::dot(w, u);
  ComposedView out;
  double ratio = sin_e / rho;
  if (std::abs(ratio) > 1.0) ratio = std::copysign(1.0, ratio), out.exact = false;
  // Of the two solutions theta + beta = asin(ratio) and pi - asin(ratio), the one with
  // |theta| < pi / 2 (the view not past the pole) and nearer the subject's own elevation.
  const double a = portable::asin(ratio);
  const double candidates[2] = {a - beta, std::numbers::pi - a - beta};
  const double elevation = portable::asin(std::clamp(sin_e, -1.0, 1.0));
  double theta = candidates[0];
  if (!(std::abs(theta) < 0.5 * std::numbers::pi) ||
      (std::abs(candidates[1]) < 0.5 * std::numbers::pi && std::abs(candidates[1] - elevation) < std::abs(theta - elevation))) {
    theta = candidates[1];
  }
  if (!(std::abs(theta) < 0.5 * std::numbers::pi)) {
    // Only a view past the pole (a camera upside down against up) would show it there: the
    // nearest view short of the pole.
    theta = std::clamp(candidates[0], -0.5 * std::numbers::pi + 1e-6, 0.5 * std::numbers::pi - 1e-6);
    out.exact = false;
  }
  // Yaw: in the plane normal to u, w's direction is A h + B (h x u) for the view's horizontal
  // direction h, A = c cos(theta) - dy sin(theta), B = dx; so h = (A e1 - B e2) / |(A, B)| with
  // e1 = w's horizontal direction and e2 = e1 x u.
  const glm::dvec3 wh = w - sin_e * u;
  const double whl = glm::length(wh);
  if (!(whl > 1e-12)) return std::nullopt;
  const glm::dvec3 e1 = wh / whl, e2 = glm::cross(e1, u);
  const double A = c * portable::cos(theta) - dy * portable::sin(theta), B = dx;
  const double ab = std::sqrt(A * A + B * B);
  if (!(ab > 0.0)) return std::nullopt;
  const glm::dvec3 h = (A * e1 - B * e2) / ab;
  out.view = portable::cos(theta) * h + portable::sin(theta) * u;
  return out;
}

std::optional<TwoSubjects> compose_two(const glm::dvec3& to_a, const glm::dvec3& to_b, const glm::dvec2& s_a, const glm::dvec2& s_b, double aspect,
                                       double fov_min, double fov_max, double preferred_fov) {
  const glm::dvec3 wa = unit_vector(to_a), wb = unit_vector(to_b);
  if (wa == glm::dvec3(0.0) || wb == glm::dvec3(0.0) || s_a == s_b) return std::nullopt;
  const double cos_g = std::clamp(glm::dot(wa, wb), -1.0, 1.0);
  if (!(glm::length(glm::cross(wa, wb)) > 1e-9)) return std::nullopt;
  const glm::dvec2 pa(s_a.x * aspect, s_a.y), pb(s_b.x * aspect, s_b.y);
  const double P = glm::dot(pa, pb), A = glm::dot(pa, pa), B = glm::dot(pb, pb), k = cos_g * cos_g;
  std::vector<double> fovs;
  for (double T : positive_roots(P * P - k * A * B, 2.0 * P - k * (A + B), 1.0 - k)) {
    if ((P * T + 1.0 >= 0.0) == (cos_g >= 0.0)) fovs.push_back(2.0 * portable::atan(std::sqrt(T)));
  }
  TwoSubjects out;
  double best = std::numeric_limits<double>::infinity();
  for (double f : fovs) {
    if (f >= fov_min && f <= fov_max && std::abs(f - preferred_fov) < best) best = std::abs(f - preferred_fov), out.fov_y = f;
  }
  if (!std::isfinite(best)) {
    // No exact solution in range: the end of the range nearer to a root (the wider end without one).
    out.exact = false;
    out.fov_y = fov_max;
    double gap = std::numeric_limits<double>::infinity();
    for (double f : fovs)
      for (double end : {fov_min, fov_max})
        if (std::abs(f - end) < gap) gap = std::abs(f - end), out.fov_y = end;
  }
  const glm::dvec3 da = screen_direction(s_a, out.fov_y, aspect), db = screen_direction(s_b, out.fov_y, aspect);
  out.orientation = align_pairs(da, db, wa, wb);
  // The composition as achieved: where each subject lands on screen.
  out.error = std::max(screen_error(out.orientation, wa, s_a, out.fov_y, aspect), screen_error(out.orientation, wb, s_b, out.fov_y, aspect));
  return out;
}

namespace {

// The frame of toric_position: u along AB, h and v perpendicular to it (h level, v up-ish).
struct ToricFrame {
  glm::dvec3 u, h, v;
};

ToricFrame toric_frame(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& up) {
  ToricFrame f;
  f.u = unit_vector(b - a);
  glm::dvec3 h = glm::cross(f.u, unit_vector(up));
  if (!(glm::length(h) > 1e-9)) h = glm::cross(f.u, glm::dvec3(1, 0, 0));
  if (!(glm::length(h) > 1e-9)) h = glm::cross(f.u, glm::dvec3(0, 0, 1));
  f.h = glm::normalize(h);
  f.v = glm::cross(f.h, f.u);
  return f;
}

}  // namespace

glm::dvec3 toric_position(const glm::dvec3& a, const glm::dvec3& b, const ToricCoordinates& t, const glm::dvec3& up) {
  const ToricFrame f = toric_frame(a, b, up);
  const double alpha = std::clamp(t.alpha, 1e-9, std::numbers::pi - 1e-9);
  const double beta = 0.5 * std::clamp(t.theta, 1e-9, std::max(2.0 * (std::numbers::pi - alpha) - 1e-9, 1e-9));
  const double ap = glm::length(b - a) * portable::sin(alpha + beta) / portable::sin(alpha);
  const glm::dvec3 d = portable::cos(t.phi) * f.h + portable::sin(t.phi) * f.v;
  return a + ap * (portable::cos(beta) * f.u + portable::sin(beta) * d);
}

ToricCoordinates toric_coordinates(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& up) {
  const ToricFrame f = toric_frame(a, b, up);
  ToricCoordinates t;
  t.alpha = angle_between(a - p, b - p);
  t.theta = 2.0 * angle_between(b - a, p - a);
  const glm::dvec3 off = (p - a) - glm::dot(p - a, f.u) * f.u;  // perpendicular to AB
  t.phi = portable::atan2(glm::dot(off, f.v), glm::dot(off, f.h));
  return t;
}

}  // namespace animation
