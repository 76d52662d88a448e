#include "renderer/direct_integrator.h"

#include "renderer/emitters.h"
#include "renderer/sampler.h"
#include "renderer/shading.h"
#include "renderer/sky.h"
#include "portable/constants.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace renderer {
namespace {

constexpr float kPi = constants::kPiF;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Sampler dimensions.
constexpr std::uint32_t kDimPixel = 0;  // 0, 1
constexpr std::uint32_t kDimSun = 2;    // 2, 3
constexpr std::uint32_t kDimSky = 4;    // 4, 5 (sample index: camera sample * sky_samples + j)
constexpr std::uint32_t kDimEmitter = 6;  // 6, 7: a point on the chosen emissive triangle; 8: the choice

// What the shading pass keeps per camera sample that hit something.
constexpr int kSeeThroughLayers = 8;  // camera-ray layers through transmissive surfaces

// What a camera ray sees straight through a transmissive hit (the approximation of `direct`
// and `preview`: no refraction and no reflection, the glass part tinted by the base colour
// and the Fresnel transmittance at the view angle), and the weight of its own surface.
glm::vec3 see_through(const SurfacePoint& sp, const glm::vec3& dir, float& surface) {
  const float a_g = glass_weight(sp);
  surface = 1.0f - a_g;
  if (!(a_g > 0.0f)) return glm::vec3(0.0f);
  const float f = sp.material->ior == 1.0f ? 0.0f : dielectric_fresnel(glm::dot(sp.ns, -dir), sp.front ? sp.material->ior : 1.0f / sp.material->ior);
  return a_g * (1.0f - f) * sp.albedo;
}

struct Shade {
  glm::vec3 weight{1.0f};  // what reaches the camera of this surface's light (< 1 behind glass)
  int pixel = 0;        // index within the tile
  std::uint32_t lights = 0;  // light rays traced for this sample (their contributions in light_value)
  float occlusion = 1.0f;  // ambient occlusion map: scales the sky light
  glm::vec3 albedo{0};
  float sun_cos = 0.0f;  // n . l for the sampled sun direction (0: below the horizon)
};

struct Scratch {
  TileFilm film;
  std::vector<RayHit> camera, behind;          // camera rays of this layer and the next
  std::vector<int> camera_pixel, behind_pixel;  // their pixels within the tile
  std::vector<glm::vec3> camera_weight, behind_weight;
  std::vector<glm::vec3> shadow_value, sky_value, light_transmit;  // shadow rays' transmittance
  std::vector<Shade> shade;
  std::vector<Ray> shadow;
  std::vector<Ray> sky;
  std::vector<Ray> light;             // shadow rays towards punctual lights
  std::vector<glm::vec3> light_value;  // what each light ray brings if unoccluded
  // Per pixel of the tile, the samplers of its jitter, sun and sky pairs: their seeds do not
  // depend on the sample, so they are hashed once per tile, not once per sample.
  std::vector<PairSampler> jitter, sun, sky_pairs;
};


// What the direct integrator's steps share for one frame.
struct DirectFrame {
  const SceneDesc& desc;
  const RenderSettings& settings;
  const FrameConstants& c;
  int sky_n;
  const Emitters* emitters;  // null: no emissive triangles to sample
  const SkyModel& sky;
  // The (frame, pair) halves of the sun's and the sky's seeds (sampler.h's pair_seed_prefix).
  std::uint32_t sun_prefix, sky_prefix;
};

// The sky rays of one shaded hit (sky_n, cosine-weighted about ns), from its pixel's sky sampler.
// All sky rays of a pixel walk one 2D sequence, so they are stratified together; their
// values and directions are made four at a time (PairSampler::four, DirectionFrame::cosine4:
// the same bits as one by one).
void queue_sky_rays(const DirectFrame& ctx, const SurfacePoint& sp, float time, const PairSampler& sky, std::uint32_t si, Scratch& s) {
  const DirectionFrame about_ns(sp.ns);
  const bool lifted = sp.origin_shadow != sp.origin;
  for (int j0 = 0; j0 < ctx.sky_n; j0 += 4) {
    const int n = std::min(4, ctx.sky_n - j0);
    std::uint32_t index[4];
    for (int i = 0; i < 4; ++i) index[i] = si * static_cast<std::uint32_t>(ctx.sky_n) + static_cast<std::uint32_t>(j0 + i);
    float u1[4], u2[4];
    sky.four(index, u1, u2);  // lanes past sky_n are drawn and left unused
    glm::vec3 dirs[4];
    about_ns.cosine4(u1, u2, dirs);
    for (int i = 0; i < n; ++i) {
      Ray r;
      r.origin = sp.origin_shadow;
      r.time = time;
      r.direction = dirs[i];
      // Directions below the geometric surface cannot see the sky.
      r.tfar = glm::dot(dirs[i], sp.ng) > 0.0f || lifted ? kInf : -kInf;
      s.sky.push_back(r);
    }
  }
}

// The sun, punctual-light, emitter and sky rays of one shaded hit (its Shade counts them).
void queue_light_rays(const DirectFrame& ctx, const SurfacePoint& sp, float time, std::uint32_t upx, std::uint32_t upy, std::uint32_t si,
                      Scratch& s, Shade& sh) {
  const auto k = static_cast<std::size_t>(sh.pixel);
  const RenderSettings& settings = ctx.settings;
  const glm::vec3 ng = sp.ng, ns = sp.ns, o = sp.origin_shadow;
  auto pair = [&](std::uint32_t index, std::uint32_t dim) { return sample_pair(settings.frame, upx, upy, index, dim); };
  auto ray_to = [&](const glm::vec3& dir, float tfar) {
    Ray r;
    r.origin = o;
    r.time = time;
    r.direction = dir;
    r.tfar = tfar;
    return r;
  };
  // Below the facet but above the smooth surface: traced from the lifted origin (shading.h).
  const bool lifted = sp.origin_shadow != sp.origin;
  const SamplePair sun = s.sun[k](si);
  const glm::vec3 l = ctx.c.sun_frame.cone(ctx.c.sun_cos_max, sun.u0, sun.u1);
  sh.sun_cos = ctx.c.sun_on ? std::max(glm::dot(ns, l), 0.0f) : 0.0f;
  if (glm::dot(ng, l) <= 0.0f && !lifted) sh.sun_cos = 0.0f;
  if (sh.sun_cos > 0.0f) s.shadow.push_back(ray_to(l, kInf));
  // Punctual lights and a point on an emissive triangle: light rays with what each brings.
  auto light_ray = [&](const glm::vec3& dir, float tfar, const glm::vec3& value) {
    s.light.push_back(ray_to(dir, tfar));
    s.light_value.push_back(value);
    ++sh.lights;
  };
  for (const Light& light : ctx.desc.lights) {
    glm::vec3 to_light, e;
    float tfar;
    if (!light_incidence(light, o, to_light, tfar, e)) continue;
    const float cos_l = glm::dot(ns, to_light);
    if (!(cos_l > 0.0f) || (glm::dot(ng, to_light) <= 0.0f && !lifted)) continue;
    light_ray(to_light, tfar, e * (cos_l / kPi));
  }
  if (ctx.emitters) {
    const SamplePair point = pair(si, kDimEmitter);
    const EmitterSample e = ctx.emitters->sample(o, time, pair(si, kDimEmitter + 2).u0, point.u0, point.u1);
    const float cos_l = glm::dot(ns, e.wi);
    if (e.pdf > 0.0f && cos_l > 0.0f && (glm::dot(ng, e.wi) > 0.0f || lifted) && e.radiance != glm::vec3(0.0f)) {
      light_ray(e.wi, e.tfar, e.radiance * (cos_l / (kPi * e.pdf)));
    }
  }
  queue_sky_rays(ctx, sp, time, s.sky_pairs[k], si, s);
}

// Shadow rays (coherent: all towards the sun), sky rays (incoherent) and light rays; thin glass
// lets them through, attenuated (shadow_transmittance).
void trace_light_rays(const RayScene& scene, Scratch& s, FrameStats& count) {
  s.shadow_value.assign(s.shadow.size(), glm::vec3(1.0f));
  s.sky_value.assign(s.sky.size(), glm::vec3(1.0f));
  s.light_transmit.assign(s.light.size(), glm::vec3(1.0f));
  shadow_transmittance(scene, s.shadow, s.shadow_value, /*coherent=*/true, kShadowRays, count);
  shadow_transmittance(scene, s.sky, s.sky_value, /*coherent=*/false, kSkyRays, count);
  shadow_transmittance(scene, s.light, s.light_transmit, /*coherent=*/true, kShadowRays, count);
}

// Each shaded hit's light into its pixel, in a fixed order.
void accumulate(const DirectFrame& ctx, const Scratch& s, TileFilm& film) {
  const SceneDesc& desc = ctx.desc;
  std::size_t shadow_i = 0, sky_i = 0, light_i = 0;
  for (const Shade& sh : s.shade) {
    glm::vec3 l(0.0f);
    if (sh.sun_cos > 0.0f) {
      const Ray& r = s.shadow[shadow_i];
      if (r.tfar >= 0.0f) l += s.shadow_value[shadow_i] * (desc.sun.irradiance * (sh.sun_cos / kPi));
      ++shadow_i;
    }
    glm::vec3 sky_sum(0.0f);
    for (int j = 0; j < ctx.sky_n; ++j, ++sky_i) {
      const Ray& r = s.sky[sky_i];
      if (r.tfar >= 0.0f) sky_sum += s.sky_value[sky_i] * ctx.sky.radiance(r.direction);
    }
    if (ctx.sky_n > 0) l += sh.occlusion * sky_sum / static_cast<float>(ctx.sky_n);
    for (std::uint32_t j = 0; j < sh.lights; ++j, ++light_i) {
      if (s.light[light_i].tfar >= 0.0f) l += s.light_transmit[light_i] * s.light_value[light_i];
    }
    film.sum[static_cast<std::size_t>(sh.pixel)] += sh.weight * (sh.albedo * l);
  }
}

// The samplers of each pixel's jitter, sun and sky pairs (Scratch), for the tile in s.film.
void pixel_samplers(const DirectFrame& ctx, Scratch& s) {
  s.jitter.clear();
  s.sun.clear();
  s.sky_pairs.clear();
  for (const glm::ivec2& px : s.film.pixels) {
    const auto x = static_cast<std::uint32_t>(px.x), y = static_cast<std::uint32_t>(px.y);
    s.jitter.emplace_back(pair_seed(ctx.settings.frame, x, y, kDimPixel / 2));
    s.sun.emplace_back(pixel_pair_seed(ctx.sun_prefix, x, y));
    s.sky_pairs.emplace_back(pixel_pair_seed(ctx.sky_prefix, x, y));
  }
}

// Sample si's camera rays of the tile's pixels (jittered in the pixel, through camera_ray), each
// pixel's own at full weight, and the sample's shading and light-ray lists emptied.
void start_sample(const Camera& camera, const RenderSettings& settings, std::uint32_t si, Scratch& s) {
  const TileFilm& film = s.film;
  const std::size_t n = film.pixels.size();
  s.camera.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto upx = static_cast<std::uint32_t>(film.pixels[k].x), upy = static_cast<std::uint32_t>(film.pixels[k].y);
    const auto [jx, jy] = s.jitter[k](si);
    s.camera[k] = RayHit{};
    s.camera[k].ray = camera_ray(camera, settings, upx, upy, si, static_cast<float>(film.pixels[k].x) + jx, static_cast<float>(film.pixels[k].y) + jy);
  }
  s.shade.clear();
  s.shadow.clear();
  s.sky.clear();
  s.light.clear();
  s.light_value.clear();
  s.camera_pixel.resize(n);
  for (std::size_t k = 0; k < n; ++k) s.camera_pixel[k] = static_cast<int>(k);
  s.camera_weight.assign(n, glm::vec3(1.0f));
}

