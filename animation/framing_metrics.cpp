#include "animation/framing_metrics.h"

#include "animation/compose.h"
#include "animation/rotation.h"
#include "portable/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace animation {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Axis x angle (radians) of the short-arc rotation taking orientation a to b: b = r a.
glm::dvec3 rotation_vector(const glm::dquat& a, const glm::dquat& b) {
  glm::dquat r = b * glm::conjugate(a);
  if (r.w < 0.0) r = -r;
  const glm::dvec3 v(r.x, r.y, r.z);
  const double s = glm::length(v);
  if (!(s > 0.0)) return glm::dvec3(0.0);
  return v * (2.0 * portable::atan2(s, r.w) / s);
}

// Mean and max of the finite entries of `v` (0, 0 when there are none).
void mean_max(const std::vector<double>& v, double& mean, double& max) {
  double sum = 0.0;
  int n = 0;
  mean = max = 0.0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    max = n == 0 ? x : std::max(max, x);
    ++n;
  }
  if (n > 0) mean = sum / n;
}

// Screen position of subject k in sample s, or nullopt when it is behind the camera.
std::optional<glm::dvec2> subject_screen(const FramingSample& s, std::size_t k, double aspect) {
  const glm::dvec3 d = unit_vector(s.subjects[k] - s.pose.position);
  return screen_position(glm::conjugate(s.pose.orientation) * d, s.pose.fov_y_rad, aspect);
}

// The "subjects" metrics of FramingAnalysis, one per subject of the first sample.
std::vector<SubjectMetrics> subject_metrics(std::span<const FramingSample> samples, const FramingSettings& settings) {
  std::vector<SubjectMetrics> out(samples.empty() ? 0 : samples.front().subjects.size());
  const double h = settings.spacing;
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::vector<std::optional<glm::dvec2>> at;
    double sum2 = 0.0, speed_sum = 0.0;
    int front = 0, speeds = 0;
    for (const FramingSample& s : samples) {
      at.push_back(k < s.subjects.size() ? subject_screen(s, k, settings.aspect) : std::nullopt);
      const double e = at.back() ? glm::length(*at.back() - s.wanted[k]) : std::numeric_limits<double>::infinity();
      out[k].max_error = std::max(out[k].max_error, e);
      if (at.back()) sum2 += e * e, ++front;
    }
    for (std::size_t i = 1; i + 1 < at.size(); ++i) {
      if (!at[i - 1] || !at[i + 1]) continue;
      const double v = glm::length(*at[i + 1] - *at[i - 1]) / (2.0 * h);
      out[k].max_speed = std::max(out[k].max_speed, v);
      speed_sum += v;
      ++speeds;
    }
    out[k].rms_error = front > 0 ? std::sqrt(sum2 / front) : 0.0;
    out[k].mean_speed = speeds > 0 ? speed_sum / speeds : 0.0;
  }
  return out;
}

}  // namespace

std::vector<FramingSample> sample_framing(const CameraRig& rig, double t0, double t1, double h) {
  const RigSpec& spec = rig.spec();
  std::optional<PathMotion> target_motion;
  const bool focus = spec.look.mode == LookSpec::Mode::kFocus;
  if (focus && spec.look.target_path) target_motion.emplace(*spec.look.target_path, spec.companion_timing());
  const long n = t1 > t0 && h > 0.0 ? static_cast<long>(std::floor((t1 - t0) / h + 1e-9)) + 1 : 1;
  std::vector<FramingSample> out;
  out.reserve(static_cast<std::size_t>(n));
  const ArcLength& arc = rig.arc_length();
  for (long i = 0; i < n; ++i) {
    const double t = t0 + static_cast<double>(i) * h;
    FramingSample s;
    s.pose = rig.pose(t);
    s.travel = rig.toric() ? rig.toric()->travel(t) : arc.curve().tangent(arc.param_at_distance(s.pose.distance));
    if (focus) {
      s.target = target_motion ? target_motion->position(t) : spec.look.target;
      s.subjects = {*s.target};
      s.wanted = {glm::dvec2(0.0)};
    }
    for (std::size_t k = 0; k < rig.subject_count(); ++k) {
      s.subjects.push_back(rig.subject_at(k, t));
      s.wanted.push_back(rig.screen_at(k, t));
    }
    out.push_back(s);
  }
  return out;
}

double target_offset_px(const Pose& pose, const glm::dvec3& target, int image_height) {
  const glm::dvec3 c = glm::conjugate(pose.orientation) * (target - pose.position);
  if (!(c.z < 0.0)) return std::numeric_limits<double>::infinity();
  const double tan_half = portable::tan(0.5 * pose.fov_y_rad);
  return std::hypot(c.x, c.y) / -c.z / tan_half * 0.5 * image_height;
}

