// flythrough_bench: how fast the renderer traces compared with one rtcIntersect1 per ray.
//
//   build/bench/flythrough_bench [--frame F] [--width W] [--height H] [--repeats N]
//
// On the default shot's frame F (default 40, camera inside the city) it measures, all threads,
// best of N runs:
//   1. camera rays, one rtcIntersect1 per ray, tiles in parallel       (the Embree baseline)
//   2. the same camera rays as coherent rtcIntersect1M batches per tile (what render_frame does)
//   3. shadow rays to the sun from the hits, rtcOccluded1 vs coherent rtcOccluded1M batches
//   4. a whole frame of the `direct` integrator (4 spp, 4 sky rays per sample)
//   5. samples per second of each integrator on a real model (--model, default DamagedHelmet
//      from ../shared/gltf), framed as `flythrough render MODEL` frames it
// and prints Mrays/s and the ratios, all from this one run on this machine.
#include "animation/camera_rig.h"
#include "app/device_config.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "renderer/sampler.h"
#include "renderer/shading.h"
#include "scenes/builtin_scenes.h"
#include "scenes/gltf_loader.h"
#include "scenes/shot.h"

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

// Best wall time of `fn` over `repeats` runs; `setup` runs before each, untimed.
double best_seconds(int repeats, const std::function<void()>& fn, const std::function<void()>& setup = [] {}) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeats; ++i) {
    setup();
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// One frame's work by ray class, from FrameStats' clocks: CPU seconds inside Embree against all
// the tiles' work (the rest is shading, sampling and the film). The run with the best wall time
// of `repeats` is reported.
void print_breakdown(const char* label, const renderer::RayScene& scene, const renderer::Camera& cam, const renderer::RenderSettings& s,
                     int repeats) {
  renderer::FrameStats best;
  double best_wall = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeats; ++i) {
    renderer::FrameStats st;
    const auto t0 = std::chrono::steady_clock::now();
    renderer::render_frame(scene, cam, s, &st);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall < best_wall) {
      best_wall = wall;
      best = st;
    }
  }
  const double trace = best.trace_total();
  std::printf("%-34s %7.3f s  inside Embree %5.1f%%  (shading+sampling+film)/trace %5.2f |", label, best_wall,
              100.0 * trace / best.tile_s, (best.tile_s - trace) / trace);
  static const char* names[] = {"camera", "bounce", "shadow", "sky"};
  for (int c = 0; c < renderer::kRayClasses; ++c) {
    if (best.class_rays[static_cast<std::size_t>(c)] == 0) continue;
    std::printf(" %s %.1f Mrays/s/thread", names[c],
                static_cast<double>(best.class_rays[static_cast<std::size_t>(c)]) / best.trace_s[static_cast<std::size_t>(c)] * 1e-6);
  }
  std::printf("\n");
}

// BVH build quality: build time of kHigh and kMedium against the CPU time inside Embree of the
// same frame (best of `repeats`), and after how many frames kHigh's faster tracing pays.
void compare_bvh_quality(const char* label, const renderer::SceneDesc& desc, const renderer::Camera& cam, const renderer::RenderSettings& s,
                         int repeats) {
  double build[2] = {}, trace[2] = {};
  for (int q = 0; q < 2; ++q) {
    const auto t0 = std::chrono::steady_clock::now();
    const renderer::RayScene scene(desc, "", q == 0 ? renderer::BvhQuality::kHigh : renderer::BvhQuality::kMedium);
    build[q] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    trace[q] = std::numeric_limits<double>::infinity();
    for (int i = 0; i < repeats; ++i) {
      renderer::FrameStats st;
      renderer::render_frame(scene, cam, s, &st);
      trace[q] = std::min(trace[q], st.trace_total());
    }
  }
  const double gain = trace[1] - trace[0];
  std::printf("BVH quality, %s: build HIGH %.0f ms, MEDIUM %.0f ms (%.2fx); inside Embree per frame HIGH %.4f s, MEDIUM %.4f s CPU "
              "(HIGH %+.1f%%): HIGH pays after %s frames\n",
              label, build[0] * 1e3, build[1] * 1e3, build[0] / build[1], trace[0], trace[1], 100.0 * (trace[0] / trace[1] - 1.0),
              gain > 0.0 ? std::to_string(static_cast<long>(std::ceil((build[0] - build[1]) / gain))).c_str() : "no");
}

