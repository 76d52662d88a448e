#include "app/render_job.h"

#include "app/shot_hash.h"
#include "app/shot_input.h"
#include "renderer/exr_writer.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <tuple>

#include <unistd.h>

namespace app {
namespace {

// What one frame holds in memory at the worst moment, roughly: the film of the frame being
// rendered and, for each of the two frames in the output queue, its image and EXR channels.
double frame_memory_bytes(const scenes::OutputSpec& out) {
  double channels = 4.0;
  for (const std::string& a : out.aovs) channels += a == "normal" || a == "albedo" ? 3.0 : a == "id" ? 2.0 : 1.0;  // id: object, material
  return static_cast<double>(out.width) * out.height * channels * sizeof(float) * 5.0;
}

// A resolution and AOV set whose frames cannot fit in this machine's memory is an input error
// before anything renders (instead of an allocation failure or the OOM killer mid-sequence).
void check_frame_memory(const scenes::Shot& shot) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;
  const double have = static_cast<double>(pages) * static_cast<double>(page), need = frame_memory_bytes(shot.output);
  if (need <= 0.8 * have) return;
  char text[200];
  std::snprintf(text, sizeof text, "%dx%d frames with %zu AOVs need about %.1f GB while rendering; this machine has %.1f GB",
                shot.output.width, shot.output.height, shot.output.aovs.size(), need / 1e9, have / 1e9);
  throw scenes::InputError(shot.source, "/output/resolution", text);
}

}  // namespace

RenderJob prepare_job(const RenderOptions& opt) {
  embree_device_config(0, opt.device);  // a bad --embree-config is an input error before anything loads
  ShotInput in = read_shot_input(opt.shot);
  load_scene(in);
  scenes::Shot& shot = in.shot;
  if (opt.out_dir) shot.output.dir = *opt.out_dir;
  if (opt.frames) shot.output.frames = opt.frames;
  if (opt.resolution) {
    std::tie(shot.output.width, shot.output.height) = *opt.resolution;
    shot.camera.aspect = static_cast<double>(shot.output.width) / shot.output.height;  // compose's screen positions
    scenes::check_toric_arc(shot);  // the screen's alpha depends on the aspect
  }
  if (opt.spp) shot.output.spp = *opt.spp;
  if (opt.fps) shot.output.fps = *opt.fps;
  if (opt.aovs) shot.output.aovs = scenes::parse_aov_names(*opt.aovs, "--aovs", "");
  if (opt.integrator) {
    integrator_named(*opt.integrator, "--integrator");  // checks the name
    shot.output.integrator = *opt.integrator;
  }
  const DeviceOptions device = effective_device(opt.device, shot.output.portable);
  shot.output.portable = device.portable;
  apply_scene_camera(in);  // after the fps override: an animated glTF camera is sampled at the frame times
  scenes::check_frame_budget(shot);  // again: --fps and --frames may have changed it
  check_frame_memory(shot);
  RenderJob job{.source = in.source, .shot = std::move(in.shot), .desc = std::move(*in.desc), .animator = std::move(in.animator),
                .hash = {}, .device = device};
  job.desc.motion_steps = job.shot.geometry_steps();
  job.hash = shot_hash(job.source, job.shot);
  return job;
}

FrameRenderer::FrameRenderer(RenderJob& job, int threads, int tile_size)
    : job_(job), scene_(std::move(job.desc), embree_device_config(threads, job.device)), rig_(job.shot.camera) {
  const scenes::OutputSpec& out = job.shot.output;
  settings_.integrator = integrator_named(out.integrator, job.shot.source, "/output/integrator");
  settings_.spp = out.spp;
  settings_.max_bounces = out.max_bounces;
  settings_.tile_size = tile_size;
  for (const std::string& a : out.aovs) {
    settings_.aovs.depth |= a == "depth";
    settings_.aovs.normal |= a == "normal";
    settings_.aovs.albedo |= a == "albedo";
    settings_.aovs.id |= a == "id";
  }
}

RenderedFrame FrameRenderer::render(int frame) {
  const scenes::OutputSpec& out = job_.shot.output;
  RenderedFrame r;
  r.frame = frame;
  r.time = job_.shot.frame_time(frame);
  if (job_.animator.animated()) r.update = job_.animator.apply(r.time, scene_, job_.shot.step_times(frame));
  const animation::Pose pose = rig_.pose(r.time);
  const renderer::Camera camera = scenes::shot_camera(job_.shot, pose);
  r.camera_from_world = camera.camera_from_world();
  r.ndc_from_world = camera.ndc_from_world();
  renderer::RenderSettings s = settings_;
  s.frame = static_cast<std::uint32_t>(frame);
  s.camera_at = scenes::shutter_camera(job_.shot, rig_, frame, out.width, out.height);
  const auto t0 = std::chrono::steady_clock::now();
  r.image = renderer::render_frame(scene_, camera, s, &r.stats);
  r.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.samples = static_cast<std::uint64_t>(out.width) * static_cast<std::uint64_t>(out.height) * static_cast<std::uint64_t>(out.spp);
  return r;
}

PathCheck FrameRenderer::check_path(int first, int last) { return app::check_path(rig_, job_.shot, first, last, scene_, job_.animator); }

void FrameRenderer::write(const RenderedFrame& r, const std::filesystem::path& path, const renderer::FramePixels* pixels) const {
  const renderer::ExrMetadata meta{.world_to_camera = r.camera_from_world, .world_to_ndc = r.ndc_from_world, .fps = job_.shot.output.fps, .frame = r.frame};
  if (pixels) renderer::write_exr(path, *pixels, meta);
  else renderer::write_exr(path, r.image, meta);
}

}  // namespace app
