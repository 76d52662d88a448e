// scenes/scene_animator.h: the scene at time t, for rendering (RayScene updates) and export.
//
//   scenes::GltfScene g = scenes::load_gltf(file);
//   scenes::SceneAnimator anim(g.desc, g.motion, g.cameras);
//   anim.mark_dynamic(g.desc);                 // before building the RayScene
//   renderer::RayScene scene(g.desc);
//   renderer::UpdateStats u = anim.apply(shot.frame_time(f), scene);   // every frame
//
// What changes per frame: instance transforms of animated nodes, the vertices of meshes whose
// morph weights are animated (base + sum_i w_i delta_i; normals likewise, then normalised;
// tangents keep their rest values), skinned meshes whose joints move (morph, then linear
// blend skinning of positions, normals and tangents: animation/skinning.h), the positions and directions of lights on animated nodes,
// and animated cameras (camera()). Everything else is never touched. Evaluation is a pure
// function of t: rendering frames in any order or process gives the same scene.
#pragma once

#include "renderer/ray_scene.h"
#include "renderer/scene_desc.h"
#include "scenes/gltf_loader.h"
#include "scenes/deform_parse.h"
#include "scenes/gltf_motion.h"

#include <memory>
#include <span>
#include <optional>
#include <string>
#include <vector>

namespace scenes {

class SceneAnimator {
 public:
  SceneAnimator() = default;
  // rest: the scene as loaded; motion and cameras from the same load (indices refer to rest).
  SceneAnimator(const renderer::SceneDesc& rest, GltfMotion motion, std::vector<GltfCamera> cameras);
  // Adds one file of a composed scene: its motion's mesh, instance and light indices are shifted
  // by the bases (where its parts start in the composed SceneDesc); `lights` is the composed
  // scene's rest lights (call again with the final list after the last file).
  void add_file(GltfMotion motion, std::vector<GltfCamera> cameras, std::uint32_t mesh_base, std::uint32_t instance_base,
                std::uint32_t light_base);
  void set_rest_lights(const std::vector<renderer::Light>& lights) { rest_lights_ = lights; }

  bool animated() const;  // anything changes over time (glTF animation or deformers)
  // Names of the animations that play (all files).
  std::vector<std::string> animation_names() const;
  // Whether the camera named `name` is on an animated node.
  bool camera_animated(const std::string& name) const;
  // Marks the meshes and instances that change as dynamic (Mesh::dynamic, Instance::dynamic).
  void mark_dynamic(renderer::SceneDesc& desc) const;
  // Writes the state at time t into `desc` (a copy of rest, e.g. for export).
  void evaluate(double t, renderer::SceneDesc& desc) const;
  // Sends the state at time t to `scene` (built from mark_dynamic'ed rest) and commits it.
  // Motion blur: with step_times (one per SceneDesc::motion_steps of the scene, e.g.
  // Shot::step_times), the states at those times also go to the scene as its time steps
  // (RayScene::set_instance_motion / set_mesh_motion), so moving geometry blurs; lights keep
  // their state at t.
  renderer::UpdateStats apply(double t, renderer::RayScene& scene, std::span<const double> step_times = {}) const;
  // The shot's `deform` entries (scenes/deform_parse.h), resolved against `rest`: targets are
  // meshes baked in world space matching by mesh name, its prefix before "/primitive", or node
  // name ("*": every baked mesh). Each entry's default box is its target's rest world bounds
  // (all matched meshes together; with "box": "per-node", each node's own meshes).
  // Per mesh: blends first (base + sum_j w_j(t) target_j, the affine combination with weights
  // summing to 1 with the base), then the deformers in list order, normals by the cofactor of
  // the Jacobian (animation/deform.h). Meshes whose entries are all constant in time are
  // deformed once here and stay static; the others are marked dynamic in `rest` (updated
  // every frame).
  // Throws InputError (file, /deform/i/target or /shapes) for unknown targets, instanced or
  // animated targets, and morph indices the mesh does not have. Returns warnings (e.g. "*"
  // passing over instanced meshes).
  std::vector<std::string> set_deformers(const std::vector<DeformEntry>& entries, renderer::SceneDesc& rest, const std::string& file);
  std::size_t deformed_meshes() const { return deformed_.size(); }

  // The file's camera `name` at time t (its rest pose when it is not animated).
  std::optional<GltfCamera> camera(const std::string& name, double t) const;

 private:
  struct State {
    std::vector<std::pair<std::size_t, glm::mat4>> instances;
    struct Vertices {
      std::size_t mesh = 0;
      std::vector<glm::vec3> positions, normals;
      std::vector<glm::vec4> tangents;  // skinned meshes only (others keep their rest tangents)
    };
    std::vector<Vertices> meshes;
    std::vector<renderer::Light> lights;
    bool lights_changed = false;
  };
  struct Deformed {
    std::size_t mesh = 0;
    std::vector<std::size_t> entries;  // into entries_, in order
    std::vector<animation::Box> boxes;  // each entry's box for this mesh
    std::vector<glm::vec3> rest_positions, rest_normals;
    std::shared_ptr<const GltfMotion::Morph> morph;  // for blends (a copy of the mesh's targets)
  };
  State state_at(double t) const;
  void send_time_steps(std::span<const double> step_times, renderer::RayScene& scene) const;
  // d's mesh at t: its rest vertices (or `input`, the mesh as skinned at t) deformed.
  State::Vertices deform_at(const Deformed& d, double t, const State::Vertices* input) const;
  State::Vertices pose(const GltfMotion::Skin& k, const std::vector<glm::dmat4>& world, const std::vector<std::vector<double>>& weights) const;
  void add_state(const GltfMotion& motion, double t, State& s) const;

  struct Part {
    GltfMotion motion;  // indices already shifted to the composed scene
    std::vector<GltfCamera> cameras;
  };
  std::vector<Part> parts_;
  std::vector<DeformEntry> entries_;
  std::vector<Deformed> deformed_;
  std::vector<renderer::Light> rest_lights_;
};

}  // namespace scenes
