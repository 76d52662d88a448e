// renderer/shading.h (internal to renderer/): what the integrators share about a hit point,
// sampling helpers, and the glTF-style metallic-roughness BSDF.
//
// BSDF (used by `path`), glTF's layering of its PBR extensions:
//   f = coat + (1 - clearcoat F_c(n_c.wo)) [sheen + (1 - max(sheen) E_s(n.wo)) base]
//   base = a_o opaque + a_g glass, a_g = (1 - metallic) transmission, a_o = 1 - a_g
//   opaque = (1 - m') (1 - F) base / pi + D G F / (4 |n.wo| |n.wi|), m' = metallic / a_o
// with GGX D (alpha = roughness^2, roughness >= 0.03), separable Smith G, Schlick F with
// F0 = mix(min(f0(ior) specular_color, 1) specular, base, m'), F90 = mix(specular, 1, m'),
// f0(ior) = ((ior - 1) / (ior + 1))^2 (0.04 at 1.5; specular 0 and metallic 0: pure Lambert).
// coat: GGX (alpha = clearcoat_roughness^2) on the coat normal, Schlick F_c with F0 = 0.04.
// sheen: Charlie D (alpha = sheen_roughness^2) with Ashikhmin's visibility, times sheen_color;
// E_s is its directional albedo (a table integrated once), so sheen never adds energy.
// glass (KHR_materials_transmission): a rough dielectric with the exact Fresnel factor F_x of
// the ior (total internal reflection included; KHR_materials_specular does not change it):
//   volumetric (thickness > 0): GGX reflection F_x + GGX refraction (1 - F_x) x base colour
//   (Walter et al. 2007, in importance form: no eta^2 radiance scaling, which cancels for
//   paths that leave the volume); the path absorbs exp(-sigma d) inside (path_tracer.h).
//   thin-walled (thickness 0): GGX reflection F_x(n.wo) + a straight pass-through of weight
//   (1 - F_x(n.wo)) x base colour: roughness does not blur what is seen through it.
//   ior 1 volumetric: a pass-through of weight base colour (nothing bends or reflects).
// Sampling picks coat, sheen (cosine), opaque specular (GGX normals), diffuse (cosine) or
// glass by Fresnel-based probabilities; pdf() is the one-sample mixture of all non-delta lobes,
// so weights are exact. Pass-throughs are delta events (BsdfSample::pass), not in eval/pdf.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/portable_math.h"
#include "renderer/ray_scene.h"
#include "renderer/scene_desc.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <vector>

