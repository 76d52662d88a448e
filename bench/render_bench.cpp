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

  // The camera rays of one sample per pixel, grouped by 16x16 tile as render_frame groups them.
  const int tiles_x = (width + renderer::kTileSize - 1) / renderer::kTileSize;
  const int tiles_y = (height + renderer::kTileSize - 1) / renderer::kTileSize;
  std::vector<std::vector<renderer::RayHit>> tiles(static_cast<std::size_t>(tiles_x * tiles_y));
  for (int t = 0; t < tiles_x * tiles_y; ++t) {
    const int x0 = (t % tiles_x) * renderer::kTileSize, y0 = (t / tiles_x) * renderer::kTileSize;
    for (int k = 0; k < renderer::kTileSize * renderer::kTileSize; ++k) {
      const int x = x0 + renderer::tile_pixel_x(k), y = y0 + renderer::tile_pixel_y(k);
      if (x >= width || y >= height) continue;
      {
        renderer::RayHit r;
        r.ray.origin = cam.position();
        r.ray.direction = cam.direction(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        r.ray.tfar = std::numeric_limits<float>::infinity();
        tiles[static_cast<std::size_t>(t)].push_back(r);
      }
    }
  }
  const double n_rays = static_cast<double>(width) * height;
  auto fresh = tiles;
  auto reset = [&] {
    for (std::size_t t = 0; t < tiles.size(); ++t) std::copy(tiles[t].begin(), tiles[t].end(), fresh[t].begin());
  };
  auto over_tiles = [&](const std::function<void(std::vector<renderer::RayHit>&)>& fn) {
    tbb::parallel_for(std::size_t{0}, fresh.size(), [&](std::size_t t) { fn(fresh[t]); });
  };

  const double single = best_seconds(
      repeats,
      [&] {
        over_tiles([&](std::vector<renderer::RayHit>& rays) {
          for (auto& r : rays) scene.intersect1(r);
        });
      },
      reset);
  const double batched = best_seconds(
      repeats, [&] { over_tiles([&](std::vector<renderer::RayHit>& rays) { scene.intersect(rays, true); }); }, reset);

  // Shadow rays from the batched hits towards the sun.
  const glm::vec3 sun = glm::normalize(desc.sun.direction);
  std::vector<std::vector<renderer::Ray>> shadow(fresh.size());
  std::size_t n_shadow = 0;
  for (std::size_t t = 0; t < fresh.size(); ++t) {
    for (const auto& r : fresh[t]) {
      if (r.hit.geom_id == renderer::kNoHit) continue;
      renderer::Ray s;
      const glm::vec3 p = r.ray.origin + r.ray.tfar * r.ray.direction;
      glm::vec3 ng = glm::normalize(r.hit.ng);
      if (glm::dot(ng, r.ray.direction) > 0.0f) ng = -ng;
      s.origin = p + ng * 1e-3f;
      s.direction = sun;
      s.tfar = std::numeric_limits<float>::infinity();
      shadow[t].push_back(s);
    }
    n_shadow += shadow[t].size();
  }
  auto shadow_work = shadow;
  const auto reset_shadow = [&] { shadow_work = shadow; };
  const double shadow_single = best_seconds(
      repeats,
      [&] {
        tbb::parallel_for(std::size_t{0}, shadow_work.size(), [&](std::size_t t) {
          for (auto& r : shadow_work[t]) scene.occluded1(r);
        });
      },
      reset_shadow);
  const double shadow_batched = best_seconds(
      repeats,
      [&] {
        tbb::parallel_for(std::size_t{0}, shadow_work.size(), [&](std::size_t t) { scene.occluded(shadow_work[t], true); });
      },
      reset_shadow);

  // Sky and bounce rays: from every camera hit, one cosine-weighted direction about the facing
  // normal; sky rays as occlusion queries (what `direct` traces), bounce rays as closest hits
  // (what `path` traces), both incoherent batches against one call per ray.
  std::vector<std::vector<renderer::Ray>> sky(fresh.size());
  std::vector<std::vector<renderer::RayHit>> bounce(fresh.size());
  std::size_t n_sky = 0;
  for (std::size_t t = 0; t < fresh.size(); ++t) {
    for (std::size_t k = 0; k < fresh[t].size(); ++k) {
      const renderer::RayHit& r = fresh[t][k];
      if (r.hit.geom_id == renderer::kNoHit) continue;
      glm::vec3 ng = glm::normalize(r.hit.ng);
      if (glm::dot(ng, r.ray.direction) > 0.0f) ng = -ng;
      renderer::Ray s;
      s.origin = r.ray.origin + r.ray.tfar * r.ray.direction + ng * 1e-3f;
      s.direction = renderer::cosine_direction(ng, renderer::sample_value(1, static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(k), 0, 0),
                                               renderer::sample_value(1, static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(k), 0, 1));
      s.tfar = std::numeric_limits<float>::infinity();
      sky[t].push_back(s);
      renderer::RayHit b;
      b.ray = s;
      bounce[t].push_back(b);
    }
    n_sky += sky[t].size();
  }
  auto sky_work = sky;
  auto bounce_work = bounce;
  const auto reset_sky = [&] { sky_work = sky; };
  const auto reset_bounce = [&] { bounce_work = bounce; };
  const double sky_single = best_seconds(
      repeats, [&] { tbb::parallel_for(std::size_t{0}, sky_work.size(), [&](std::size_t t) { for (auto& r : sky_work[t]) scene.occluded1(r); }); },
      reset_sky);
  const double sky_batched = best_seconds(
      repeats, [&] { tbb::parallel_for(std::size_t{0}, sky_work.size(), [&](std::size_t t) { scene.occluded(sky_work[t], false); }); },
      reset_sky);
  const double bounce_single = best_seconds(
      repeats,
      [&] { tbb::parallel_for(std::size_t{0}, bounce_work.size(), [&](std::size_t t) { for (auto& r : bounce_work[t]) scene.intersect1(r); }); },
      reset_bounce);
  const double bounce_batched = best_seconds(
      repeats, [&] { tbb::parallel_for(std::size_t{0}, bounce_work.size(), [&](std::size_t t) { scene.intersect(bounce_work[t], false); }); },
      reset_bounce);

  renderer::FrameStats stats;
  const renderer::RenderSettings settings{.spp = 4, .sky_samples = 4, .frame = static_cast<std::uint32_t>(frame)};
  const double full = best_seconds(std::max(1, repeats / 2), [&] { renderer::render_frame(scene, cam, settings, &stats); });

  std::printf("flythrough_bench: default shot frame %d, %dx%d, %zu triangles (BVH build %.0f ms)\n", frame, width,
              height, desc.triangle_count(), build * 1e3);
  std::printf("%-44s %10s %10s\n", "measurement", "Mrays/s", "ratio");
  std::printf("%-44s %10.1f %10s\n", "camera rays, rtcIntersect1 per ray", n_rays / single * 1e-6, "1.00");
  std::printf("%-44s %10.1f %10.2f\n", "camera rays, coherent rtcIntersect1M per tile", n_rays / batched * 1e-6,
              single / batched);
  std::printf("%-44s %10.1f %10s\n", "shadow rays, rtcOccluded1 per ray", static_cast<double>(n_shadow) / shadow_single * 1e-6, "1.00");
  std::printf("%-44s %10.1f %10.2f\n", "shadow rays, coherent rtcOccluded1M per tile",
              static_cast<double>(n_shadow) / shadow_batched * 1e-6, shadow_single / shadow_batched);
  std::printf("%-44s %10.1f %10s\n", "sky rays, rtcOccluded1 per ray", static_cast<double>(n_sky) / sky_single * 1e-6, "1.00");
  std::printf("%-44s %10.1f %10.2f\n", "sky rays, incoherent rtcOccluded1M per tile", static_cast<double>(n_sky) / sky_batched * 1e-6,
              sky_single / sky_batched);
  std::printf("%-44s %10.1f %10s\n", "bounce rays, rtcIntersect1 per ray", static_cast<double>(n_sky) / bounce_single * 1e-6, "1.00");
  std::printf("%-44s %10.1f %10.2f\n", "bounce rays, incoherent rtcIntersect1M per tile",
              static_cast<double>(n_sky) / bounce_batched * 1e-6, bounce_single / bounce_batched);
  std::printf("%-44s %10.1f %10.2f\n", "render_frame direct 4 spp x 4 sky, all rays",
              static_cast<double>(stats.total()) / full * 1e-6,
              (static_cast<double>(stats.total()) / full) / (n_rays / single));
  std::printf("render_frame: %.3f s per frame (%.1f Mrays: camera %.2f, shadow %.2f, sky %.2f)\n", full,
              static_cast<double>(stats.total()) * 1e-6, static_cast<double>(stats.camera_rays) * 1e-6,
              static_cast<double>(stats.shadow_rays) * 1e-6, static_cast<double>(stats.sky_rays) * 1e-6);
  std::printf("ratio column: throughput relative to one rtcIntersect1/rtcOccluded1 per ray on the same rays\n");

  // Where a frame's time goes, per integrator (CPU seconds summed over threads).
  std::printf("\nwhere a frame's time goes (the rest of a tile's work is shading, sampling and the film):\n");
  const renderer::Camera small(pose.position, pose.orientation, pose.fov_y_rad, 640, 360);
  print_breakdown("city direct 640x360 4 spp", scene, small, settings, repeats);
  print_breakdown("city direct 1280x720 4 spp", scene, cam, settings, repeats);
  print_breakdown("city path 640x360 4 spp", scene, small,
                  {.integrator = renderer::Integrator::kPath, .spp = 4, .frame = static_cast<std::uint32_t>(frame)}, repeats);

  compare_bvh_quality("city, direct 640x360", desc, small, settings, repeats);

  // Samples per second of each integrator on a real model, framed as `flythrough render MODEL`.
  if (!model.empty() && std::filesystem::exists(model)) {
    const scenes::GltfScene g = scenes::load_gltf(model);
    const scenes::Shot ms = scenes::model_shot(model, g.bounds_min, g.bounds_max);
    const renderer::RayScene mscene(g.desc);
    const animation::Pose mp = animation::CameraRig(ms.camera).pose(1.0);
    const renderer::Camera mcam(mp.position, mp.orientation, mp.fov_y_rad, width, height);
    std::printf("\n%s (%zu triangles), %dx%d, 4 spp:\n", model.filename().string().c_str(), g.desc.triangle_count(), width, height);
    for (const auto& [name, integrator] : {std::pair{"preview", renderer::Integrator::kPreview}, std::pair{"direct", renderer::Integrator::kDirect},
                                           std::pair{"path", renderer::Integrator::kPath}}) {
      const double sec = best_seconds(std::max(1, repeats / 2), [&] {
        renderer::render_frame(mscene, mcam, {.integrator = integrator, .spp = 4, .frame = 1});
      });
      std::printf("  %-8s %8.2f Msamples/s  (%.3f s per frame)\n", name, n_rays * 4.0 / sec * 1e-6, sec);
    }
    const renderer::Camera msmall(mp.position, mp.orientation, mp.fov_y_rad, 640, 360);
    print_breakdown("model path 640x360 4 spp", mscene, msmall, {.integrator = renderer::Integrator::kPath, .spp = 4, .frame = 1}, repeats);
    compare_bvh_quality("model, path 640x360", g.desc, msmall, {.integrator = renderer::Integrator::kPath, .spp = 4, .frame = 1}, repeats);
  }
  return 0;
}
