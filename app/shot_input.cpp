#include "app/shot_input.h"

#include "scenes/error.h"

#include <cstdio>
#include <thread>

namespace app {
namespace {

void print_warnings(const std::vector<std::string>& warnings, const std::string& prefix) {
  for (const std::string& w : warnings) std::fprintf(stderr, "flythrough: warning: %s%s\n", prefix.c_str(), w.c_str());
}

}  // namespace

ShotInput read_shot_input(const std::optional<std::filesystem::path>& file) {
  ShotInput in;
  in.source = file;
  in.model = file && scenes::is_gltf_file(*file);
  if (!in.model) {
    in.shot = file ? scenes::load_shot(*file) : scenes::default_shot();
    return in;
  }
  // Just show me my model: load it once, frame it from its bounds.
  scenes::GltfScene g = scenes::load_gltf(*file);
  print_warnings(g.warnings, file->string() + ": ");
  in.shot = scenes::model_shot(*file, g.bounds_min, g.bounds_max);
  in.animator = scenes::SceneAnimator(g.desc, g.motion, g.cameras);
  in.animator.mark_dynamic(g.desc);
  in.desc = std::move(g.desc);
  return in;
}

void load_scene(ShotInput& in) {
  if (in.desc) return;
  std::vector<std::string> warnings;
  in.desc = scenes::load_scene(in.shot.scene, &in.cameras, &warnings, &in.animator);
  if (!in.shot.deform.empty()) print_warnings(in.animator.set_deformers(in.shot.deform, *in.desc, in.shot.source), "");
  print_warnings(warnings, "");
}

void apply_scene_camera(ShotInput& in) {
  if (in.model || !in.shot.scene.use_camera) return;
  load_scene(in);
  scenes::use_scene_camera(in.shot, in.cameras, &in.animator);
}

renderer::Integrator integrator_named(const std::string& name, const std::string& file, const std::string& where) {
  if (name == "preview") return renderer::Integrator::kPreview;
  if (name == "direct") return renderer::Integrator::kDirect;
  if (name == "path") return renderer::Integrator::kPath;
  throw scenes::InputError(file, where, "unknown integrator \"" + name + "\"; expected \"preview\", \"direct\" or \"path\"");
}

ThreadLimit::ThreadLimit(int threads) {
  if (threads > 0) control_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  threads_ = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace app
