// animation/frames.h: moving frames along a Curve — Frenet normals and rotation-minimising frames.
//
//   animation::FrenetFrames frenet(curve);
//   glm::dvec3 n = frenet.normal(u);      // unit, perpendicular to the tangent
//   animation::RotationMinimizingFrames rmf(curve, world_up);
//   glm::dvec3 r = rmf.up(u);             // unit, perpendicular to the tangent, no twist
//
// Both keep a copy of the curve, precompute a table of samples (kSamplesPerSegment per segment,
// uniform in u) and are immutable and thread-safe afterwards; neither returns NaN.
#pragma once

#include "animation/curve.h"

#include <vector>

namespace animation {

// The Frenet normal N = B x T (towards the centre of curvature), B = C' x C'' / |C' x C''|.
// Where it is undefined — the curvature k satisfies k L <= 1e-7 (L the path length), e.g. on
// straight parts — and across sample intervals where N flips sign (an inflection), frame
// interpolation applies: between the defined frames at both ends A and B of the region,
// N(u) is N(A) rotated about the tangent by w phi, w = (u - A) / (B - A), cos phi = N(A).N(B)
// (both projected perpendicular to the current tangent). So the frame is continuous, also
// through an inflection, where it turns by 180 degrees within one sample interval. A region
// touching an end of the path uses the one defined frame; a path without any curvature uses the
// component of `fallback_up` perpendicular to the tangent.
class FrenetFrames {
 public:
  static constexpr int kSamplesPerSegment = 64;
  explicit FrenetFrames(Curve curve, const glm::dvec3& fallback_up = {0.0, 1.0, 0.0});
  glm::dvec3 normal(double u) const;

 private:
  struct Region {
    double a = 0.0, b = 0.0;
    bool has_a = false, has_b = false;
    glm::dvec3 na{0.0}, nb{0.0};
    double phi = 0.0;  // signed rotation from na to nb about the tangent, fixed once per region
  };
  bool exact_normal(double u, glm::dvec3& n) const;

  Curve curve_;
  glm::dvec3 fallback_up_;
  double threshold_ = 0.0;   // minimum |C' x C''| / |C'|^3 for a defined frame
  double du_ = 1.0;
  std::vector<int> interval_region_;  // per sample interval: index into regions_, or -1
  std::vector<Region> regions_;
  bool any_defined_ = false;
};

// Rotation-minimising frames by the double reflection method (Wang, Juettler, Zheng, Liu 2008):
// the reference vector starts as the component of `start_up` perpendicular to the first tangent
// (another axis if they are parallel) and is carried along the samples by two reflections per
// step; between samples one more step from the previous sample gives a continuous result.
// On closed paths the frame need not return to its start (holonomy); no correction is applied.
class RotationMinimizingFrames {
 public:
  static constexpr int kSamplesPerSegment = 64;
  explicit RotationMinimizingFrames(Curve curve, const glm::dvec3& start_up = {0.0, 1.0, 0.0});
  glm::dvec3 up(double u) const;

 private:
  Curve curve_;
  double du_ = 1.0;
  std::vector<glm::dvec3> x_, t_, r_;
};

// Unit vector: v minus its component along unit t, normalised; if that vanishes, the component
// of `fallback` perpendicular to t, then of the world axis least aligned with t.
glm::dvec3 perpendicular_to(const glm::dvec3& t, const glm::dvec3& v, const glm::dvec3& fallback);

}  // namespace animation