// Portable mode (Embree's kernels pinned as app/device_config.h does) against native kernels on
// the same scene: frame times in interleaved rounds, the median of each round's ratio.
void compare_portable(const char* label, const renderer::SceneDesc& desc, const renderer::Camera& cam, const renderer::RenderSettings& s,
                      int repeats) {
  const renderer::RayScene native(desc, app::embree_device_config(0, {}));
  const renderer::RayScene portable(desc, app::embree_device_config(0, {.portable = true, .embree_config = ""}));
  std::vector<double> ratios;
  for (int i = 0; i < std::max(repeats, 3); ++i) {
    const double n = best_seconds(1, [&] { renderer::render_frame(native, cam, s); });
    const double p = best_seconds(1, [&] { renderer::render_frame(portable, cam, s); });
    ratios.push_back(p / n);
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("portable mode (Embree %s kernels) against native (%s), %s: frame time %.2fx (median of %zu rounds, %.2f-%.2f)\n",
              app::embree_isa({.portable = true, .embree_config = ""}).c_str(), app::embree_isa({}).c_str(), label, ratios[ratios.size() / 2],
              ratios.size(), ratios.front(), ratios.back());
}

// Rays of one class, grouped by tile: one call per ray against our batch call, best of
// `repeats` each (every run starts from the same rays).
struct RayTiming {
  double single = 0.0, batched = 0.0;
  std::size_t rays = 0;
};

template <typename R>
RayTiming time_rays(const std::vector<std::vector<R>>& rays, int repeats, const std::function<void(R&)>& one,
                    const std::function<void(std::vector<R>&)>& batch) {
  std::vector<std::vector<R>> work = rays;
  const auto reset = [&] { work = rays; };
  RayTiming t;
  for (const auto& v : rays) t.rays += v.size();
  auto over_tiles = [&](const std::function<void(std::vector<R>&)>& fn) {
    tbb::parallel_for(std::size_t{0}, work.size(), [&](std::size_t i) { fn(work[i]); });
  };
  t.single = best_seconds(repeats, [&] { over_tiles([&](std::vector<R>& v) { for (R& r : v) one(r); }); }, reset);
  t.batched = best_seconds(repeats, [&] { over_tiles(batch); }, reset);
  return t;
}

void print_rays(const char* what, const char* single, const char* batched, const RayTiming& t) {
  const double n = static_cast<double>(t.rays);
  std::printf("%-44s %10.1f %10s\n", (std::string(what) + ", " + single + " per ray").c_str(), n / t.single * 1e-6, "1.00");
  std::printf("%-44s %10.1f %10.2f\n", (std::string(what) + ", " + batched + " per tile").c_str(), n / t.batched * 1e-6, t.single / t.batched);
}

// The camera rays of one sample per pixel through the pixel centres, grouped by 16x16 tile as
// render_frame groups them.
std::vector<std::vector<renderer::RayHit>> camera_tiles(const renderer::Camera& cam) {
  const int width = cam.width(), height = cam.height();
  const int tiles_x = (width + renderer::kTileSize - 1) / renderer::kTileSize;
  const int tiles_y = (height + renderer::kTileSize - 1) / renderer::kTileSize;
  std::vector<std::vector<renderer::RayHit>> tiles(static_cast<std::size_t>(tiles_x * tiles_y));
  for (int t = 0; t < tiles_x * tiles_y; ++t) {
    const int x0 = (t % tiles_x) * renderer::kTileSize, y0 = (t / tiles_x) * renderer::kTileSize;
    for (int k = 0; k < renderer::kTileSize * renderer::kTileSize; ++k) {
      const int x = x0 + renderer::tile_pixel_x(k), y = y0 + renderer::tile_pixel_y(k);
      if (x >= width || y >= height) continue;
      renderer::RayHit r;
      r.ray.origin = cam.position();
      r.ray.direction = cam.direction(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      r.ray.tfar = std::numeric_limits<float>::infinity();
      tiles[static_cast<std::size_t>(t)].push_back(r);
    }
  }
  return tiles;
}

// A ray from every camera hit (just above it, on the side facing the camera), direction
// dir(tile, index, facing normal).
std::vector<std::vector<renderer::Ray>> from_hits(const std::vector<std::vector<renderer::RayHit>>& hits,
                                                  const std::function<glm::vec3(std::size_t, std::size_t, const glm::vec3&)>& dir) {
  std::vector<std::vector<renderer::Ray>> out(hits.size());
  for (std::size_t t = 0; t < hits.size(); ++t) {
    for (std::size_t k = 0; k < hits[t].size(); ++k) {
      const renderer::RayHit& r = hits[t][k];
      if (r.hit.geom_id == renderer::kNoHit) continue;
      glm::vec3 ng = glm::normalize(r.hit.ng);
      if (glm::dot(ng, r.ray.direction) > 0.0f) ng = -ng;
      renderer::Ray s;
      s.origin = r.ray.origin + r.ray.tfar * r.ray.direction + ng * 1e-3f;
      s.direction = dir(t, k, ng);
      s.tfar = std::numeric_limits<float>::infinity();
      out[t].push_back(s);
    }
  }
  return out;
}

// Camera, shadow, sky and bounce rays of the default shot's frame: one call per ray against
// our batches; returns the camera rays' one-call-per-ray rate (Mrays/s) as the yardstick.
double compare_ray_classes(const renderer::RayScene& scene, const renderer::Camera& cam, int repeats) {
  using renderer::Ray;
  using renderer::RayHit;
  const auto tiles = camera_tiles(cam);
  const RayTiming camera = time_rays<RayHit>(tiles, repeats, [&](RayHit& r) { scene.intersect1(r); },
                                             [&](std::vector<RayHit>& v) { scene.intersect(v, true); });
  auto hits = tiles;
  for (auto& v : hits) scene.intersect(v, true);
  // Shadow rays towards the sun; sky rays cosine-weighted about the facing normal (what
  // `direct` traces); bounce rays the same directions as closest hits (what `path` traces).
  const glm::vec3 sun = glm::normalize(scene.desc().sun.direction);
  const auto shadow = from_hits(hits, [&](std::size_t, std::size_t, const glm::vec3&) { return sun; });
  const auto sky = from_hits(hits, [](std::size_t t, std::size_t k, const glm::vec3& ng) {
    const renderer::SamplePair u = renderer::sample_pair(1, static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(k), 0, 0);
    return renderer::cosine_direction(ng, u.u0, u.u1);
  });
  std::vector<std::vector<RayHit>> bounce(sky.size());
  for (std::size_t t = 0; t < sky.size(); ++t)
    for (const Ray& r : sky[t]) bounce[t].push_back(RayHit{.ray = r, .hit = {}});
  const auto occluded_one = [&](Ray& r) { scene.occluded1(r); };
  print_rays("camera rays", "rtcIntersect1", "coherent rtcIntersect1M", camera);
  print_rays("shadow rays", "rtcOccluded1", "coherent rtcOccluded1M",
             time_rays<Ray>(shadow, repeats, occluded_one, [&](std::vector<Ray>& v) { scene.occluded(v, true); }));
  print_rays("sky rays", "rtcOccluded1", "incoherent rtcOccluded1M",
             time_rays<Ray>(sky, repeats, occluded_one, [&](std::vector<Ray>& v) { scene.occluded(v, false); }));
  print_rays("bounce rays", "rtcIntersect1", "incoherent rtcIntersect1M",
             time_rays<RayHit>(bounce, repeats, [&](RayHit& r) { scene.intersect1(r); }, [&](std::vector<RayHit>& v) { scene.intersect(v, false); }));
  return static_cast<double>(camera.rays) / camera.single * 1e-6;
}

// Samples per second of each integrator on a real model, framed as `flythrough render MODEL`,
// and its frame-time breakdown and BVH quality comparison.
void model_rates(const std::filesystem::path& model, int width, int height, int repeats) {
  const scenes::GltfScene g = scenes::load_gltf(model);
  const scenes::Shot ms = scenes::model_shot(model, g.bounds_min, g.bounds_max);
  const renderer::RayScene mscene(g.desc);
  const animation::Pose mp = animation::CameraRig(ms.camera).pose(1.0);
  const renderer::Camera mcam(mp.position, mp.orientation, mp.fov_y_rad, width, height);
  std::printf("\n%s (%zu triangles), %dx%d, 4 spp:\n", model.filename().string().c_str(), g.desc.triangle_count(), width, height);
  for (const auto& [name, chosen] : {std::pair{"preview", renderer::Integrator::kPreview}, std::pair{"direct", renderer::Integrator::kDirect},
                                     std::pair{"path", renderer::Integrator::kPath}}) {
    const renderer::Integrator integrator = chosen;  // clang 14 cannot capture a structured binding
    const double sec = best_seconds(std::max(1, repeats / 2), [&] {
      renderer::render_frame(mscene, mcam, {.integrator = integrator, .spp = 4, .frame = 1});
    });
    std::printf("  %-8s %8.2f Msamples/s  (%.3f s per frame)\n", name, static_cast<double>(width) * height * 4.0 / sec * 1e-6, sec);
  }
  const renderer::Camera msmall(mp.position, mp.orientation, mp.fov_y_rad, 640, 360);
  const renderer::RenderSettings path{.integrator = renderer::Integrator::kPath, .spp = 4, .frame = 1};
  print_breakdown("model path 640x360 4 spp", mscene, msmall, path, repeats);
  compare_bvh_quality("model, path 640x360", g.desc, msmall, path, repeats);
}

}  // namespace

int main(int argc, char** argv) {
  int frame = 40, width = 1280, height = 720, repeats = 5;
  std::filesystem::path model = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "DamagedHelmet" / "DamagedHelmet.glb";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (a == "--frame") frame = v;
    else if (a == "--width") width = v;
    else if (a == "--height") height = v;
    else if (a == "--repeats") repeats = std::max(v, 1);
    else if (a == "--model") model = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: flythrough_bench [--frame F] [--width W] [--height H] [--repeats N] [--model M.glb]\n");
      return 2;
    }
  }

  const scenes::Shot shot = scenes::default_shot();
  const renderer::SceneDesc desc = scenes::builtin_scene(shot.scene.builtin);
  const auto t0 = std::chrono::steady_clock::now();
  const renderer::RayScene scene(desc);
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const animation::Pose pose = animation::CameraRig(shot.camera).pose(shot.frame_time(frame));
  const renderer::Camera cam(pose.position, pose.orientation, pose.fov_y_rad, width, height);

  std::printf("flythrough_bench: default shot frame %d, %dx%d, %zu triangles (BVH build %.0f ms)\n", frame, width, height,
              desc.triangle_count(), build * 1e3);
  std::printf("%-44s %10s %10s\n", "measurement", "Mrays/s", "ratio");
  const double yardstick = compare_ray_classes(scene, cam, repeats);
  renderer::FrameStats stats;
  const renderer::RenderSettings settings{.spp = 4, .sky_samples = 4, .frame = static_cast<std::uint32_t>(frame)};
  const double full = best_seconds(std::max(1, repeats / 2), [&] { renderer::render_frame(scene, cam, settings, &stats); });
  std::printf("%-44s %10.1f %10.2f\n", "render_frame direct 4 spp x 4 sky, all rays", static_cast<double>(stats.total()) / full * 1e-6,
              static_cast<double>(stats.total()) / full * 1e-6 / yardstick);
  std::printf("render_frame: %.3f s per frame (%.1f Mrays: camera %.2f, shadow %.2f, sky %.2f)\n", full,
              static_cast<double>(stats.total()) * 1e-6, static_cast<double>(stats.camera_rays) * 1e-6,
              static_cast<double>(stats.shadow_rays) * 1e-6, static_cast<double>(stats.sky_rays) * 1e-6);
  std::printf("ratio column: throughput relative to one rtcIntersect1/rtcOccluded1 per ray on the same rays\n");

  // Where a frame's time goes, per integrator (CPU seconds summed over threads).
  std::printf("\nwhere a frame's time goes (the rest of a tile's work is shading, sampling and the film):\n");
  const renderer::Camera small(pose.position, pose.orientation, pose.fov_y_rad, 640, 360);
  print_breakdown("city direct 640x360 4 spp", scene, small, settings, repeats);
  const std::string full_label = "city direct " + std::to_string(width) + "x" + std::to_string(height) + " 4 spp";
  if (width != 640 || height != 360) print_breakdown(full_label.c_str(), scene, cam, settings, repeats);
  print_breakdown("city path 640x360 4 spp", scene, small,
                  {.integrator = renderer::Integrator::kPath, .spp = 4, .frame = static_cast<std::uint32_t>(frame)}, repeats);
  compare_bvh_quality("city, direct 640x360", desc, small, settings, repeats);
  compare_portable("city direct 640x360", desc, small, settings, repeats);
  compare_portable("city path 640x360", desc, small, {.integrator = renderer::Integrator::kPath, .spp = 4, .frame = static_cast<std::uint32_t>(frame)},
                   repeats);
  if (!model.empty() && std::filesystem::exists(model)) model_rates(model, width, height, repeats);
  return 0;
}
