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

SceneAnimator::SceneAnimator(const renderer::SceneDesc& rest, GltfMotion motion, std::vector<GltfCamera> cameras)
    : motion_(std::move(motion)), rest_lights_(rest.lights), cameras_(std::move(cameras)) {}

void SceneAnimator::mark_dynamic(renderer::SceneDesc& desc) const {
  for (const GltfMotion::Binding& b : motion_.instances) {
    if (b.index < desc.instances.size()) desc.instances[b.index].dynamic = true;
  }
  for (const GltfMotion::Morph& m : motion_.morphs) {
    if (m.mesh < desc.meshes.size()) desc.meshes[m.mesh].dynamic = true;
  }
}

SceneAnimator::State SceneAnimator::state_at(double t) const {
  State s;
  if (!motion_.animated()) return s;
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
    s.lights = rest_lights_;
    for (const GltfMotion::Binding& b : motion_.lights) {
      if (b.index >= s.lights.size()) continue;
      const glm::dmat4& m = world[static_cast<std::size_t>(b.node)];
      s.lights[b.index].position = glm::vec3(m[3]);
      s.lights[b.index].direction = glm::vec3(glm::normalize(glm::dvec3(m * glm::dvec4(0.0, 0.0, -1.0, 0.0))));
    }
    s.lights_changed = true;
  }
  return s;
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
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    if (cameras_[i].name != name) continue;
    for (const GltfMotion::Binding& b : motion_.cameras) {
      if (b.index == i) return camera_from(cameras_[i], motion_.world_transforms(t)[static_cast<std::size_t>(b.node)]);
    }
    return cameras_[i];
  }
  return std::nullopt;
}

}  // namespace scenes
