// portable/math.h: elementary functions whose results are the same bits on every x86-64 CPU.
//
//   const double s = portable::sin(angle);        // instead of std::sin
//   const float level = portable::log2(density);  // float overloads for float arguments
//
// glibc picks FMA, AVX2 or AVX-512 variants of sin, cos, tan, asin, acos, atan, atan2, exp,
// log, log2 and pow (double and float) at run time, and their last bits differ between them, so
// a frame's pixels could depend on the CPU that rendered it. These wrap SLEEF's deterministic
// scalar functions (the `cinz` family: plain C, no fused multiply-adds, no CPU dispatch; at
// most 1.0 ulp from the exact result), which give the same bits wherever they run. Everything
// that decides pixels (camera paths and poses, scene building, shading) calls these instead of
// <cmath>'s; a test keeps <cmath>'s dispatched functions out of those sources. sqrt, floor,
// fabs and the like are exact in IEEE arithmetic and stay <cmath>'s.
#pragma once

#include <glm/vec3.hpp>
#include <sleef.h>

namespace portable {

inline double sin(double x) { return Sleef_cinz_sind1_u10purec(x); }
inline double cos(double x) { return Sleef_cinz_cosd1_u10purec(x); }
inline double tan(double x) { return Sleef_cinz_tand1_u10purec(x); }
inline double asin(double x) { return Sleef_cinz_asind1_u10purec(x); }
inline double acos(double x) { return Sleef_cinz_acosd1_u10purec(x); }
inline double atan(double x) { return Sleef_cinz_atand1_u10purec(x); }
inline double atan2(double y, double x) { return Sleef_cinz_atan2d1_u10purec(y, x); }
inline double exp(double x) { return Sleef_cinz_expd1_u10purec(x); }
inline double log(double x) { return Sleef_cinz_logd1_u10purec(x); }
inline double log2(double x) { return Sleef_cinz_log2d1_u10purec(x); }
inline double pow(double x, double y) { return Sleef_cinz_powd1_u10purec(x, y); }

inline float sin(float x) { return Sleef_cinz_sinf1_u10purec(x); }
inline float cos(float x) { return Sleef_cinz_cosf1_u10purec(x); }
inline float tan(float x) { return Sleef_cinz_tanf1_u10purec(x); }
inline float asin(float x) { return Sleef_cinz_asinf1_u10purec(x); }
inline float acos(float x) { return Sleef_cinz_acosf1_u10purec(x); }
inline float atan(float x) { return Sleef_cinz_atanf1_u10purec(x); }
inline float atan2(float y, float x) { return Sleef_cinz_atan2f1_u10purec(y, x); }
inline float exp(float x) { return Sleef_cinz_expf1_u10purec(x); }
inline float log(float x) { return Sleef_cinz_logf1_u10purec(x); }
inline float log2(float x) { return Sleef_cinz_log2f1_u10purec(x); }
inline float pow(float x, float y) { return Sleef_cinz_powf1_u10purec(x, y); }

// Component-wise, as glm::exp and glm::log (which call <cmath>'s).
inline glm::vec3 exp(const glm::vec3& v) { return {exp(v.x), exp(v.y), exp(v.z)}; }
inline glm::vec3 log(const glm::vec3& v) { return {log(v.x), log(v.y), log(v.z)}; }

}  // namespace portable
