// renderer/shading.h (internal to renderer/): what the integrators share about a hit point,
// sampling helpers, and the glTF-style metallic-roughness BSDF.
//
// BSDF (used by `path`): f = (1 - metallic) (1 - F) base / pi + D G F / (4 |n.wo| |n.wi|) with
// GGX D (alpha = roughness^2), separable Smith G, Schlick F with F0 = mix(0.04 specular, base,
// metallic) and F90 = mix(specular, 1, metallic) (specular 0 and metallic 0: pure Lambert).
// Sampling picks the specular lobe (GGX normal sampling) with a Fresnel-based probability,
// else a cosine lobe; pdf() is the one-sample mixture of both, so weights are exact.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "renderer/scene_desc.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace renderer {

struct SurfacePoint {
  glm::vec3 p{0.0f};       // hit position
  glm::vec3 ng{0.0f};      // unit geometric normal facing the incoming ray
  glm::vec3 ns{0.0f};      // unit shading normal, same side as ng
  glm::vec3 origin{0.0f};  // p offset along ng: start of rays leaving on the incoming side
  glm::vec3 albedo{0.0f};  // base colour with patterns and texture applied
  float metallic = 0.0f, roughness = 1.0f;  // factors x metallic-roughness texture
  glm::vec3 emission{0.0f};                 // emitted radiance (emissive factor x texture)
  float occlusion = 1.0f;                   // ambient occlusion map (1: none)
  const Material* material = nullptr;
  const Mesh* mesh = nullptr;
  std::uint32_t object = 0;  // object id (see SceneDesc::triangle_count's note)
};

// Shading data of a hit of `r` (which must have hit). The texture filter width at the hit is
// pixel_size + pixel_angle x (distance_before + r's hit distance), metres: pixel_angle in
// radians per pixel (Camera::pixel_angle), pixel_size the orthographic pixel width
// (Camera::pixel_size, 0 for pinhole), distance_before what the path travelled before `r`.
SurfacePoint surface_at(const SceneDesc& desc, const RayHit& r, float pixel_angle, float distance_before, float pixel_size = 0.0f);

// What both integrators derive once per frame from the scene and the camera.
struct FrameConstants {
  glm::vec3 sun_dir{0.0f};   // unit, from the scene towards the sun
  float sun_cos_max = 1.0f;  // cos of the sun's angular radius (at least 1e-5 rad)
  bool sun_on = false;       // the sun has any irradiance
  glm::vec3 forward{0.0f};   // the camera's unit view axis (depth AOV)
  float pixel_angle = 0.0f;  // Camera::pixel_angle
  float pixel_size = 0.0f;   // Camera::pixel_size
};
FrameConstants frame_constants(const SceneDesc& desc, const Camera& camera);

// Orthonormal basis around unit n; directions about n.
void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b);
glm::vec3 cosine_direction(const glm::vec3& n, float u1, float u2);
glm::vec3 cone_direction(const glm::vec3& axis, float cos_max, float u1, float u2);

// Direction, shadow-ray length and irradiance (at normal incidence) of a punctual light seen
// from `origin`; false when it cannot light the point (zero distance or no energy).
bool light_incidence(const Light& light, const glm::vec3& origin, glm::vec3& wi, float& tfar, glm::vec3& irradiance);

// Per-tile accumulators shared by the integrators: the tile's pixels in tracing order (4x4
// quads), beauty and AOV sums; write() turns them into pixels of the image.
struct TileFilm {
  std::vector<glm::ivec2> pixels;
  std::vector<glm::vec3> sum, normal, albedo;
  std::vector<float> coverage, depth, object_id, material_id;

  void begin(int x0, int y0, int tile, int width, int height);
  // A camera sample of pixel k hit a surface at view-axis depth z: coverage, AOVs.
  void primary_hit(std::size_t k, float z, std::uint32_t geom_id, std::uint32_t material, const glm::vec3& ns,
                   const glm::vec3& albedo_value);
  void write(Image& image, int spp, const AovSet& aovs) const;
};

// Runs fn(x0, y0, scratch, counts) for every tile x tile block of a width x height image, tiles
// in parallel with TBB; scratch and counts are the calling thread's own.
template <typename Scratch, typename Fn>
void for_each_tile(int width, int height, int tile, tbb::enumerable_thread_specific<Scratch>& scratch,
                   tbb::combinable<FrameStats>& counts, Fn&& fn) {
  const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& range) {
    Scratch& s = scratch.local();
    FrameStats& count = counts.local();
    for (int t = range.begin(); t != range.end(); ++t) {
      fn((t % tiles_x) * tile, (t / tiles_x) * tile, s, count);
    }
  });
}

// An image of the camera's size with the requested AOV planes allocated (depth at +inf).
Image make_image(int width, int height, const AovSet& aovs);
// Sums per-thread ray counts into *stats (when given).
void combine_stats(tbb::combinable<FrameStats>& counts, FrameStats* stats);

struct BsdfSample {
  glm::vec3 wi{0.0f};
  glm::vec3 weight{0.0f};  // f cos / pdf
  float pdf = 0.0f;        // solid angle; 0: no sample
};

class Bsdf {
 public:
  Bsdf(const SurfacePoint& sp, const glm::vec3& wo);
  glm::vec3 eval(const glm::vec3& wi) const;  // f(wo, wi) |n.wi|, 0 below the surface
  float pdf(const glm::vec3& wi) const;
  BsdfSample sample(float u_lobe, float u1, float u2) const;

 private:
  glm::vec3 fresnel(float cos_theta) const;
  glm::vec3 n_, wo_, base_, f0_, f90_;
  float metallic_ = 0.0f, alpha_ = 1.0f, p_spec_ = 0.0f;
};

}  // namespace renderer
