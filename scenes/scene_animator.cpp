#include "scenes/scene_animator.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace scenes {
namespace {

GltfCamera camera_from(const GltfCamera& rest, const glm::dmat4& world) {
  GltfCamera c = rest;
  c.position = glm::dvec3(world[3]);
  const glm::dmat3 rot(glm::normalize(glm::dvec3(world[0])), glm::normalize(glm::dvec3(world[1])), glm::normalize(glm::dvec3(world[2])));
  c.orientation = glm::normalize(glm::quat_cast(rot));
  return c;
}

}  // namespace

SceneAnimator::SceneAnimator(const renderer::SceneDesc& rest, GltfMotion motion, std::vector<GltfCamera> cameras) : rest_lights_(rest.lights) {
  add_file(std::move(motion), std::move(cameras), 0, 0, 0);
}

void SceneAnimator::add_file(GltfMotion motion, std::vector<GltfCamera> cameras, std::uint32_t mesh_base, std::uint32_t instance_base,
                             std::uint32_t light_base) {
  for (GltfMotion::Binding& b : motion.instances) b.index += instance_base;
  for (GltfMotion::Binding& b : motion.lights) b.index += light_base;
  for (GltfMotion::Morph& m : motion.morphs) m.mesh += mesh_base;
  parts_.push_back({std::move(motion), std::move(cameras)});
}

bool SceneAnimator::animated() const {
  for (const Part& p : parts_)
    if (p.motion.animated()) return true;
  return false;
}

std::vector<std::string> SceneAnimator::animation_names() const {
  std::vector<std::string> out;
  for (const Part& p : parts_) out.insert(out.end(), p.motion.animations.begin(), p.motion.animations.end());
  return out;
}

bool SceneAnimator::camera_animated(const std::string& name) const {
  for (const Part& p : parts_)
    for (const GltfMotion::Binding& b : p.motion.cameras)
      if (b.index < p.cameras.size() && p.cameras[b.index].name == name) return true;
  return false;
}

void SceneAnimator::mark_dynamic(renderer::SceneDesc& desc) const {
  for (const Part& p : parts_) {
    for (const GltfMotion::Binding& b : p.motion.instances) {
      if (b.index < desc.instances.size()) desc.instances[b.index].dynamic = true;
    }
    for (const GltfMotion::Morph& m : p.motion.morphs) {
      if (m.mesh < desc.meshes.size()) desc.meshes[m.mesh].dynamic = true;
    }
  }
}

SceneAnimator::State SceneAnimator::state_at(double t) const {
  State s;
  for (const Part& p : parts_) {
    if (p.motion.animated()) add_state(p.motion, t, s);
  }
  return s;
}

void SceneAnimator::add_state(const GltfMotion& motion_, double t, State& s) const {
  std::vector<std::vector<double>> weights;
  const std::vector<glm::dmat4> world = motion_.world_transforms(t, &weights);
  for (const GltfMotion::Binding& b : motion_.instances) {
    if (b.node >= 0 && static_cast<std::size_t>(b.node) < world.size()) s.instances.emplace_back(b.index, glm::mat4(world[static_cast<std::size_t>(b.node)]));
  }
  for (const GltfMotion::Morph& m : motion_.morphs) {
    State::Vertices v;
    v.mesh = m.mesh;
    v.positions = m.base_positions;
    v.normals = m.base_normals;
    const std::vector<double>& w = weights[static_cast<std::size_t>(m.node)];
    for (std::size_t i = 0; i < w.size() && i < m.position_deltas.size(); ++i) {
      const auto wi = static_cast<float>(w[i]);
      if (wi == 0.0f) continue;
      for (std::size_t k = 0; k < m.position_deltas[i].size() && k < v.positions.size(); ++k) v.positions[k] += wi * m.position_deltas[i][k];
      for (std::size_t k = 0; k < m.normal_deltas[i].size() && k < v.normals.size(); ++k) v.normals[k] += wi * m.normal_deltas[i][k];
    }
    for (glm::vec3& n : v.normals) {
      const float l = glm::length(n);
      n = l > 0.0f ? n / l : glm::vec3(0.0f);
    }
    s.meshes.push_back(std::move(v));
  }
  if (!motion_.lights.empty()) {
    if (!s.lights_changed) s.lights = rest_lights_;
    for (const GltfMotion::Binding& b : motion_.lights) {
      if (b.index >= s.lights.size()) continue;
      const glm::dmat4& m = world[static_cast<std::size_t>(b.node)];
      s.lights[b.index].position = glm::vec3(m[3]);
      s.lights[b.index].direction = glm::vec3(glm::normalize(glm::dvec3(m * glm::dvec4(0.0, 0.0, -1.0, 0.0))));
    }
    s.lights_changed = true;
  }
}

void SceneAnimator::evaluate(double t, renderer::SceneDesc& desc) const {
  State s = state_at(t);
  for (const auto& [k, m] : s.instances) {
    if (k < desc.instances.size()) desc.instances[k].transform = m;
  }
  for (State::Vertices& v : s.meshes) {
    if (v.mesh >= desc.meshes.size()) continue;
    desc.meshes[v.mesh].positions = std::move(v.positions);
    if (!v.normals.empty()) desc.meshes[v.mesh].normals = std::move(v.normals);
  }
  if (s.lights_changed) desc.lights = s.lights;
}

renderer::UpdateStats SceneAnimator::apply(double t, renderer::RayScene& scene) const {
  const State s = state_at(t);
  for (const auto& [k, m] : s.instances) scene.set_instance_transform(k, m);
  for (const State::Vertices& v : s.meshes) scene.set_mesh_vertices(v.mesh, v.positions, v.normals);
  if (s.lights_changed) scene.set_lights(s.lights);
  return scene.commit();
}

std::optional<GltfCamera> SceneAnimator::camera(const std::string& name, double t) const {
  for (const Part& p : parts_) {
    for (std::size_t i = 0; i < p.cameras.size(); ++i) {
      if (p.cameras[i].name != name) continue;
      for (const GltfMotion::Binding& b : p.motion.cameras) {
        if (b.index == i) return camera_from(p.cameras[i], p.motion.world_transforms(t)[static_cast<std::size_t>(b.node)]);
      }
      return p.cameras[i];
    }
  }
  return std::nullopt;
}

}  // namespace scenes