namespace renderer {

// Rec. 709 luminance of a linear colour (light selection, lobe probabilities).
inline float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

struct SurfacePoint {
  glm::vec3 p{0.0f};       // hit position (triangles: from the barycentrics of the world-space vertices)
  glm::vec3 ng{0.0f};      // unit geometric normal facing the incoming ray
  glm::vec3 ns{0.0f};      // unit shading normal, same side as ng
  glm::vec3 origin{0.0f};  // p offset along ng: start of rays leaving on the incoming side
  glm::vec3 albedo{0.0f};  // base colour with patterns and texture applied
  float metallic = 0.0f, roughness = 1.0f;  // factors x metallic-roughness texture
  glm::vec3 emission{0.0f};                 // emitted radiance (emissive factor x texture)
  float occlusion = 1.0f;                   // ambient occlusion map (1: none)
  const Material* material = nullptr;
  const Mesh* mesh = nullptr;
  std::uint32_t object = 0;  // object id: mesh index, or meshes.size() + instance index (image.h)
  // The PBR extensions' values at the hit (factors x textures; Material for the rest).
  glm::vec3 origin_back{0.0f};  // p offset against ng: start of rays leaving on the far side
  // Start of shadow rays: origin lifted onto the smooth surface of the vertex normals (Hanika
  // 2021); where it differs from origin, directions below the facet (but above the shading
  // normal's horizon) are traced too, so the terminator follows the smooth shading.
  glm::vec3 origin_shadow{0.0f};
  glm::vec3 nc{0.0f};           // unit coat normal (vertex normal or the coat's normal map), ng's side
  bool front = true;            // the ray met the front (counter-clockwise) side: it enters a volume
  float specular = 0.0f;        // Material::specular x specular texture alpha
  glm::vec3 specular_color{1.0f};
  float transmission = 0.0f, thickness = 0.0f;
  float clearcoat = 0.0f, clearcoat_roughness = 0.0f;
  glm::vec3 sheen_color{0.0f};
  float sheen_roughness = 0.0f;
};

// Ray origins: a hit point is offset along ng by the bound on its own rounding error (pbrt-v4's
// error analysis, scaled by kOriginSafety for Embree's intersection arithmetic), then rounded
// one ulp further away, as Waechter and Binder (Ray Tracing Gems, ch. 6) do. The offset scales
// with the magnitude of the hit's coordinates (and the triangle's vertices and instance
// transform), so a 0.35 mm sphere at the origin and a 50 m model 10 km away are both free of
// self-intersection without a fixed epsilon that would leak through thin walls.
inline constexpr float kOriginSafety = 4.0f;
// p + d n rounded away from p, with d = kOriginSafety |n| . error (error: per-axis bound, >= 0).
glm::vec3 offset_origin(const glm::vec3& p, const glm::vec3& n, const glm::vec3& error);
// Motion blur (SceneDesc::motion_steps): the step interval k and weight w of ray time `time`
// in [0, 1] among `steps` time steps; the state is (1 - w) step[k] + w step[k + 1], as Embree
// interpolates. The instance transform, a mesh vertex's position and normal at that time
// (the frame-time values where there are no steps).
struct StepLerp {
  std::size_t k = 0;
  float w = 0.0f;
};
StepLerp step_lerp(std::size_t steps, float time);
glm::mat4 instance_transform(const Instance& inst, float time);
glm::vec3 mesh_position(const Mesh& m, std::uint32_t index, float time);
glm::vec3 mesh_normal(const Mesh& m, std::uint32_t index, float time);

// Error bound per axis of b0 v0 + b1 v1 + b2 v2 computed in float (pbrt-v4's gamma(7) sum).
glm::vec3 barycentric_error(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2, float b0, float b1, float b2);
// Sets sp.origin, origin_back (and origin_shadow = origin) from sp.p, sp.ng and p's error bound.
void set_origins(SurfacePoint& sp, const glm::vec3& error);

// Shading normals (interpolated vertex normals, normal maps) are bent towards the geometric
// normal, per hit, just enough that the mirror direction of the view stays above the surface
// (Cycles' ensure_valid_reflection): no black where a tilted normal would reflect into the
// surface. The bend depends on the view, so the BSDF is not exactly reciprocal there (as in
// Cycles). `ng` and `n` are unit and on wo's side; wo points away from the surface.
glm::vec3 ensure_valid_reflection(const glm::vec3& ng, const glm::vec3& wo, const glm::vec3& n);

// Sets sp's material and its factors (base colour, metallic, roughness, emission, layers) as
// the material gives them, before textures multiply them.
void take_factors(SurfacePoint& sp, const Material& m);

// The glass part a_g of a hit's BSDF (0: opaque), and whether it is thin-walled.
inline float glass_weight(const SurfacePoint& sp) { return (1.0f - sp.metallic) * sp.transmission; }
inline bool thin_walled(const SurfacePoint& sp) { return !(sp.thickness > 0.0f) || sp.material->ior == 1.0f; }
// What a shadow ray keeps after passing straight through a thin-walled transmissive hit along
// `dir` (the weight of the BSDF's pass-through lobe); 0 for opaque or volumetric surfaces.
glm::vec3 pass_through_weight(const SurfacePoint& sp, const glm::vec3& dir);
// Exact Fresnel reflectance of a dielectric interface for |cos_i| on the incident side and
// eta = n_transmitted / n_incident (1 beyond the critical angle).
float dielectric_fresnel(float cos_i, float eta);
// The volume absorption coefficient (1/m) of a material (0: clear).
glm::vec3 absorption(const Material& m);

// Transmittance of shadow rays: for scenes with thin-walled transmissive materials, rays pass
// through them (weighted by pass_through_weight) until they meet an opaque surface (0) or
// their end. `value[i]` is multiplied by ray i's transmittance. Without such materials this
// is RayScene::occluded (value 0 where occluded). Pure function of the rays: deterministic.
void shadow_transmittance(const RayScene& scene, std::span<Ray> rays, std::span<glm::vec3> value, bool coherent, RayClass c,
                          FrameStats& count);

// scene.intersect / scene.occluded, with the rays and the time inside Embree added to
// stats' class c (and to its ray counters: camera_rays for camera and bounce rays).
void trace(const RayScene& scene, std::span<RayHit> rays, bool coherent, RayClass c, FrameStats& stats);
void trace(const RayScene& scene, std::span<Ray> rays, bool coherent, RayClass c, FrameStats& stats);
bool has_thin_glass(const SceneDesc& desc);

// Shading data of a hit of `r` (which must have hit). The texture filter width at the hit is
// pixel_size + pixel_angle x (distance_before + r's hit distance), metres: pixel_angle in
// radians per pixel (Camera::pixel_angle), pixel_size the orthographic pixel width
// (Camera::pixel_size, 0 for pinhole), distance_before what the path travelled before `r`.
SurfacePoint surface_at(const SceneDesc& desc, const RayHit& r, float pixel_angle, float distance_before, float pixel_size = 0.0f);

// The radiance a triangle hit emits back along r (emission factor x emissive texture at the
// finest level x alpha coverage; 0 from the back of a single-sided material or for points and
// lines). r needs only its direction and hit (geometry, instance, primitive, barycentrics).
glm::vec3 emitted_radiance(const SceneDesc& desc, const RayHit& r);

// The camera ray of sample `si` of pixel (px, py) through image point (x, y): with
// settings.camera_at, from the camera at the sample's shutter time (kDimTime), which becomes
// the ray's time; from the lens point of the sampler's kDimLens pair when the camera has a
// lens (camera.h). tfar infinite.
Ray camera_ray(const Camera& camera, const RenderSettings& settings, std::uint32_t px, std::uint32_t py, std::uint32_t si, float x, float y);

// Orthonormal basis around unit n (Duff et al. 2017); directions about n.
inline void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

// The basis around one unit axis, built once for many directions about it (a hit's sky rays,
// the frame's sun samples). Each direction equals the free function's of the same arguments,
// bit for bit.
class DirectionFrame {
 public:
  DirectionFrame() = default;
  explicit DirectionFrame(const glm::vec3& axis) : n_(axis) { basis(axis, t_, b_); }
  // Cosine-weighted about the axis, for u1, u2 in [0, 1).
  glm::vec3 cosine(float u1, float u2) const {
    return around(std::sqrt(u1), std::sqrt(std::max(0.0f, 1.0f - u1)), u2);
  }
  // cosine(u1[i], u2[i]) into out[i] for i < 4, bit for bit, in SSE2's four lanes at once.
  void cosine4(const float* u1, const float* u2, glm::vec3* out) const;
  // Uniform in the cone of half-angle acos(cos_max) about the axis.
  glm::vec3 cone(float cos_max, float u1, float u2) const {
    const float c = 1.0f - u1 * (1.0f - cos_max);
    return around(std::sqrt(std::max(0.0f, 1.0f - c * c)), c, u2);
  }

