#include "animation/path_motion.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace animation {

Curve make_curve(const PathSpec& spec) {
  switch (spec.type) {
    case PathType::kLinear: return Curve::linear(spec.points, spec.closed);
    case PathType::kCatmullRom: return Curve::catmull_rom(spec.points, spec.alpha, spec.closed);
    case PathType::kKochanekBartels: return Curve::kochanek_bartels(spec.points, spec.tcb, spec.closed);
    case PathType::kBSpline:
      return spec.interpolate ? Curve::bspline_interpolating(spec.points, spec.closed)
                              : Curve::bspline_approximating(spec.points, spec.closed);
    case PathType::kBezier: return Curve::bezier(spec.points, spec.closed);
  }
  return Curve::linear(spec.points, spec.closed);
}

bool passes_through_points(const PathSpec& spec) { return !(spec.type == PathType::kBSpline && !spec.interpolate); }

std::size_t key_count(const PathSpec& spec) {
  const std::size_t n = spec.points.size();
  if (spec.type == PathType::kBezier) return spec.closed ? n / 3 + 1 : (n >= 1 ? (n - 1) / 3 + 1 : 0);
  return n + (spec.closed ? 1 : 0);
}

Timing PathMotion::make_timing(const TimingSpec& spec, const ArcLength& arc, std::vector<double>& key_distances) {
  key_distances.clear();
  for (double u : arc.curve().key_params()) {
    key_distances.push_back(std::max(arc.distance_at_param(u), key_distances.empty() ? 0.0 : key_distances.back()));
  }
  return Timing(spec, arc.length(), key_distances);
}

PathMotion::PathMotion(const PathSpec& path, const TimingSpec& timing)
    : arc_(make_curve(path), path.arc_length), timing_(make_timing(timing, arc_, key_s_)) {}

double PathMotion::param_at(double distance) const {
  // Exactly on a key (as key_times timing gives at key times): its parameter, exactly.
  const auto it = std::lower_bound(key_s_.begin(), key_s_.end(), distance);
  if (it != key_s_.end() && *it == distance) {
    return arc_.curve().key_params()[static_cast<std::size_t>(it - key_s_.begin())];
  }
  return arc_.param_at_distance(distance);
}

namespace {

std::string point_rule(const PathSpec& s) {
  const std::size_t n = s.points.size();
  switch (s.type) {
    case PathType::kBSpline:
      if (!s.interpolate) {
        if (s.closed ? n >= 3 : n >= 4) return "";
        return s.closed ? "at least 3 de Boor points" : "at least 4 de Boor points";
      }
      return n >= 2 ? "" : "at least 2 points";
    case PathType::kBezier:
      if (s.closed) return n >= 3 && n % 3 == 0 ? "" : "3k control points (k >= 1; the last segment returns to point 0)";
      return n >= 4 && n % 3 == 1 ? "" : "3k + 1 control points (k >= 1)";
    default: return n >= 2 ? "" : "at least 2 points";
  }
}

void validate_tcb(const PathSpec& s, SpecProblems& p) {
  if (s.type != PathType::kKochanekBartels || s.tcb.empty()) return;
  if (s.tcb.size() != s.points.size()) {
    p.push_back({"/tcb", "expected one [tension, continuity, bias] per point (" + std::to_string(s.points.size()) + "), got " +
                             std::to_string(s.tcb.size())});
    return;
  }
  for (std::size_t i = 0; i < s.tcb.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(s.tcb[i][k]) <= 1.0)) p.push_back({"/tcb/" + std::to_string(i) + "/" + std::to_string(k), "expected a value in [-1, 1]"});
    }
  }
}


}  // namespace

SpecProblems validate_companion_path(const PathSpec& path, const TimingSpec& timing, const PathSpec& camera_path) {
  SpecProblems p;
  if (timing.mode != TimingSpec::Mode::kKeyTimes) return p;
  if (!passes_through_points(path)) p.push_back({"", "with key_times this path must pass through its points"});
  if (key_count(path) != key_count(camera_path)) {
    p.push_back({"/points", "with key_times this path moves key by key with the camera: expected " + std::to_string(key_count(camera_path)) +
                                " keys like the camera path, got " + std::to_string(key_count(path))});
  }
  return p;
}

const char* path_type_name(PathType type) {
  switch (type) {
    case PathType::kLinear: return "linear";
    case PathType::kCatmullRom: return "catmull-rom";
    case PathType::kKochanekBartels: return "kochanek-bartels";
    case PathType::kBSpline: return "bspline";
    case PathType::kBezier: return "bezier";
  }
  return "catmull-rom";
}

SpecProblems PathSpec::validate() const {
  SpecProblems p;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Path lengths and arc-length maths must stay finite.
    const glm::dvec3& x = points[i];
    if (!(std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)}) <= 1e12)) {
      p.push_back({"/points/" + std::to_string(i), "expected coordinates within +-1e12 m"});
    }
  }
  if (const std::string need = point_rule(*this); !need.empty()) {
    p.push_back({"/points", std::string("a ") + (closed ? "closed " : "") + path_type_name(type) + " path needs " + need + ", got " +
                                std::to_string(points.size())});
  }
  if (type == PathType::kCatmullRom && !(alpha >= 0.0 && alpha <= 1.0)) {
    p.push_back({"/alpha", "expected a number in [0, 1] (0 uniform, 0.5 centripetal, 1 chordal)"});
  }
  validate_tcb(*this, p);
  for (SpecProblem q : arc_length.validate()) p.push_back({"/arc_length" + q.where, q.what});
  return p;
}

}  // namespace animation
