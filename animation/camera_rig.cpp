#include "animation/camera_rig.h"

#include "animation/rotation.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <utility>

namespace animation {
namespace {

// sin of the half-angle of the degenerate cone around the up hint (2 degrees).
const double kConeSin = portable::sin(2.0 * constants::kDegToRad);

double sin_between(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
  return glm::length(glm::cross(a / la, b / lb));
}

}  // namespace

namespace {

// Screen position keys (t, x, y) as x and y tracks (0 without keys).
std::pair<ScalarTrack, ScalarTrack> screen_tracks(const std::vector<glm::dvec3>& keys) {
  std::vector<glm::dvec2> xs, ys;
  for (const glm::dvec3& k : keys) xs.push_back({k.x, k.y}), ys.push_back({k.x, k.z});
  return {xs.empty() ? ScalarTrack(0.0) : ScalarTrack(xs), ys.empty() ? ScalarTrack(0.0) : ScalarTrack(ys)};
}

// The rig's vertical fov over time: its keys, or the constant fov_y.
ScalarTrack fov_track(const RigSpec& r) { return r.fov_keys.empty() ? ScalarTrack(r.fov_y_rad) : ScalarTrack(r.fov_keys); }

// ToricSpec::alpha_from_screen: alpha(t) is the angle between the screen directions of its two
// subjects' screen keys at the rig's fov, so that compose_two keeps that fov. Empty otherwise.
std::function<double(double)> screen_alpha(const RigSpec& r) {
  if (!r.toric || !r.toric->alpha_from_screen) return {};
  const auto a = screen_tracks(r.toric->screen_keys[0]), b = screen_tracks(r.toric->screen_keys[1]);
  const ScalarTrack fov = fov_track(r);
  return [a, b, fov, aspect = r.aspect](double t) {
    const double f = std::clamp(fov.value(t), constants::kMinFovYRad, constants::kMaxFovYRad);
    return angle_between(screen_direction({a.first.value(t), a.second.value(t)}, f, aspect),
                         screen_direction({b.first.value(t), b.second.value(t)}, f, aspect));
  };
}

std::optional<ToricMotion> make_toric(const RigSpec& r) {
  if (!r.toric || r.samples) return std::nullopt;
  return ToricMotion(*r.toric, r.up.vector, screen_alpha(r));
}

// The camera's motion: its path and timing; for a toric path a polyline through its positions at
// its sample times, with those times as key_times, so that distance and arc length are the
// polyline's.
PathMotion make_motion(const RigSpec& r, const std::optional<ToricMotion>& toric) {
  if (!toric) return PathMotion(r.path, r.timing);
  PathSpec path;
  path.type = PathType::kLinear;
  TimingSpec timing;
  timing.mode = TimingSpec::Mode::kKeyTimes;
  timing.key_times = toric->sample_times();
  for (double t : timing.key_times) path.points.push_back(toric->position(t));
  return PathMotion(path, timing);
}

}  // namespace

CameraRig::CameraRig(const RigSpec& spec) : spec_(spec), toric_(make_toric(spec)), motion_(make_motion(spec, toric_)) {
  const TimingSpec companion = spec_.companion_timing();
  if (spec_.look.mode == LookSpec::Mode::kFocus && spec_.look.target_path) target_.emplace(*spec_.look.target_path, companion);
  if (spec_.up.mode == UpSpec::Mode::kCurve && spec_.up.path) up_curve_.emplace(*spec_.up.path, companion);
  if (spec_.up.mode == UpSpec::Mode::kFrenet) frenet_.emplace(motion_.arc_length().curve(), spec_.up.vector);
  if (spec_.up.mode == UpSpec::Mode::kRmf) rmf_.emplace(motion_.arc_length().curve(), spec_.up.vector);
  if (spec_.look.mode == LookSpec::Mode::kKeys) {
    std::vector<glm::dquat> q = spec_.look.quaternions;
    if (q.empty()) {
      for (const glm::dvec3& e : spec_.look.euler) q.push_back(quat_from_euler(spec_.look.order, e));
    }
    keys_ = OrientationTrack(spec_.look.key_times, q, spec_.look.interpolation, spec_.look.order, spec_.look.euler);
  }
  if (spec_.look.mode == LookSpec::Mode::kCompose) {
    for (const Subject& sub : spec_.look.subjects) {
      SubjectTrack track;
      if (sub.path) track.path.emplace(*sub.path, companion);
      std::tie(track.x, track.y) = screen_tracks(sub.screen_keys);
      subjects_.push_back(std::move(track));
    }
  }
  roll_ = ScalarTrack(spec_.roll_keys);
  fov_ = fov_track(spec_);
  aperture_ = ScalarTrack(spec_.lens.aperture_keys);
  focus_ = ScalarTrack(spec_.lens.focus_keys);
  if (spec_.samples) {
    const RigSpec::Samples& m = *spec_.samples;
    sample_distance_.assign(m.positions.size(), 0.0);
    for (std::size_t i = 1; i < m.positions.size(); ++i) sample_distance_[i] = sample_distance_[i - 1] + glm::distance(m.positions[i - 1], m.positions[i]);
    return;
  }
  // Two composed subjects fix the whole orientation: no view-and-up cones to smooth.
  if (spec_.look.mode != LookSpec::Mode::kKeys && subjects_.size() != 2) find_cones();
}

glm::dvec3 CameraRig::subject_at(std::size_t i, double t) const {
  return subjects_[i].path ? subjects_[i].path->position(t) : spec_.look.subjects[i].point;
}

glm::dvec2 CameraRig::screen_at(std::size_t i, double t) const { return {subjects_[i].x.value(t), subjects_[i].y.value(t)}; }

// Two subjects at their screen positions: orientation and fov from compose_two (the fov in
// fov_range nearest the rig's own). Subjects seen in one direction (or at the camera) fall back
// to the first subject composed alone at the mean of the two positions (view_and_hint).
void CameraRig::compose(Pose& p, double s, double u) const {
  const double t = p.time;
  const auto two = compose_two(subject_at(0, t) - p.position, subject_at(1, t) - p.position, screen_at(0, t), screen_at(1, t), spec_.aspect,
                               spec_.look.fov_range.x, spec_.look.fov_range.y, p.fov_y_rad);
  if (two) {
    p.orientation = two->orientation;
    p.fov_y_rad = two->fov_y;
    p.composition_error = two->error;
    return;
  }
  p.orientation = safe_normalize(frame(t, s, u, p.position));
  p.composition_error = composition_error(p);
}

// The largest distance of a subject from its screen position at p (0 for a subject at the
// camera, infinity for one behind it).
double CameraRig::composition_error(const Pose& p) const {
  double e = 0.0;
  for (std::size_t i = 0; i < subjects_.size(); ++i) {
    e = std::max(e, screen_error(p.orientation, subject_at(i, p.time) - p.position, screen_at(i, p.time), p.fov_y_rad, spec_.aspect));
  }
  return e;
}

// The secant's point `ahead` metres of arc length past s: past the end of an open path it
// continues along the end tangent, on a closed path it wraps around.
glm::dvec3 CameraRig::secant_point(double s) const {
  const ArcLength& arc = motion_.arc_length();
  const Curve& c = arc.curve();
  const double L = arc.length();
  const double s2 = s + spec_.look.ahead;
  if (spec_.path.closed && L > 0.0) return c.position(arc.param_at_distance(std::fmod(s2, L)));
  if (s2 <= L) return c.position(arc.param_at_distance(s2));
  return c.position(c.u_max()) + (s2 - L) * c.tangent(c.u_max());
}

std::optional<glm::dvec3> CameraRig::look_point(double t) const {
  if (spec_.samples) return std::nullopt;
  if (spec_.look.mode == LookSpec::Mode::kFocus) return target_ ? target_->position(t) : spec_.look.target;
  if (spec_.look.mode == LookSpec::Mode::kSecant) return secant_point(motion_.distance(t));
  return std::nullopt;
}

std::optional<glm::dvec3> CameraRig::up_point(double t) const {
  if (spec_.samples || spec_.up.mode != UpSpec::Mode::kCurve || !up_curve_) return std::nullopt;
  return up_curve_->position(t);
}

CameraRig::Place CameraRig::place(double t) const {
  const double s = motion_.distance(t), u = motion_.param_at(s);
  return {s, u, toric_ ? toric_->position(t) : motion_.arc_length().curve().position(u)};
}

void CameraRig::view_and_hint(double t, double s, double u, const glm::dvec3& position, glm::dvec3& view,
                              glm::dvec3& hint) const {
  const glm::dvec3 travel = toric_ ? toric_->travel(t) : motion_.arc_length().curve().tangent(u);
  const double scale = std::max(1.0, glm::length(position));
  switch (spec_.up.mode) {
    case UpSpec::Mode::kWorld: hint = spec_.up.vector; break;
    case UpSpec::Mode::kCurve: hint = up_curve_ ? up_curve_->position(t) - position : spec_.up.vector; break;
    case UpSpec::Mode::kFrenet: hint = frenet_->normal(u); break;
    case UpSpec::Mode::kRmf: hint = rmf_->up(u); break;
  }
  view = travel;
  switch (spec_.look.mode) {
    case LookSpec::Mode::kFocus: {
      const glm::dvec3 f = target_ ? target_->position(t) : spec_.look.target;
      if (safe_length(f - position) > constants::kRelativeEpsilon * std::max(scale, safe_length(f))) view = f - position;
      break;
    }
    case LookSpec::Mode::kSecant: {
      const glm::dvec3 p2 = secant_point(s);
      if (glm::length(p2 - position) > constants::kRelativeEpsilon * scale) view = p2 - position;
      break;
    }
    case LookSpec::Mode::kCompose: {
      // The first subject at its screen position (two subjects: at the mean of theirs, the
      // fallback of compose()); no view (a subject at the camera or on the hint's line, or no
      // subject in an unvalidated spec): travel.
      if (subjects_.empty()) break;
      glm::dvec2 at = screen_at(0, t);
      if (subjects_.size() == 2) at = 0.5 * (at + screen_at(1, t));
      const double fov = std::clamp(fov_.value(t), constants::kMinFovYRad, constants::kMaxFovYRad);
      if (const auto v = compose_view(subject_at(0, t) - position, hint, at, fov, spec_.aspect)) view = v->view;
      break;
    }
    case LookSpec::Mode::kTangent:
    case LookSpec::Mode::kKeys: break;
  }
}

// The whole shot looks along its up hint: the up chosen once at t = 0 (look_rotation's
// fallback axis) is carried from sample to sample by projecting it off each new view
// direction (steps of T / n are small, so the projection is well conditioned and the up
// turns only as much as the view does: a rotation-minimising up, to first order).
void CameraRig::carry_up(int n) {
  const double T = duration();
  auto view_at = [&](double t) {
    const Place at = place(t);
    glm::dvec3 view, hint;
    view_and_hint(t, at.s, at.u, at.position, view, hint);
    return unit_vector(view);
  };
  glm::dvec3 up = look_rotation(view_at(0.0), spec_.up.vector) * glm::dvec3(0.0, 1.0, 0.0);
  carried_up_.assign(static_cast<std::size_t>(n) + 1, up);
  for (int i = 1; i <= n; ++i) {
    const glm::dvec3 v = view_at(T * i / n);
    const glm::dvec3 next = unit_vector(up - glm::dot(up, v) * v);
    if (next != glm::dvec3(0.0)) up = next;  // a view that turned by 90 degrees in one step keeps the last up
    carried_up_[static_cast<std::size_t>(i)] = up;
  }
}

glm::dquat CameraRig::frame(double t, double s, double u, const glm::dvec3& position) const {
  glm::dvec3 view, hint;
  view_and_hint(t, s, u, position, view, hint);
  if (!carried_up_.empty()) {
    const double n = static_cast<double>(carried_up_.size() - 1);
    const double x = std::clamp(duration() > 0.0 ? t / duration() : 0.0, 0.0, 1.0) * n;
    const auto k = std::min(static_cast<std::size_t>(x), carried_up_.size() - 2);
    const double w = x - static_cast<double>(k);
    return look_rotation(view, (1.0 - w) * carried_up_[k] + w * carried_up_[k + 1]);
  }
  for (const Cone& cone : cones_) {
    if (t > cone.t0 && t < cone.t1) {
      // Inside a degenerate cone: the up of the minimal rotation between the boundary frames.
      glm::dquat q;
      if (cone.has0 && cone.has1) q = slerp(cone.q0, cone.q1, (t - cone.t0) / (cone.t1 - cone.t0));
      else q = cone.has0 ? cone.q0 : cone.q1;
      return look_rotation(view, q * glm::dvec3(0.0, 1.0, 0.0));
    }
  }
  return look_rotation(view, hint);
}

void CameraRig::find_cones() {
  const double T = duration();
  if (!(T > 0.0)) return;
  const double want = T * 960.0;  // compared as a double: a long (or NaN) T must not overflow the cast
  const int n = want >= static_cast<double>(1 << 20) ? 1 << 20 : want > 4096.0 ? static_cast<int>(want) : 4096;
  auto view_hint = [&](double t, glm::dvec3& view, glm::dvec3& hint) {
    const Place at = place(t);
    view_and_hint(t, at.s, at.u, at.position, view, hint);
  };
  auto degenerate = [&](double t) {
    glm::dvec3 view, hint;
    view_hint(t, view, hint);
    return sin_between(view, hint) < kConeSin;
  };
  auto plain_frame = [&](double t) {
    glm::dvec3 view, hint;
    view_hint(t, view, hint);
    return look_rotation(view, hint);
  };
  // Boundary between a and b (degenerate(a) != degenerate(b)) by bisection.
  auto boundary = [&](double a, double b) {
    const bool da = degenerate(a);
    for (int i = 0; i < 50; ++i) {
      const double m = 0.5 * (a + b);
      if (degenerate(m) == da) a = m;
      else b = m;
    }
    return da ? b : a;  // the non-degenerate side
  };
  bool inside = degenerate(0.0);
  Cone cur{0.0, T, false, false, {}, {}};
  double prev = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double t = T * i / n;
    const bool d = degenerate(t);
    if (d != inside) {
      const double b = boundary(prev, t);
      if (d) {
        cur = Cone{b, T, true, false, plain_frame(b), {}};
      } else {
        cur.t1 = b;
        cur.has1 = true;
        cur.q1 = plain_frame(b);
        if (cur.has0 && glm::dot(cur.q0, cur.q1) < 0.0) cur.q1 = -cur.q1;  // the short arc (the same frame)
        cones_.push_back(cur);
      }
      inside = d;
    }
    prev = t;
  }
  if (inside) {
    cur.t1 = T + 1e9;  // holds to the end (and beyond)
    if (cur.t0 == 0.0 && !cur.has0) {
      // Degenerate for the whole shot: no frame outside the cone to hold, so carry an up along.
      cones_.clear();
      carry_up(n);
      return;
    }
    cones_.push_back(cur);
  }
  for (Cone& c : cones_) {
    if (!c.has0 && c.t0 == 0.0) c.t0 = -1e9;  // holds from the start (and before)
  }
}