 private:
  // The unit direction at sine r and cosine z from the axis, azimuth u2 turns.
  glm::vec3 around(float r, float z, float u2) const {
    float sin_phi, cos_phi;
    sincos_turns(u2, sin_phi, cos_phi);
    return glm::normalize(r * cos_phi * t_ + r * sin_phi * b_ + z * n_);
  }
  glm::vec3 n_{0.0f, 0.0f, 1.0f}, t_{1.0f, 0.0f, 0.0f}, b_{0.0f, 1.0f, 0.0f};
};
inline glm::vec3 cosine_direction(const glm::vec3& n, float u1, float u2) { return DirectionFrame(n).cosine(u1, u2); }
inline glm::vec3 cone_direction(const glm::vec3& axis, float cos_max, float u1, float u2) {
  return DirectionFrame(axis).cone(cos_max, u1, u2);
}

// What both integrators derive once per frame from the scene and the camera.
struct FrameConstants {
  glm::vec3 sun_dir{0.0f};   // unit, from the scene towards the sun
  float sun_cos_max = 1.0f;  // cos of the sun's angular radius (at least 1e-5 rad)
  bool sun_on = false;       // the sun has any irradiance
  DirectionFrame sun_frame;  // about sun_dir, for sampling the sun's disc
  glm::vec3 forward{0.0f};   // the camera's unit view axis (depth AOV)
  float pixel_angle = 0.0f;  // Camera::pixel_angle
  float pixel_size = 0.0f;   // Camera::pixel_size
};
FrameConstants frame_constants(const SceneDesc& desc, const Camera& camera);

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
      const auto t0 = std::chrono::steady_clock::now();
      fn((t % tiles_x) * tile, (t / tiles_x) * tile, s, count);
      count.tile_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  });
}