// Shades one layer of camera-ray hits (layer 0: the camera rays themselves): misses take the
// background, hits their emission and the film's primary-hit AOVs (layer 0), then a headlight
// (preview) or queued light rays (direct); transmissive hits queue the ray behind them in
// s.behind for the next layer.
void shade_layer(const DirectFrame& ctx, int layer, std::uint32_t si, Scratch& s) {
  const SceneDesc& desc = ctx.desc;
  const RenderSettings& settings = ctx.settings;
  const glm::vec3 forward = ctx.c.forward;
  const float pixel_angle = ctx.c.pixel_angle, pixel_size = ctx.c.pixel_size;
  TileFilm& film = s.film;
  s.behind.clear();
  s.behind_pixel.clear();
  s.behind_weight.clear();
  for (std::size_t c = 0; c < s.camera.size(); ++c) {
    const int k = s.camera_pixel[c];
    const glm::vec3 w = s.camera_weight[c];
    const RayHit& r = s.camera[c];
    const glm::vec3 dir = r.ray.direction;
    if (r.hit.geom_id == kNoHit) {
      film.sum[static_cast<std::size_t>(k)] += w * ctx.sky.background(dir);
      continue;
    }
    const SurfacePoint sp = surface_at(desc, r, pixel_angle, 0.0f, pixel_size);
    const glm::vec3 ns = sp.ns;
    if (layer == 0) {
      film.primary_hit(static_cast<std::size_t>(k), r.ray.tfar * glm::dot(dir, forward), sp.object, sp.mesh->material, ns, sp.albedo);
    }
    float surface = 1.0f;
    const glm::vec3 through = see_through(sp, dir, surface);
    if (through != glm::vec3(0.0f) && layer + 1 < kSeeThroughLayers) {
      RayHit next{};
      next.ray.origin = sp.origin_back;
      next.ray.time = r.ray.time;
      next.ray.direction = dir;
      next.ray.tfar = kInf;
      s.behind.push_back(next);
      s.behind_pixel.push_back(k);
      s.behind_weight.push_back(w * through);
    }
    const auto upx = static_cast<std::uint32_t>(film.pixels[static_cast<std::size_t>(k)].x);
    const auto upy = static_cast<std::uint32_t>(film.pixels[static_cast<std::size_t>(k)].y);
    Shade sh;
    sh.weight = w * surface;
    sh.pixel = k;
    sh.albedo = sp.albedo;
    sh.occlusion = sp.occlusion;
    film.sum[static_cast<std::size_t>(k)] += w * sp.emission;
    if (settings.integrator == Integrator::kPreview) {
      // Headlight: no secondary rays; enough to check framing.
      film.sum[static_cast<std::size_t>(k)] += sh.weight * (sh.albedo * (0.15f + 0.85f * std::abs(glm::dot(ns, dir))));
      continue;
    }
    queue_light_rays(ctx, sp, r.ray.time, upx, upy, si, s, sh);
    s.shade.push_back(sh);
  }
}

}  // namespace