double roll_against(const Pose& pose, const glm::dvec3& world_up) {
  const glm::dvec3 f = pose.forward(), u = pose.up();
  const glm::dvec3 wp = world_up - glm::dot(world_up, f) * f;
  if (!(glm::length(wp) > portable::sin(1.0 / kDeg))) return kNaN;  // within 1 degree of vertical
  const glm::dvec3 w = glm::normalize(wp);
  return portable::atan2(glm::dot(u, glm::cross(f, w)), glm::dot(u, w));
}

FramingAnalysis analyse_framing(std::span<const FramingSample> samples, const FramingSettings& settings) {
  FramingAnalysis a;
  const std::size_t n = samples.size();
  const double h = settings.spacing > 0.0 ? settings.spacing : 1.0;
  a.time.resize(n);
  a.view_speed_deg_s.assign(n, kNaN);
  a.rot_speed_deg_s.assign(n, kNaN);
  a.roll_deg.assign(n, kNaN);
  std::vector<glm::dvec3> w(n, glm::dvec3(0.0)), acc(n, glm::dvec3(0.0));
  std::vector<double> accel_mag, jerk2, roll_abs, travel;
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& p = samples[i].pose;
    a.time[i] = p.time;
    a.roll_deg[i] = roll_against(p, settings.world_up) * kDeg;
    roll_abs.push_back(std::abs(a.roll_deg[i]));
    if (glm::length(samples[i].travel) > 0.0) travel.push_back(angle_between(p.forward(), samples[i].travel) * kDeg);
    if (i >= 1 && i + 1 < n) {
      const Pose &pm = samples[i - 1].pose, &pp = samples[i + 1].pose;
      a.view_speed_deg_s[i] = angle_between(pm.forward(), pp.forward()) / (2.0 * h) * kDeg;
      w[i] = rotation_vector(pm.orientation, pp.orientation) / (2.0 * h);
      a.rot_speed_deg_s[i] = glm::length(w[i]) * kDeg;
    }
  }
  for (std::size_t i = 2; i + 2 < n; ++i) {
    acc[i] = (w[i + 1] - w[i - 1]) / (2.0 * h);
    accel_mag.push_back(glm::length(acc[i]) * kDeg);
  }
  for (std::size_t i = 3; i + 3 < n; ++i) {
    const double j = glm::length((acc[i + 1] - acc[i - 1]) / (2.0 * h)) * kDeg;
    jerk2.push_back(j * j);
  }
  FramingMetrics& m = a.metrics;
  double unused = 0.0;
  mean_max(a.view_speed_deg_s, m.mean_ang_speed_deg_s, m.max_ang_speed_deg_s);
  mean_max(a.rot_speed_deg_s, m.mean_rot_speed_deg_s, m.max_rot_speed_deg_s);
  mean_max(accel_mag, unused, m.max_ang_accel_deg_s2);
  double jerk_mean = 0.0;
  mean_max(jerk2, jerk_mean, unused);
  m.rms_jerk_deg_s3 = std::sqrt(jerk_mean);
  mean_max(roll_abs, m.mean_roll_deg, m.max_roll_deg);
  mean_max(travel, m.mean_travel_angle_deg, m.max_travel_angle_deg);

  // Flips: maximal runs of window starts i at which the orientation turns by more than 90 degrees
  // within one frame time, or the up vector by more than 90 degrees within kFlipWindow seconds
  // (windows are clipped at the last sample, so one event near the end is one run).
  const std::size_t kf = static_cast<std::size_t>(std::max(settings.samples_per_frame, 1));
  const std::size_t ku = std::max(kf, static_cast<std::size_t>(std::lround(kFlipWindow / h)));
  bool in_flip = false;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Pose& p = samples[i].pose;
    const Pose& pf = samples[std::min(i + kf, n - 1)].pose;
    const Pose& pu = samples[std::min(i + ku, n - 1)].pose;
    const bool flip = glm::length(rotation_vector(p.orientation, pf.orientation)) > 0.5 * std::numbers::pi ||
                      glm::dot(p.up(), pu.up()) < 0.0;
    if (flip && !in_flip) ++m.flips;
    in_flip = flip;
  }

  for (const FramingSample& s : samples) {
    if (!s.target) continue;
    const double off = target_offset_px(s.pose, *s.target, settings.image_height);
    m.max_target_offset_px = std::max(m.max_target_offset_px.value_or(0.0), off);
  }
  m.subjects = subject_metrics(samples, settings);
  return a;
}

}  // namespace animation
