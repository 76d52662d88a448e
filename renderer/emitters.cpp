#include "renderer/emitters.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace renderer {

float Emitters::weight_per_area(const Material& m) const {
  float w = luminance(m.emissive);
  if (!(w > 0.0f) || !std::isfinite(w)) return 0.0f;
  const TextureRef& ref = m.emissive_map;
  if (ref.texture >= 0 && static_cast<std::size_t>(ref.texture) < desc_.textures.size()) {
    const Texture& t = desc_.textures[static_cast<std::size_t>(ref.texture)];
    if (!t.empty()) w *= luminance(glm::vec3(t.sample(glm::vec2(0.5f), 1e9f)));  // the 1x1 level: the mean
  }
  return w > 0.0f && std::isfinite(w) ? w : 0.0f;
}

Emitters::Emitters(const SceneDesc& desc) : desc_(desc), density_(desc.materials.size(), 0.0f) {
  std::vector<float> weight(desc.materials.size());
  for (std::size_t i = 0; i < desc.materials.size(); ++i) weight[i] = weight_per_area(desc.materials[i]);
  double total = 0.0;
  auto add = [&](std::uint32_t mesh, std::uint32_t instance) {
    const Mesh& m = desc.meshes[mesh];
    if (m.kind != Mesh::Kind::kTriangles || m.material >= weight.size() || !(weight[m.material] > 0.0f)) return;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      const Tri tri{mesh, t, instance};
      glm::vec3 v[3];
      vertices(tri, nullptr, v);
      const double area = 0.5 * glm::length(glm::dvec3(glm::cross(v[1] - v[0], v[2] - v[0])));
      if (!(area > 0.0) || !std::isfinite(area)) continue;
      total += area * weight[m.material];
      tris_.push_back(tri);
      cdf_.push_back(total);
    }
  };
  for (std::uint32_t i = 0; i < desc.meshes.size(); ++i) {
    if (!desc.meshes[i].prototype) add(i, kNoHit);
  }
  for (std::uint32_t k = 0; k < desc.instances.size(); ++k) {
    if (desc.instances[k].mesh < desc.meshes.size()) add(desc.instances[k].mesh, k);
  }
  if (!(total > 0.0) || !std::isfinite(total)) {
    tris_.clear();
    cdf_.clear();
    return;
  }
  for (std::size_t i = 0; i < weight.size(); ++i) density_[i] = static_cast<float>(weight[i] / total);
}

void Emitters::vertices(const Tri& t, const float* time, glm::vec3 v[3]) const {
  const Mesh& m = desc_.meshes[t.mesh];
  const glm::uvec3 tri = m.triangles[t.prim];
  const std::uint32_t idx[3] = {tri.x, tri.y, tri.z};
  const bool stepped = time && m.step_positions.size() >= 2;  // motion steps (else the frame-time positions, no call)
  for (int k = 0; k < 3; ++k) v[k] = stepped ? mesh_position(m, idx[k], *time) : m.positions[idx[k]];
  if (t.instance == kNoHit) return;
  const Instance& inst = desc_.instances[t.instance];
  const glm::mat4 to_world = time ? instance_transform(inst, *time) : inst.transform;
  for (int k = 0; k < 3; ++k) v[k] = glm::vec3(to_world * glm::vec4(v[k], 1.0f));
}

EmitterSample Emitters::sample(const glm::vec3& from, float time, float u_select, float u1, float u2) const {
  EmitterSample out;
  if (tris_.empty()) return out;
  const double target = static_cast<double>(u_select) * cdf_.back();
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), target);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - cdf_.begin()), tris_.size() - 1);
  const Tri& t = tris_[i];
  // The triangle at the ray's time (motion blur); its probability is that of the frame time.
  glm::vec3 v[3];
  vertices(t, &time, v);
  const bool instanced = t.instance != kNoHit;
  const double pmf = (cdf_[i] - (i > 0 ? cdf_[i - 1] : 0.0)) / cdf_.back();
  const float su = std::sqrt(u1), b1 = 1.0f - su, b2 = u2 * su, b0 = 1.0f - b1 - b2;
  const glm::vec3 q = b0 * v[0] + b1 * v[1] + b2 * v[2];
  const glm::vec3 cross = glm::cross(v[1] - v[0], v[2] - v[0]);
  const float area = 0.5f * glm::length(cross);
  const glm::vec3 to = q - from;
  const float dist2 = glm::dot(to, to);
  if (!(area > 0.0f) || !(dist2 > 0.0f)) return out;
  const float dist = std::sqrt(dist2);
  const glm::vec3 wi = to / dist, n = cross / (2.0f * area);
  const float cos_l = std::abs(glm::dot(n, wi));
  if (!(cos_l > 1e-6f)) return out;
  // The shadow ray ends at q lifted towards `from` by q's own error bound (shading.h).
  const glm::vec3 side = glm::dot(n, wi) < 0.0f ? n : -n;
  glm::vec3 err = barycentric_error(v[0], v[1], v[2], b0, b1, b2);
  if (instanced) err *= 2.0f;  // the instance transform's rounding, as much again
  const glm::vec3 end = offset_origin(q, side, err);
  out.wi = wi;
  out.tfar = std::max(glm::dot(end - from, wi), 0.0f);
  RayHit r{};
  r.ray.origin = from;
  r.ray.direction = wi;
  r.ray.tfar = dist;
  r.ray.time = time;
  r.hit.prim_id = t.prim;
  r.hit.uv = glm::vec2(b1, b2);
  r.hit.geom_id = t.instance == kNoHit ? t.mesh : 0;
  r.hit.inst_id = t.instance == kNoHit ? kNoHit : static_cast<std::uint32_t>(desc_.meshes.size() + t.instance);
  out.radiance = emitted_radiance(desc_, r);
  out.pdf = static_cast<float>(pmf / static_cast<double>(area)) * dist2 / cos_l;
  return out;
}

float Emitters::pdf(const SurfacePoint& hit, const glm::vec3& dir, float distance) const {
  if (tris_.empty() || !hit.mesh || hit.mesh->kind != Mesh::Kind::kTriangles || hit.mesh->material >= density_.size()) return 0.0f;
  const float density = density_[hit.mesh->material];
  const float cos_l = std::abs(glm::dot(hit.ng, dir));
  if (!(density > 0.0f) || !(cos_l > 1e-6f)) return 0.0f;
  return density * distance * distance / cos_l;
}

}  // namespace renderer
