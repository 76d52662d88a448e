// portable/constants.h: the numeric constants every module shares, each with its meaning.
//
//   using constants::kPi;
//   const double fov = std::clamp(value, constants::kMinFovYRad, constants::kMaxFovYRad);
//
// Header only, no dependencies beyond <numbers>; animation/, renderer/ and scenes/ use the same
// values so that a constant changed here changes everywhere at once.
#pragma once

#include <numbers>

namespace constants {

inline constexpr double kPi = std::numbers::pi;
inline constexpr float kPiF = std::numbers::pi_v<float>;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;  // degrees -> radians

// Vertical field of view, radians. A camera without a field of view gets 50 degrees; every
// field of view is clamped to [kMinFovYRad, kMaxFovYRad] before use, so tan(fov / 2) stays
// finite and positive (3.14159 is just under pi).
inline constexpr double kDefaultFovYRad = 0.872664625997164788;  // 50 degrees
inline constexpr double kMinFovYRad = 1e-6;
inline constexpr double kMaxFovYRad = 3.14159;

// Relative tolerance of the geometry code: a length or difference below kRelativeEpsilon x the
// problem's own scale (a curve's extent, a lattice's diagonal, a distance) counts as zero.
// That is about 4500 ulps of a double: rounding noise in the sums involved stays below it, and
// any geometry that matters stays far above it.
inline constexpr double kRelativeEpsilon = 1e-12;

}  // namespace constants