Image render_direct(const RayScene& scene, const Camera& camera, const RenderSettings& settings, FrameStats* stats) {
  const SceneDesc& desc = scene.desc();
  const int width = camera.width(), height = camera.height();
  const int spp = std::max(settings.spp, 1);
  const int sky_n = std::max(settings.sky_samples, 0);
  const FrameConstants fc = frame_constants(desc, camera);
  std::optional<Emitters> emitters;
  if (settings.sample_emitters && settings.integrator == Integrator::kDirect) emitters.emplace(desc);
  const SkyModel sky(desc.sky, desc.sun);
  const DirectFrame ctx{desc, settings, fc, sky_n, emitters && !emitters->empty() ? &*emitters : nullptr, sky,
                        pair_seed_prefix(settings.frame, kDimSun / 2), pair_seed_prefix(settings.frame, kDimSky / 2)};
  const AovSet& aovs = settings.aovs;
  Image image = make_image(width, height, aovs);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::combinable<FrameStats> counts;

  for_each_tile(width, height, settings.tile_size, scratch, counts, [&](int x0, int y0, Scratch& s, FrameStats& count) {
    TileFilm& film = s.film;
    film.begin(x0, y0, settings.tile_size, width, height);
    pixel_samplers(ctx, s);

    for (int sample = 0; sample < spp; ++sample) {
      const auto si = static_cast<std::uint32_t>(sample);
      // 1. Camera rays: one coherent batch for the tile.
      start_sample(camera, settings, si, s);
      trace(scene, s.camera, /*coherent=*/true, kCameraRays, count);

      // 2. Shade hits; build shadow and sky rays. Misses see the background. Transmissive
      // hits also send the camera ray on behind them (see_through), layer by layer.
      for (int layer = 0; !s.camera.empty(); ++layer) {
        if (layer > 0) trace(scene, s.camera, /*coherent=*/false, kCameraRays, count);
        shade_layer(ctx, layer, si, s);
        s.camera.swap(s.behind);
        s.camera_pixel.swap(s.behind_pixel);
        s.camera_weight.swap(s.behind_weight);
      }

      trace_light_rays(scene, s, count);
      accumulate(ctx, s, film);
    }

    film.write(image, spp, aovs);
  });

  combine_stats(counts, stats);
  return image;
}

}  // namespace renderer
