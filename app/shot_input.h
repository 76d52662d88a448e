// app/shot_input.h: the one way every command reads what it renders or flies — a shot file, a
// .gltf/.glb model (flown once around, framed from its bounds), or the built-in default shot —
// and the helpers every command shares (integrator names, the thread limit).
//
//   app::ShotInput in = app::read_shot_input(options.shot);   // the shot; a model's scene too
//   app::load_scene(in);                                      // a shot file's scene (once)
//   app::apply_scene_camera(in);                              // scene.use_camera, if any
//   renderer::RayScene scene(*in.desc, config);
//
// Loader warnings go to stderr as "flythrough: warning: ...", once each. Throws
// scenes::InputError for bad input (the file, JSON pointer or glTF element named).
#pragma once

#include "renderer/integrator.h"
#include "renderer/scene_desc.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"

#include <tbb/global_control.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace app {

struct ShotInput {
  std::optional<std::filesystem::path> source;  // the shot or model file; nullopt: default shot
  bool model = false;                           // source is a .gltf/.glb model
  scenes::Shot shot;
  std::optional<renderer::SceneDesc> desc;      // rest state; set once the scene is loaded
  scenes::SceneAnimator animator;               // what moves (glTF animations, deformers)
  std::vector<scenes::GltfCamera> cameras;      // the scene's cameras (shot files only)
};

// Reads `file` (nullopt: the default shot). A model is loaded whole (scene, animation, the
// shot that flies around it); a shot file's scene is left for load_scene, so that commands
// can check their own options against the shot first.
ShotInput read_shot_input(const std::optional<std::filesystem::path>& file);

// Loads the shot's scene and its deformers, printing their warnings; does nothing when the
// scene is loaded already (models, or a second call).
void load_scene(ShotInput& in);

// scene.use_camera: replaces the shot's camera by the named glTF camera, loading the scene
// first. Nothing for models or shots without use_camera. Call after changing output.fps: an
// animated camera is sampled at the frame times.
void apply_scene_camera(ShotInput& in);

// "preview", "direct" or "path" as the renderer's enum; any other name is a scenes::InputError
// naming `file` and `where` (e.g. "--integrator", or a shot file and "/output/integrator").
renderer::Integrator integrator_named(const std::string& name, const std::string& file, const std::string& where = "");

// Caps TBB's parallelism for the lifetime of the object: at most `threads` workers when
// threads > 0; every hardware thread when threads is 0.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  // The number of threads work runs on under this limit (threads, or the hardware's).
  int threads() const { return threads_; }

 private:
  std::optional<tbb::global_control> control_;
  int threads_ = 1;
};

}  // namespace app
