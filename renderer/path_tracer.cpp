#include "renderer/path_tracer.h"

#include "renderer/emitters.h"

#include "renderer/sampler.h"
#include "renderer/shading.h"
#include "renderer/sky.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace renderer {
namespace {

constexpr float kPi = constants::kPiF;
constexpr float kInf = std::numeric_limits<float>::infinity();
// Per bounce: sun 0-1, sky 2-3, lobe 4, direction 5-6, roulette 7, emitter point 8-9, emitter choice 10.
constexpr std::uint32_t kDimsPerBounce = 12;

constexpr int kMaxPasses = 32;  // straight pass-throughs (thin glass) a path may make besides its bounces

struct Path {
  glm::vec3 throughput{1.0f}, radiance{0.0f};
  glm::vec3 prev_normal{0.0f};
  float prev_pdf = 0.0f;  // solid-angle pdf of the BSDF sample that made the current ray
  float travelled = 0.0f;
  float from_vertex = 0.0f;  // distance from the last scattering vertex to the current ray's origin
  int pixel = 0;
  int depth = 0;           // scattering events so far (pass-throughs do not count)
  glm::vec3 sigma{0.0f};   // absorption (1/m) of the volume the ray travels in (0: none)
};

struct Pending {  // a next-event shadow ray's contribution, added when unoccluded
  int path = 0;
  glm::vec3 value{0.0f};
};

struct Scratch {
  TileFilm film;
  std::vector<Path> paths, next;
  std::vector<RayHit> rays;
  std::vector<Ray> shadow;
  std::vector<Pending> pending;
  std::vector<glm::vec3> values;  // pending values times their shadow rays' transmittance
  // Per-bounce lists kept across bounces and tiles (no allocation per bounce): what each path
  // gains from its shadow rays, the next bounce's rays and the paths that live on.
  std::vector<glm::vec3> add;
  std::vector<RayHit> next_rays, alive_rays;
  std::vector<Path> alive_paths;
};

// What next_event needs besides the hit: the frame's lights and this bounce's sample values
// (sun 0-1, sky 2-3, emitter point 4-5, emitter choice 6).
struct NextEventInputs {
  const SceneDesc& desc;
  const SkyModel& sky;
  const FrameConstants& fc;
  const Emitters* emitters;  // null (also when there are none): emissive meshes light only through BSDF sampling
  float time;                // the path's ray time (motion blur)
  std::array<float, 7> u;
};

float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

// Beer-Lambert transmittance exp(-sigma d) over d metres, per channel. A channel without
// absorption (sigma 0) transmits 1 at any distance, also d = inf (a ray leaving an open volume),
// where exp(-0 x inf) would be NaN.
glm::vec3 beer_lambert(const glm::vec3& sigma, float d) {
  const glm::vec3 t = portable::exp(-sigma * d);
  return {sigma.x != 0.0f ? t.x : 1.0f, sigma.y != 0.0f ? t.y : 1.0f, sigma.z != 0.0f ? t.z : 1.0f};
}

// Next-event estimation at a hit: shadow rays towards the sun (a sample of its disc), each
// punctual light, a point on an emissive triangle and a cosine sample of the sky, the last two
// MIS-weighted against BSDF sampling; queued in s with what each brings path `path` if
// unoccluded. Directions below the facet leave from the far side through refracting glass
// (absorbed by the volume they enter), else only from an origin lifted onto the smooth
// surface (shading.h).
void next_event(const NextEventInputs& in, const SurfacePoint& sp, const Bsdf& bsdf, const glm::vec3& throughput, int path, Scratch& s) {
  const bool refracts = glass_weight(sp) > 0.0f && !thin_walled(sp);
  const glm::vec3 sigma = refracts && sp.front ? absorption(*sp.material) : glm::vec3(0.0f);
  auto shadow_ray = [&](const glm::vec3& wi, float tfar, glm::vec3 value) {
    if (!(value.x + value.y + value.z > 0.0f)) return;
    Ray ray;
    ray.origin = sp.origin_shadow;
    ray.time = in.time;
    if (glm::dot(sp.ng, wi) <= 0.0f) {
      if (refracts) {
        ray.origin = sp.origin_back;
        if (sigma != glm::vec3(0.0f)) value *= beer_lambert(sigma, tfar);
      } else if (sp.origin_shadow == sp.origin) {
        return;
      }
    }
    ray.direction = wi;
    ray.tfar = tfar;
    s.shadow.push_back(ray);
    s.pending.push_back({path, value});
  };
  const auto& u = in.u;
  if (in.fc.sun_on) {
    const glm::vec3 wi = in.fc.sun_frame.cone(in.fc.sun_cos_max, u[0], u[1]);
    shadow_ray(wi, kInf, throughput * bsdf.eval(wi) * in.desc.sun.irradiance);
  }
  for (const Light& light : in.desc.lights) {
    glm::vec3 wi, e;
    float tfar;
    if (light_incidence(light, sp.origin_shadow, wi, tfar, e)) shadow_ray(wi, tfar, throughput * bsdf.eval(wi) * e);
  }
  if (in.emitters) {
    const EmitterSample e = in.emitters->sample(sp.origin_shadow, in.time, u[6], u[4], u[5]);
    if (e.pdf > 0.0f) {
      float pdf_bsdf = 0.0f;
      const glm::vec3 f = bsdf.eval(e.wi, &pdf_bsdf);
      const float w = power_heuristic(e.pdf, pdf_bsdf);
      shadow_ray(e.wi, e.tfar, throughput * f * e.radiance * (w / e.pdf));
    }
  }
  const glm::vec3 wi = cosine_direction(sp.ns, u[2], u[3]);
  const float pdf_light = std::max(glm::dot(sp.ns, wi), 0.0f) / kPi;
  if (pdf_light > 0.0f) {
    float pdf_bsdf = 0.0f;
    const glm::vec3 f = bsdf.eval(wi, &pdf_bsdf);
    const float w = power_heuristic(pdf_light, pdf_bsdf);
    shadow_ray(wi, kInf, throughput * f * in.sky.radiance(wi) * (w / pdf_light));
  }
}

// What a ray that left the scene along `dir` brings its path: a camera ray (maybe through thin
// glass, whose tint its throughput holds) sees the sky and the sun's disc; a BSDF-sampled ray the sky with its MIS weight (the
// sky was also sampled by next-event estimation).
glm::vec3 escaped(const SkyModel& sky, const Path& p, const glm::vec3& dir) {
  if (p.depth == 0) return p.throughput * sky.background(dir);  // tinted by thin glass passed
  const float pdf_light = std::max(glm::dot(p.prev_normal, dir), 0.0f) / kPi;
  return p.throughput * sky.radiance(dir) * power_heuristic(p.prev_pdf, pdf_light);
}

struct Depth {
  int bounce, max_bounces;
};

// Continues path q (a copy of the path that made hit r) by sampling the BSDF with u (lobe,
// direction 2, roulette): a scattering event, or a straight pass through thin glass (which
// keeps the MIS state of the last scattering vertex: it is no event). Russian roulette from
// the fourth scattering event. Returns false when the path ends; else q and nr are its next
// state and ray.
bool extend(const SurfacePoint& sp, const Bsdf& bsdf, const RayHit& r, Depth d, const std::array<float, 4>& u, Path& q, RayHit& nr) {
  const bool glass = glass_weight(sp) > 0.0f;
  if (!(q.depth < d.max_bounces || (glass && d.bounce < d.max_bounces + kMaxPasses))) return false;
  const BsdfSample bs = bsdf.sample(u[0], u[1], u[2]);
  const bool side_ok = bs.transmitted ? glm::dot(sp.ng, bs.wi) < 0.0f : glm::dot(sp.ng, bs.wi) > 0.0f;
  if (!(bs.pdf > 0.0f && side_ok && (bs.pass ? d.bounce < d.max_bounces + kMaxPasses : q.depth < d.max_bounces))) return false;
  q.throughput *= bs.weight;
  if (!bs.pass && q.depth >= 3) {
    const float survive = std::min(std::max({q.throughput.x, q.throughput.y, q.throughput.z}), 0.95f);
    if (!(u[3] < survive)) return false;
    q.throughput /= survive;
  }
  if (!bs.pass) {
    q.prev_pdf = bs.pdf;
    q.prev_normal = sp.ns;
    ++q.depth;
    if (bs.transmitted) q.sigma = sp.front ? absorption(*sp.material) : glm::vec3(0.0f);  // entering or leaving a volume
  }
  q.from_vertex = bs.pass ? q.from_vertex + r.ray.tfar : 0.0f;
  q.travelled += r.ray.tfar;
  nr = RayHit{};
  nr.ray.origin = bs.transmitted ? sp.origin_back : sp.origin;
  nr.ray.time = r.ray.time;
  nr.ray.direction = bs.wi;
  nr.ray.tfar = kInf;
  return true;
}

// Traces this bounce's shadow rays, adds what reaches each path (in a fixed order), sends
// finished paths to their pixels and keeps the living ones with their next rays.
void settle(const RayScene& scene, Scratch& s, TileFilm& film, FrameStats& count) {
  s.values.resize(s.pending.size());
  for (std::size_t j = 0; j < s.pending.size(); ++j) s.values[j] = s.pending[j].value;
  shadow_transmittance(scene, s.shadow, s.values, /*coherent=*/false, kShadowRays, count);
  std::vector<glm::vec3>& add = s.add;
  add.assign(s.paths.size(), glm::vec3(0.0f));
  for (std::size_t j = 0; j < s.pending.size(); ++j) {
    if (s.shadow[j].tfar >= 0.0f) add[static_cast<std::size_t>(s.pending[j].path)] += s.values[j];
  }
  // Map: path i of this bounce -> its continuation (if it hit something) in s.next.
  std::vector<Path>& alive_paths = s.alive_paths;
  std::vector<RayHit>& alive_rays = s.alive_rays;
  alive_paths.clear();
  alive_rays.clear();
  std::size_t ni = 0;
  for (std::size_t i = 0; i < s.paths.size(); ++i) {
    if (s.rays[i].hit.geom_id == kNoHit) continue;  // already added to the pixel
    Path& q = s.next[ni];
    q.radiance += add[i];
    if (q.pixel < 0) {
      film.sum[static_cast<std::size_t>(-1 - q.pixel)] += q.radiance;
    } else {
      alive_paths.push_back(q);
      alive_rays.push_back(s.next_rays[ni]);
    }
    ++ni;
  }
  s.paths.swap(alive_paths);
  s.rays.swap(alive_rays);
}

// What the path integrator's steps share for one frame.
struct PathFrame {
  const SceneDesc& desc;
  const SkyModel& sky;
  const Camera& camera;
  const RenderSettings& settings;
  const FrameConstants& fc;
  const Emitters* nee_emitters;  // null: no emissive triangles to sample
  int max_bounces;
};

// The sampler's pair at dimensions (dim, dim + 1) for path p's pixel and camera sample si (dim even).
SamplePair pair_of(const PathFrame& f, const TileFilm& film, const Path& p, std::uint32_t si, std::uint32_t dim) {
  const glm::ivec2 px = film.pixels[static_cast<std::size_t>(p.pixel)];
  return sample_pair(f.settings.frame, static_cast<std::uint32_t>(px.x), static_cast<std::uint32_t>(px.y), si, dim);
}

// A vertex's sample values: next_event's (sun 0-1, sky 2-3, emitter point 4-5, emitter choice
// 6) and extend's (lobe, direction 2, roulette), from this bounce's six pairs, whose seeds'
// (frame, pair) halves are `prefix`, at pixel px. Pairs nothing reads (no sun, no emitters to
// sample) are not drawn.
struct VertexSamples {
  std::array<float, 7> light{};
  std::array<float, 4> scatter{};
};
VertexSamples vertex_samples(const PathFrame& f, const std::array<std::uint32_t, 6>& prefix, glm::ivec2 px, std::uint32_t si) {
  auto pair = [&](std::size_t k) {
    return sample_pair(pixel_pair_seed(prefix[k], static_cast<std::uint32_t>(px.x), static_cast<std::uint32_t>(px.y)), si);
  };
  const SamplePair a = f.fc.sun_on ? pair(0) : SamplePair{}, b = pair(1), c = pair(2), d = pair(3);
  const SamplePair e = f.nee_emitters ? pair(4) : SamplePair{}, choice = f.nee_emitters ? pair(5) : SamplePair{};
  return {{a.u0, a.u1, b.u0, b.u1, e.u0, e.u1, choice.u0}, {c.u0, c.u1, d.u0, d.u1}};
}

// One path per pixel of the tile, with its jittered camera ray.
void start_paths(const PathFrame& f, std::uint32_t si, Scratch& s) {
  const TileFilm& film = s.film;
  const auto n = film.pixels.size();
  s.paths.assign(n, Path{});
  s.rays.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Path& p = s.paths[k];
    p.pixel = static_cast<int>(k);
    RayHit& r = s.rays[k];
    r = RayHit{};
    const SamplePair jitter = pair_of(f, film, p, si, 0);
    const float cx = static_cast<float>(film.pixels[k].x) + jitter.u0, cy = static_cast<float>(film.pixels[k].y) + jitter.u1;
    const glm::ivec2 px = film.pixels[k];
    r.ray = camera_ray(f.camera, f.settings, static_cast<std::uint32_t>(px.x), static_cast<std::uint32_t>(px.y), si, cx, cy);
  }
}

