#include "app/render_job.h"

#include "app/shot_hash.h"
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

renderer::Integrator integrator_of(const std::string& name) {
  return name == "preview" ? renderer::Integrator::kPreview
         : name == "path"  ? renderer::Integrator::kPath
                           : renderer::Integrator::kDirect;
}

// What one frame holds in memory at the worst moment, roughly: the film of the frame being
// rendered and, for each of the two frames in the output queue, its image and EXR channels.
double frame_memory_bytes(const scenes::OutputSpec& out) {
  double channels = 4.0;
  for (const std::string& a : out.aovs) channels += a == "normal" || a == "albedo" ? 3.0 : 1.0;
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
  RenderJob job;
  job.source = opt.shot;
  scenes::Shot& shot = job.shot;
  std::vector<scenes::GltfCamera> cameras;
  if (opt.shot && scenes::is_gltf_file(*opt.shot)) {
    // Just show me my model: load it once, frame it from its bounds.
    scenes::GltfScene g = scenes::load_gltf(*opt.shot);
    for (const std::string& w : g.warnings) std::fprintf(stderr, "flythrough: warning: %s: %s\n", opt.shot->c_str(), w.c_str());
    shot = scenes::model_shot(*opt.shot, g.bounds_min, g.bounds_max);
    job.animator = scenes::SceneAnimator(g.desc, g.motion, g.cameras);
    job.animator.mark_dynamic(g.desc);
    job.desc = std::move(g.desc);
  } else {
    shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
    std::vector<std::string> warnings;
    job.desc = scenes::load_scene(shot.scene, &cameras, &warnings, &job.animator);
    if (!shot.deform.empty()) {
      for (const std::string& w : job.animator.set_deformers(shot.deform, job.desc, shot.source)) std::fprintf(stderr, "flythrough: warning: %s\n", w.c_str());
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "flythrough: warning: %s\n", w.c_str());
  }
  if (opt.out_dir) shot.output.dir = *opt.out_dir;
  if (opt.frames) shot.output.frames = opt.frames;
  if (opt.resolution) std::tie(shot.output.width, shot.output.height) = *opt.resolution;
  if (opt.spp) shot.output.spp = *opt.spp;
  if (opt.fps) shot.output.fps = *opt.fps;
  if (opt.aovs) {
    std::string error;
    if (!scenes::parse_aov_names(*opt.aovs, shot.output.aovs, error)) throw scenes::InputError("--aovs", "", error);
  }
  if (opt.integrator) {
    if (*opt.integrator != "direct" && *opt.integrator != "preview" && *opt.integrator != "path") {
      throw scenes::InputError("--integrator", "", "unknown integrator \"" + *opt.integrator + "\"; expected \"preview\", \"direct\" or \"path\"");
    }
    shot.output.integrator = *opt.integrator;
  }
  job.device = effective_device(opt.device, shot.output.portable);
  shot.output.portable = job.device.portable;
  // After the fps override: an animated glTF camera is sampled at the frame times.
  if (!(opt.shot && scenes::is_gltf_file(*opt.shot))) scenes::use_scene_camera(shot, cameras, &job.animator);
  job.desc.motion_steps = shot.geometry_steps();
  scenes::check_frame_budget(shot);  // again: --fps and --frames may have changed it
  check_frame_memory(shot);
  job.hash = shot_hash(job.source, shot);
  return job;
}

FrameRenderer::FrameRenderer(RenderJob& job, int threads, int tile_size)
    : job_(job), scene_(std::move(job.desc), embree_device_config(threads, job.device)), rig_(job.shot.camera) {
  const scenes::OutputSpec& out = job.shot.output;
  settings_.integrator = integrator_of(out.integrator);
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

void FrameRenderer::write(const RenderedFrame& r, const std::filesystem::path& path, const renderer::FramePixels* pixels) const {
  const renderer::ExrMetadata meta{.world_to_camera = r.camera_from_world, .world_to_ndc = r.ndc_from_world, .fps = job_.shot.output.fps, .frame = r.frame};
  if (pixels) renderer::write_exr(path, *pixels, meta);
  else renderer::write_exr(path, r.image, meta);
}

}  // namespace app
