#include "animation/toric_path.h"

#include "animation/rotation.h"
#include "animation/timing.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace animation {
namespace {

constexpr double kPi = std::numbers::pi;

ScalarTrack angle_track(const std::vector<glm::dvec4>& keys, int k) {
  std::vector<glm::dvec2> v;
  for (const glm::dvec4& key : keys) v.push_back({key.x, key[k]});
  return v.empty() ? ScalarTrack(0.0) : ScalarTrack(v);
}

void validate_key(const ToricSpec& s, std::size_t i, SpecProblems& p) {
  const glm::dvec4& k = s.keys[i];
  const std::string at = "/keys/" + std::to_string(i);
  // With alpha from the screen a key is [t, theta, phi]: theta and phi one place earlier.
  const std::string theta_at = at + (s.alpha_from_screen ? "/1" : "/2"), phi_at = at + (s.alpha_from_screen ? "/2" : "/3");
  if (!(std::isfinite(k.x) && k.x >= 0.0)) p.push_back({at + "/0", "expected a finite time >= 0 seconds"});
  else if (i > 0 && !(k.x - s.keys[i - 1].x >= kMinKeyGap)) p.push_back({at + "/0", key_gap_problem(k.x - s.keys[i - 1].x)});
  const double alpha = s.alpha_from_screen ? 0.0 : k.y;
  if (!s.alpha_from_screen && !(alpha >= kMinToricAlpha && alpha <= kPi - kMinToricAlpha)) {
    p.push_back({at + "/1", "expected alpha in [0.01, 179.99] degrees"});
  }
  const double theta_max = 2.0 * (kPi - std::clamp(alpha, 0.0, kPi));
  if (!(k.z > 0.0 && k.z < theta_max)) {
    p.push_back({theta_at, s.alpha_from_screen ? std::string("expected theta in (0, 360) degrees")
                                               : "expected theta in (0, 2 (180 - alpha)) = (0, " + std::to_string(theta_max * 180.0 / kPi) + ") degrees"});
  }
  // Bounded so that the Catmull-Rom slopes between keys 1e-6 s apart stay finite.
  if (!(std::abs(k.w) <= kMaxToricPhi)) p.push_back({phi_at, "expected phi within +-1e6 degrees"});
}

}  // namespace

SpecProblems ToricSpec::validate() const {
  SpecProblems p;
  if (keys.size() < 2) p.push_back({"/keys", "a toric path needs at least two keys [t, alpha, theta, phi]"});
  for (std::size_t i = 0; i < keys.size(); ++i) validate_key(*this, i, p);
  for (int i = 0; i < 2; ++i) {
    const std::string at = "/subjects/" + std::to_string(i);
    if (paths[i]) {
      for (SpecProblem q : paths[i]->validate()) p.push_back({at + "/path" + q.where, q.what});
      continue;
    }
    const glm::dvec3& x = points[i];
    if (!(std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)}) <= 1e12)) p.push_back({at + "/point", "expected coordinates within +-1e12 m"});
  }
  if (!paths[0] && !paths[1] && points[0] == points[1]) p.push_back({"/subjects/1", "the two subjects must be at different points"});
  if (alpha_from_screen && (screen_keys[0].empty() || screen_keys[1].empty())) {
    p.push_back({"/alpha", "alpha from the screen needs look mode compose with two subjects (their screen positions)"});
  }
  return p;
}

TimingSpec ToricSpec::subject_timing() const { return TimingSpec::eased(std::max(duration(), kMinKeyGap), Ease::kLinear); }

ToricMotion::ToricMotion(const ToricSpec& spec, const glm::dvec3& up, std::function<double(double)> alpha_at)
    : spec_(spec), up_(up), alpha_at_(std::move(alpha_at)), alpha_(angle_track(spec.keys, 1)), theta_(angle_track(spec.keys, 2)),
      phi_(angle_track(spec.keys, 3)) {
  for (int i = 0; i < 2; ++i) {
    if (spec_.paths[i]) paths_[i].emplace(*spec_.paths[i], spec_.subject_timing());
  }
}

glm::dvec3 ToricMotion::subject(int i, double t) const { return paths_[i] ? paths_[i]->position(t) : spec_.points[i]; }

std::vector<double> ToricMotion::sample_times() const {
  const double T = duration(), want = std::ceil(240.0 * T);
  const int n = !(want > 256.0) ? 256 : want >= 65536.0 ? 65536 : static_cast<int>(want);
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) times.push_back(i == n ? T : T * i / n);
  return times;
}

double ToricMotion::alpha(double t) const { return alpha_at_ ? alpha_at_(t) : spec_.alpha_from_screen ? 0.5 * kPi : alpha_.value(t); }

int ToricMotion::off_arc(double t) const {
  const double theta = theta_.value(t);
  if (!(theta > 0.0)) return -1;
  return theta < 2.0 * (kPi - coordinates(t).alpha) ? 0 : 1;
}

ToricCoordinates ToricMotion::coordinates(double t) const {
  ToricCoordinates c;
  const double alpha = this->alpha(t);
  c.alpha = std::isfinite(alpha) ? std::clamp(alpha, kMinToricAlpha, kPi - kMinToricAlpha) : 0.5 * kPi;
  const double theta = theta_.value(t), phi = phi_.value(t);
  c.theta = std::clamp(std::isfinite(theta) ? theta : 0.5 * kPi, 1e-9, 2.0 * (kPi - c.alpha) - 1e-9);
  c.phi = std::isfinite(phi) ? phi : 0.0;
  return c;
}

glm::dvec3 ToricMotion::position(double t) const {
  const glm::dvec3 a = subject(0, t), b = subject(1, t);
  if (a == b) return a;
  return toric_position(a, b, coordinates(t), up_);
}

glm::dvec3 ToricMotion::travel(double t) const {
  // Held before the first key and after the last: the travel at that key (one-sided).
  const double k0 = spec_.keys.empty() ? 0.0 : spec_.keys.front().x, end = duration();
  const double first = std::isfinite(k0) ? std::max(k0, 0.0) : 0.0;
  const double T = std::isfinite(end) ? std::max(end, first) : first, h = 1e-6 * std::max(T, 1.0);
  const double tc = std::clamp(t, first, T);
  const double t0 = std::max(tc - h, first), t1 = std::min(tc + h, T);
  const glm::dvec3 d = t1 > t0 ? (position(t1) - position(t0)) / (t1 - t0) : glm::dvec3(0.0);
  if (glm::length(d) > 0.0) return d;
  return 0.5 * (subject(0, tc) + subject(1, tc)) - position(tc);  // still: towards the subjects
}

}  // namespace animation