// An image of the camera's size with the requested AOV planes allocated (depth at +inf).
Image make_image(int width, int height, const AovSet& aovs);
// Sums per-thread ray counts into *stats (when given).
void combine_stats(tbb::combinable<FrameStats>& counts, FrameStats* stats);

struct BsdfSample {
  glm::vec3 wi{0.0f};
  glm::vec3 weight{0.0f};  // f cos / pdf (pass: the pass-through weight / its probability)
  float pdf = 0.0f;        // solid angle; 0: no sample (pass: the lobe's probability)
  bool transmitted = false;  // wi leaves on the far side (refraction or pass-through)
  bool pass = false;         // a delta pass-through: wi = -wo, no scattering
};

class Bsdf {
 public:
  Bsdf(const SurfacePoint& sp, const glm::vec3& wo);
  // f(wo, wi) |n.wi| for every non-delta lobe (refraction: wi on the far side), and with pdf
  // given the solid-angle pdf of sample() in *pdf, from the same pass over the lobes.
  glm::vec3 eval(const glm::vec3& wi, float* pdf = nullptr) const;
  float pdf(const glm::vec3& wi) const;
  BsdfSample sample(float u_lobe, float u1, float u2) const;

 private:
  glm::vec3 fresnel(float cos_theta) const;
  glm::vec3 eval_opaque(const glm::vec3& wi, float* pdf = nullptr) const;  // pdf: pdf_opaque(wi)
  float pdf_opaque(const glm::vec3& wi) const;
  glm::vec3 eval_glass(const glm::vec3& wi, float* pdf) const;
  BsdfSample sample_opaque(float u_lobe, float u1, float u2) const;
  BsdfSample sample_glass(float u_lobe, float u1, float u2) const;
  glm::vec3 eval_layers(const glm::vec3& wi, float* pdf) const;  // coat + sheen (pdf: their share)
  glm::vec3 n_, wo_, base_, f0_, f90_;
  float metallic_ = 0.0f, alpha_ = 1.0f, p_spec_ = 0.0f;
  float cos_o_ = 0.0f, g1_o_ = 0.0f;  // n . wo and the GGX masking of wo (eval_opaque's, kept)
  // Layers and glass (zero for plain materials: then only the opaque part above is used).
  glm::vec3 nc_{0.0f}, ng_{0.0f}, sheen_{0.0f};
  float coat_ = 0.0f, coat_alpha_ = 0.0f, sheen_alpha_ = 0.0f, under_ = 1.0f;  // under_: what coat and sheen leave
  float a_glass_ = 0.0f, eta_ = 1.5f, f_thin_ = 0.0f;
  bool thin_ = true;
  float p_coat_ = 0.0f, p_sheen_ = 0.0f, p_glass_ = 0.0f;  // lobe probabilities (the rest: opaque)
};

}  // namespace renderer
