// renderer/render_settings.h: what a frame is rendered with (integrator, samples, AOVs, motion
// blur, tiles) and what it reports back (rays and seconds per ray class). Shared by the
// integrators; render_frame (integrator.h) is the entry point.
#pragma once

#include "renderer/camera.h"

#include <array>
#include <cstdint>
#include <functional>

namespace renderer {

inline constexpr int kTileSize = 16;

// Order of pixels inside a tile of `tile` x `tile` pixels (tile a multiple of 4): 4x4 quads,
// row by row, so that each run of 16 consecutive rays (one Embree packet) covers a compact 4x4
// block of the image. k in [0, tile^2).
constexpr int tile_pixel_x(int k, int tile = kTileSize) { return (k & 3) | (((k >> 4) % (tile / 4)) << 2); }
constexpr int tile_pixel_y(int k, int tile = kTileSize) { return ((k >> 2) & 3) | (((k >> 4) / (tile / 4)) << 2); }

// Which AOVs to fill (see image.h for their definitions).
struct AovSet {
  bool depth = false, normal = false, albedo = false, id = false;
  bool any() const { return depth || normal || albedo || id; }
};

enum class Integrator {
  kPreview,  // headlight shading of the base colour, no secondary rays: checks framing, fast
  kDirect,   // sun, punctual lights and emitters by shadow rays, sky by occlusion rays (direct_integrator.h)
  kPath,     // unidirectional path tracing with NEE and MIS (see path_tracer.h)
};

struct RenderSettings {
  Integrator integrator = Integrator::kDirect;
  int spp = 4;                // camera samples per pixel, >= 1
  int sky_samples = 4;        // sky-light rays per camera sample, >= 0
  std::uint32_t frame = 0;    // frame number: seeds the sampler
  int max_bounces = 8;        // kPath: bounces after the camera ray, >= 0
  AovSet aovs{};
  // Next-event estimation of emissive triangles (emitters.h) in `direct` and `path`. false
  // leaves `path` to find them by BSDF sampling alone and `direct` unlit by them: for tests
  // and comparisons of the two estimators, not a quality setting.
  bool sample_emitters = true;
  // Motion blur: the camera at shutter fraction s in [0, 1] (0: the shutter opens, 1: it
  // closes), e.g. the rig's pose at that exact time. When set, each camera sample takes its
  // own s from the sampler (dimension kDimTime: a pure function of frame, pixel and sample),
  // its ray comes from camera_at(s), and it and every ray of its path carry ray time s, so
  // geometry with time steps (SceneDesc::motion_steps) is where it is at that instant. Called
  // from many threads at once: it must be thread-safe. Empty (the default): no motion blur,
  // every ray at time 0. The `camera` given to render_frame still sizes points and lines, the
  // texture footprint and the depth AOV's axis (it should be the frame-time camera).
  std::function<Camera(float)> camera_at{};
  // Tile edge in pixels: a multiple of 4 in [4, 256] (render_frame throws renderer::Error
  // otherwise). Pixels do not depend on it: a work-splitting knob, tested bit-identical.
  int tile_size = kTileSize;
};

// Classes of rays, for statistics: camera rays (with the layers they continue through glass),
// bounce rays of paths (kPath), shadow rays towards the sun, lights and emitters, and the
// sky-light occlusion rays of `direct`.
enum RayClass : int { kCameraRays, kBounceRays, kShadowRays, kSkyRays, kRayClasses };

struct FrameStats {
  std::uint64_t camera_rays = 0;  // kPath: camera and bounce rays
  std::uint64_t shadow_rays = 0;
  std::uint64_t sky_rays = 0;
  std::uint64_t total() const { return camera_rays + shadow_rays + sky_rays; }
  // Per RayClass: rays traced, and CPU seconds spent inside Embree's batch calls on them.
  std::array<std::uint64_t, kRayClasses> class_rays{};
  std::array<double, kRayClasses> trace_s{};
  // CPU seconds of all tiles' work: tracing, shading, sampling and the film. Seconds are summed
  // over threads (steady clock around each call), so trace_total() / tile_s is the share of
  // the frame's work done inside Embree.
  double tile_s = 0.0;
  double trace_total() const { return trace_s[0] + trace_s[1] + trace_s[2] + trace_s[3]; }
};

// Throws renderer::Error unless tile is a multiple of 4 in [4, 256] (RenderSettings::tile_size).
void check_tile_size(int tile);

}  // namespace renderer
