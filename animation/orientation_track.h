// animation/orientation_track.h: camera orientation keyed over time (look.mode = keys).
//
//   animation::OrientationTrack track(times, quaternions, Interpolation::kSquad);
//   glm::dquat q = track.value(t);   // camera-to-world, unit
//
// Interpolation between keys i and i + 1 at w = (t - t_i) / (t_{i+1} - t_i):
//   kSlerp               slerp(q_i, q_{i+1}, w): constant angular speed per segment, C0 at keys
//   kSquad               Shoemake's squad with s_i = q_i exp(-(log(q_i^-1 q_{i+1}) + log(q_i^-1 q_{i-1})) / 4)
//   kSphericalCatmullRom the Catmull-Rom Bezier built with slerp: a_i = bisect(double(q_{i-1}, q_i),
//                        q_{i+1}), controls slerp(q_i, a_i, 1/3) and slerp(q_i, double(a_i, q_i), 1/3),
//                        evaluated by spherical de Casteljau (slerp in place of lerp); C1 in
//                        each segment's parameter (with uneven key times the angular speed
//                        jumps at a key by the ratio of the intervals, as squad's does)
//   kEuler               linear interpolation of the keys' Euler angles in `order` (for
//                        comparison: results depend on the representation, gimbal lock included)
// The quaternion keys first get the sign rule (every step the short arc). For squad, end keys use
// themselves as missing neighbours; spherical Catmull-Rom reflects the missing neighbour. Outside the key times the first / last key holds.
#pragma once

#include "animation/rotation.h"

#include <span>
#include <vector>

namespace animation {

enum class Interpolation { kSlerp, kSquad, kSphericalCatmullRom, kEuler };

class OrientationTrack {
 public:
  OrientationTrack() = default;
  // times strictly increasing (validated by scenes/), one unit quaternion per time (normalised
  // here; zero ones become identity). euler: for kEuler, the keys as angle triples in `order`
  // (converted from the quaternions when empty).
  OrientationTrack(std::vector<double> times, std::vector<glm::dquat> keys, Interpolation interpolation,
                   EulerOrder order = EulerOrder::kXYZ, std::vector<glm::dvec3> euler = {});

  bool empty() const { return q_.empty(); }
  glm::dquat value(double t) const;

 private:
  std::vector<double> t_;
  std::vector<glm::dquat> q_;
  std::vector<glm::dquat> c_out_, c_in_;  // kSphericalCatmullRom: controls; kSquad: s_i in c_out_
  std::vector<glm::dvec3> euler_;
  Interpolation interpolation_ = Interpolation::kSlerp;
  EulerOrder order_ = EulerOrder::kXYZ;
};

}  // namespace animation