Pose CameraRig::pose(double t) const {
  Pose p;
  p.time = t;
  if (spec_.samples && !spec_.samples->times.empty()) {
    const RigSpec::Samples& m = *spec_.samples;
    const std::size_t n = std::min({m.times.size(), m.positions.size(), m.orientations.size()});
    std::size_t k = 0;
    double w = 0.0;
    if (n > 1 && t > m.times.front()) {
      if (t >= m.times[n - 1]) {
        k = n - 1;
      } else {
        k = static_cast<std::size_t>(std::upper_bound(m.times.begin(), m.times.begin() + static_cast<std::ptrdiff_t>(n), t) - m.times.begin()) - 1;
        w = (t - m.times[k]) / (m.times[k + 1] - m.times[k]);
      }
    }
    const std::size_t k1 = std::min(k + 1, n - 1);
    p.position = glm::mix(m.positions[k], m.positions[k1], w);
    p.distance = sample_distance_[k] + w * (sample_distance_[k1] - sample_distance_[k]);
    glm::dquat b = m.orientations[k1];
    if (glm::dot(m.orientations[k], b) < 0.0) b = -b;
    p.orientation = safe_normalize(slerp(m.orientations[k], b, w));
    p.fov_y_rad = std::clamp(fov_.value(t), constants::kMinFovYRad, constants::kMaxFovYRad);
    p.ortho_height = spec_.ortho_height;
    lens(p);
    return p;
  }
  const Place at = place(t);
  const double u = at.u;
  p.distance = at.s;
  p.position = at.position;
  p.fov_y_rad = std::clamp(fov_.value(t), constants::kMinFovYRad, constants::kMaxFovYRad);
  p.ortho_height = spec_.ortho_height;
  if (subjects_.size() == 2) {
    compose(p, p.distance, u);
    lens(p);
    return p;
  }
  glm::dquat q = spec_.look.mode == LookSpec::Mode::kKeys ? keys_.value(t) : frame(t, p.distance, u, p.position);
  if (!roll_.empty()) {
    const double roll = roll_.value(t);
    // Positive roll banks right: about the view direction, the up turns towards the right.
    q = safe_normalize(quat_from_axis_angle(q * glm::dvec3(0.0, 0.0, -1.0), roll) * q);
  }
  p.orientation = safe_normalize(q);
  if (!subjects_.empty()) p.composition_error = composition_error(p);
  lens(p);
  return p;
}

