// renderer/emitters.h (internal to renderer/): emissive triangles as lights for next-event
// estimation (`direct` and `path`).
//
//   const Emitters lights(desc);                       // per frame: positions may have moved
//   EmitterSample e = lights.sample(p, time, u_select, u1, u2);  // a point on an emitter, seen from p
//   float pdf = lights.pdf(hit, dir, distance);       // the same density for a BSDF-sampled hit
//
// Every triangle of a triangle mesh (a drawn mesh, or an instance's prototype) whose
// material's emissive factor is non-zero is a light. A triangle is chosen with probability
// proportional to its power estimate, luminance(emissive factor) x the mean of the emissive
// texture (its 1x1 MIP level; 1 without one) x its world-space area, by binary search of a
// cumulative table; then a uniform point on it (Turk's square-root mapping). The density per
// unit area is therefore a constant of the material, so pdf() needs no per-triangle table.
// The radiance at the sampled point is exact (factor x filtered texture at the point, times
// coverage: 0 where alpha MASK cuts, alpha for BLEND); emission leaves both sides of
// double-sided materials and only the front of single-sided ones (whose backs no ray hits).
// Points and lines are not sampled: they light the scene through BSDF sampling alone.
#pragma once

#include "renderer/ray_scene.h"
#include "renderer/scene_desc.h"
#include "renderer/shading.h"

#include <cstdint>
#include <vector>

namespace renderer {

struct EmitterSample {
  glm::vec3 wi{0.0f};        // unit, from the shading point towards the sampled point
  float tfar = 0.0f;         // shadow-ray length: up to just before the emitter's surface
  glm::vec3 radiance{0.0f};  // emitted towards the shading point
  float pdf = 0.0f;          // solid-angle density of wi; 0: no sample
};

class Emitters {
 public:
  // Reads desc (which must outlive this object) once: one entry per emissive triangle.
  explicit Emitters(const SceneDesc& desc);
  bool empty() const { return tris_.empty(); }
  std::size_t size() const { return tris_.size(); }

  // A point on an emitter seen from `from` (a ray origin) at ray time `time` (motion blur:
  // the emitter where it is then), by u_select, u1, u2 in [0, 1). pdf is 0 (nothing to trace)
  // for a degenerate or edge-on sample.
  EmitterSample sample(const glm::vec3& from, float time, float u_select, float u1, float u2) const;
  // The solid-angle density with which sample() would have chosen the point `hit` (a surface
  // hit along unit `dir` at `distance` from the ray's last scattering vertex); 0 for
  // surfaces that are not in the set.
  float pdf(const SurfacePoint& hit, const glm::vec3& dir, float distance) const;

 private:
  struct Tri {
    std::uint32_t mesh = 0, prim = 0;
    std::uint32_t instance = kNoHit;  // index into desc.instances, or kNoHit for a drawn mesh
  };
  float weight_per_area(const Material& m) const;
  // A triangle's world-space vertices at ray time *time, or in the frame-time state (null).
  void vertices(const Tri& t, const float* time, glm::vec3 v[3]) const;
  const SceneDesc& desc_;
  std::vector<Tri> tris_;
  std::vector<double> cdf_;                // inclusive running power, cdf_.back() = total
  std::vector<float> density_;             // per material: sampling density per unit area
};

}  // namespace renderer
