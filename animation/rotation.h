// animation/rotation.h: rotation helpers on GLM quaternions (camera-to-world, w first).
//
//   glm::dquat q = animation::look_rotation(forward, up);  // camera looks down -z, +y up
//   glm::dvec3 f = q * glm::dvec3(0, 0, -1);                // == normalize(forward)
//
// glm::dquat(w, x, y, z) takes w first; glTF and many files store [x, y, z, w]: convert only
// through quat_from_xyzw / quat_to_xyzw. Nothing here returns NaN for finite input.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <array>

namespace animation {

// Camera-to-world rotation whose -z axis is `forward` and whose +y axis is the component of
// `up` orthogonal to forward. Both need not be unit length. Degenerate input: a zero forward
// becomes (0, 0, -1); an up parallel to forward (or zero) is replaced by the world axis least
// aligned with forward, so the result is always a unit quaternion.
glm::dquat look_rotation(const glm::dvec3& forward, const glm::dvec3& up);

// Unit quaternion from an orthonormal, right-handed basis given as matrix columns (stable branch
// on the largest diagonal element, via GLM). A zero quaternion never results.
glm::dquat quat_from_basis(const glm::dvec3& x_axis, const glm::dvec3& y_axis, const glm::dvec3& z_axis);

// [x, y, z, w] (glTF order) <-> glm::dquat. The result is normalised; a zero input gives identity.
glm::dquat quat_from_xyzw(const std::array<double, 4>& xyzw);
std::array<double, 4> quat_to_xyzw(const glm::dquat& q);

// Normalise, mapping zero (or non-finite) quaternions to identity.
glm::dquat safe_normalize(const glm::dquat& q);

}  // namespace animation