void CameraRig::lens(Pose& p) const {
  const LensSpec& l = spec_.lens;
  if (l.aperture == LensSpec::Aperture::kNone || aperture_.empty() || p.ortho_height > 0.0) return;
  const double a = aperture_.value(p.time);
  if (l.aperture == LensSpec::Aperture::kRadius) {
    p.aperture_radius = std::max(a, 0.0);
  } else {
    const double focal = l.sensor_height_m / (2.0 * portable::tan(0.5 * p.fov_y_rad));
    p.aperture_radius = a > 0.0 ? focal / (2.0 * a) : 0.0;
  }
  double focus = 0.0;
  if (l.focus_on_target) {
    const glm::dvec3 f = target_ ? target_->position(p.time) : spec_.look.target;
    focus = glm::dot(f - p.position, p.forward());
    if (!(focus > 0.0)) focus = glm::distance(f, p.position);  // behind the camera (a variant looking elsewhere)
  } else if (!focus_.empty()) {
    focus = focus_.value(p.time);
  }
  p.focus_distance = std::max(focus, 1e-6);
}

}  // namespace animation

namespace animation {
namespace {

void validate_companion(const PathSpec& path, const std::string& at, const RigSpec& rig, SpecProblems& p) {
  for (SpecProblem q : path.validate()) p.push_back({at + q.where, q.what});
  for (SpecProblem q : validate_companion_path(path, rig.companion_timing(), rig.path)) p.push_back({at + q.where, q.what});
}

// The compose rules of RigSpec::validate.
void validate_compose(const RigSpec& r, SpecProblems& p) {
  const std::vector<Subject>& subjects = r.look.subjects;
  if (subjects.empty() || subjects.size() > 2) p.push_back({"/look/subjects", "compose needs one or two subjects"});
  for (std::size_t i = 0; i < subjects.size() && i < 2; ++i) {
    const std::string at = "/look/subjects/" + std::to_string(i);
    if (subjects[i].path) validate_companion(*subjects[i].path, at + "/path", r, p);
    const std::vector<glm::dvec3>& keys = subjects[i].screen_keys;
    if (keys.empty()) p.push_back({at + "/screen", "expected [x, y] or [[t, x, y], ...]"});
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (!(std::abs(keys[k].y) <= 1.0 && std::abs(keys[k].z) <= 1.0)) {
        p.push_back({at + "/screen", "screen positions are normalised image coordinates in [-1, 1]"});
      }
      if (k > 0 && !(keys[k].x > keys[k - 1].x)) p.push_back({at + "/screen", "key times must increase strictly"});
    }
  }
  if (subjects.size() == 2 && subjects[0].screen_keys.size() == 1 && subjects[1].screen_keys.size() == 1 &&
      glm::dvec2(subjects[0].screen_keys[0].y, subjects[0].screen_keys[0].z) == glm::dvec2(subjects[1].screen_keys[0].y, subjects[1].screen_keys[0].z)) {
    p.push_back({"/look/subjects/1/screen", "two subjects cannot share one screen position"});
  }
  const glm::dvec2 range = r.look.fov_range;
  if (!(range.x > 0.0 && range.x < range.y && range.y < constants::kPi)) {
    p.push_back({"/look/fov_range", "expected [min, max] degrees with 0 < min < max < 180"});
  }
  if (!r.roll_keys.empty()) p.push_back({"/roll_deg", "compose decides the roll (the up mode, or the two subjects); remove the roll keys"});
  if (r.ortho_height > 0.0) p.push_back({"/look/mode", "compose needs a perspective camera (it solves angles in the field of view)"});
  if (!(r.aspect > 0.0)) p.push_back({"/look/mode", "compose needs the image's aspect ratio > 0"});
}

// The toric rules of RigSpec::validate.
void validate_toric(const RigSpec& r, SpecProblems& p) {
  for (SpecProblem q : r.toric->validate()) p.push_back({"/path" + q.where, q.what});
  if (r.look.mode == LookSpec::Mode::kSecant) {
    p.push_back({"/look/mode", "secant looks ahead by arc length along a curve; a toric path has none (use tangent, focus or compose)"});
  }
  if (r.up.mode == UpSpec::Mode::kFrenet || r.up.mode == UpSpec::Mode::kRmf) {
    p.push_back({"/up/mode", "Frenet and rotation-minimising frames need a curve's derivatives; a toric path has none (use world or curve)"});
  }
  // Alpha from the screen keeps fov_y only where a two-subject composition may take it.
  const glm::dvec2 range = r.look.fov_range;
  auto in_range = [&](double fov) { return fov >= range.x && fov <= range.y; };
  const bool fov_ok = r.fov_keys.empty() ? in_range(r.fov_y_rad) : std::all_of(r.fov_keys.begin(), r.fov_keys.end(), [&](const glm::dvec2& k) { return in_range(k.y); });
  if (r.toric->alpha_from_screen && r.look.mode == LookSpec::Mode::kCompose && !fov_ok) {
    p.push_back({"/fov_y", "with alpha from the screen the fov is held, so it must lie within look.fov_range"});
  }
}

}  // namespace

SpecProblems RigSpec::validate() const {
  SpecProblems p;
  if (toric && !samples) {
    validate_toric(*this, p);
  } else if (!samples) {
    for (SpecProblem q : path.validate()) p.push_back({"/path" + q.where, q.what});
    for (SpecProblem q : timing.validate(key_count(path))) p.push_back({"/timing" + q.where, q.what});
  }
  if (look.mode == LookSpec::Mode::kFocus && look.target_path) validate_companion(*look.target_path, "/look/target_path", *this, p);
  if (look.mode == LookSpec::Mode::kSecant && !(look.ahead > 0.0)) p.push_back({"/look/ahead", "expected metres > 0"});
  if (up.mode == UpSpec::Mode::kCurve && up.path) validate_companion(*up.path, "/up/path", *this, p);
  if (look.mode == LookSpec::Mode::kCompose) validate_compose(*this, p);
  if (fov_keys.empty() && !(fov_y_rad > 0.0 && fov_y_rad < constants::kPi)) p.push_back({"/fov_y", "expected a field of view in (0, 180) degrees"});
  if (!(ortho_height >= 0.0)) p.push_back({"/ortho_height", "expected metres > 0"});
  return p;
}

}  // namespace animation