// Shades this bounce's hits: escaped paths go to their pixels; at each hit, emission (MIS-
// weighted against next-event estimation), the primary-hit AOVs (bounce 0), next-event rays
// and the continuation (s.next, with its ray in s.next_rays; a finished path is marked by a
// negative pixel).
void shade_bounce(const PathFrame& f, int bounce, std::uint32_t si, Scratch& s) {
  TileFilm& film = s.film;
  std::vector<RayHit>& next_rays = s.next_rays;
  const std::uint32_t dim = 2 + kDimsPerBounce * static_cast<std::uint32_t>(bounce);
  // The (frame, pair) halves of the seeds of this bounce's six pairs (dimensions dim to dim + 11).
  std::array<std::uint32_t, 6> prefix{};
  for (std::uint32_t k = 0; k < prefix.size(); ++k) prefix[k] = pair_seed_prefix(f.settings.frame, dim / 2 + k);
  for (std::size_t i = 0; i < s.paths.size(); ++i) {
    Path& p = s.paths[i];
    const RayHit& r = s.rays[i];
    const glm::vec3 dir = r.ray.direction;
    const auto pk = static_cast<std::size_t>(p.pixel);
    if (p.sigma != glm::vec3(0.0f)) p.throughput *= beer_lambert(p.sigma, r.ray.tfar);  // inside a volume
    if (r.hit.geom_id == kNoHit) {
      film.sum[pk] += p.radiance + escaped(f.sky, p, dir);
      continue;
    }
    const SurfacePoint sp = surface_at(f.desc, r, f.fc.pixel_angle, p.travelled, f.fc.pixel_size);
    if (sp.emission != glm::vec3(0.0f)) {
      // Emissive triangles were also sampled by next-event estimation from the last vertex.
      const float pdf_light = p.depth > 0 && f.nee_emitters ? f.nee_emitters->pdf(sp, dir, p.from_vertex + r.ray.tfar) : 0.0f;
      p.radiance += p.throughput * sp.emission * (pdf_light > 0.0f ? power_heuristic(p.prev_pdf, pdf_light) : 1.0f);
    }
    if (bounce == 0) film.primary_hit(pk, r.ray.tfar * glm::dot(dir, f.fc.forward), sp.object, sp.mesh->material, sp.ns, sp.albedo);
    const Bsdf bsdf(sp, -dir);
    const VertexSamples u = vertex_samples(f, prefix, film.pixels[pk], si);
    next_event({f.desc, f.sky, f.fc, f.nee_emitters, r.ray.time, u.light}, sp, bsdf, p.throughput, static_cast<int>(i), s);
    Path q = p;
    RayHit nr{};
    if (extend(sp, bsdf, r, {bounce, f.max_bounces}, u.scatter, q, nr)) {
      next_rays.push_back(nr);
      s.next.push_back(q);
    } else {
      // Finished: its radiance goes to the pixel once this bounce's NEE is settled.
      s.next.push_back(q);
      s.next.back().pixel = -1 - p.pixel;
      next_rays.push_back(RayHit{});
    }
  }
}

}  // namespace

Image render_path(const RayScene& scene, const Camera& camera, const RenderSettings& settings, FrameStats* stats) {
  const SceneDesc& desc = scene.desc();
  const int width = camera.width(), height = camera.height();
  const int spp = std::max(settings.spp, 1);
  const FrameConstants fc = frame_constants(desc, camera);
  std::optional<Emitters> emitters;
  if (settings.sample_emitters) emitters.emplace(desc);
  const SkyModel sky(desc.sky, desc.sun);
  const PathFrame f{desc, sky, camera, settings, fc, emitters && !emitters->empty() ? &*emitters : nullptr,
                    std::clamp(settings.max_bounces, 0, 1024)};
  Image image = make_image(width, height, settings.aovs);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::combinable<FrameStats> counts;

  for_each_tile(width, height, settings.tile_size, scratch, counts, [&](int x0, int y0, Scratch& s, FrameStats& count) {
    s.film.begin(x0, y0, settings.tile_size, width, height);
    for (int sample = 0; sample < spp; ++sample) {
      const auto si = static_cast<std::uint32_t>(sample);
      start_paths(f, si, s);
      for (int bounce = 0; !s.paths.empty(); ++bounce) {
        trace(scene, s.rays, /*coherent=*/bounce == 0, bounce == 0 ? kCameraRays : kBounceRays, count);
        s.shadow.clear();
        s.pending.clear();
        s.next.clear();
        s.next_rays.clear();
        shade_bounce(f, bounce, si, s);
        settle(scene, s, s.film, count);
      }
    }
    s.film.write(image, spp, settings.aovs);
  });
  combine_stats(counts, stats);
  return image;
}

}  // namespace renderer
