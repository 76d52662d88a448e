#include "scenes/scene_animator.h"

#include "scenes/error.h"

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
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
  for (GltfMotion::Skin& k : motion.skins) k.mesh += mesh_base;
  parts_.push_back({std::move(motion), std::move(cameras)});
}

bool SceneAnimator::animated() const {
  if (!deformed_.empty()) return true;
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
      if (m.animated && m.mesh < desc.meshes.size()) desc.meshes[m.mesh].dynamic = true;
    }
    for (const GltfMotion::Skin& k : p.motion.skins) {
      if (k.animated && k.mesh < desc.meshes.size()) desc.meshes[k.mesh].dynamic = true;
    }
  }
  for (const Deformed& d : deformed_) {
    if (d.mesh < desc.meshes.size()) desc.meshes[d.mesh].dynamic = true;
  }
}

SceneAnimator::State SceneAnimator::state_at(double t) const {
  State s;
  for (const Part& p : parts_) {
    if (p.motion.animated()) add_state(p.motion, t, s);
  }
  for (const Deformed& d : deformed_) {
    // Deformers apply after skinning: a skinned mesh's posed vertices are their input.
    auto posed = std::find_if(s.meshes.begin(), s.meshes.end(), [&](const State::Vertices& v) { return v.mesh == d.mesh; });
    if (posed != s.meshes.end()) *posed = deform_at(d, t, &*posed);
    else s.meshes.push_back(deform_at(d, t, nullptr));
  }
  return s;
}

namespace {

bool matches(const renderer::Mesh& m, const std::string& target) {
  if (target == "*") return true;
  if (m.name == target || m.node == target) return true;
  return m.name.size() > target.size() && m.name.compare(0, target.size(), target) == 0 && m.name[target.size()] == '/';
}

// Per rest mesh, from the files' motion: its static morph targets (for blends) and its skin.
struct RestMotion {
  std::vector<const GltfMotion::Morph*> morph_of{};
  std::vector<char> skinned{};  // 1 posed by a skin at rest, 2 by an animated one

  explicit RestMotion(std::size_t meshes) : morph_of(meshes, nullptr), skinned(meshes, 0) {}
  void add(const GltfMotion& motion) {
    for (const GltfMotion::Morph& m : motion.morphs)
      if (!m.animated && m.mesh < morph_of.size()) morph_of[m.mesh] = &m;
    for (const GltfMotion::Skin& k : motion.skins)
      if (k.mesh < skinned.size()) skinned[k.mesh] = k.animated ? 2 : 1;
  }
};

using MeshBoxes = std::map<std::pair<std::size_t, std::size_t>, animation::Box>;  // (entry, mesh) -> box

// Why entry d matched no mesh it can deform: points or lines, instanced or animated meshes, or no such name.
[[noreturn]] void throw_no_target(const DeformEntry& d, const renderer::SceneDesc& rest, bool strands, bool instanced,
                                  const std::string& file) {
  if (strands && d.target != "*") {
    throw InputError(file, d.where + "/target",
                     "\"" + d.target + "\" draws points or lines; deformers and blends apply to triangle meshes");
  }
  if (instanced) {
    throw InputError(file, d.where + "/target",
                     "\"" + d.target + "\" is an instanced or animated mesh; deformers and blends apply to meshes baked in world "
                     "space (static nodes used once)");
  }
  std::string names;
  std::size_t listed = 0;
  for (const renderer::Mesh& m : rest.meshes) {
    if (m.prototype || listed >= 12) continue;
    names += (names.empty() ? "" : ", ") + m.name + (m.node.empty() ? "" : " (node " + m.node + ")");
    ++listed;
  }
  throw InputError(file, d.where + "/target",
                   "no node or mesh named \"" + d.target + "\"; the scene has: " + (names.empty() ? "none" : names));
}

// The triangle meshes baked in world space that entry d targets, in mesh order; a warning when "*"
// passes over instanced or animated meshes. Throws when there are none.
std::vector<std::size_t> target_meshes(const DeformEntry& d, const renderer::SceneDesc& rest, const std::vector<char>& skinned,
                                       const std::string& file, std::vector<std::string>& warnings) {
  std::vector<std::size_t> hit;
  bool instanced = false, strands = false;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < rest.meshes.size(); ++i) {
    if (!matches(rest.meshes[i], d.target)) continue;
    if (rest.meshes[i].kind != renderer::Mesh::Kind::kTriangles) {
      strands = true;
      continue;
    }
    if (rest.meshes[i].prototype || (rest.meshes[i].dynamic && !skinned[i])) {
      instanced |= d.target != "*";
      ++skipped;
      continue;
    }
    hit.push_back(i);
  }
  if (d.target == "*" && skipped > 0) {
    warnings.push_back(file + ": " + d.where + ": \"*\" leaves " + std::to_string(skipped) +
                       " instanced or animated mesh(es) undeformed (deformers apply to meshes baked in world space)");
  }
  if (hit.empty()) throw_no_target(d, rest, strands, instanced, file);
  return hit;
}

// A blend's meshes: not skinned, and with every shape it names among their morph targets.
void check_blend(const DeformEntry& d, const std::vector<std::size_t>& hit, const renderer::SceneDesc& rest,
                 const RestMotion& motion, const std::string& file) {
  for (std::size_t i : hit) {
    if (motion.skinned[i]) {
      throw InputError(file, d.where + "/target", "mesh \"" + rest.meshes[i].name + "\" is skinned; blend its morph targets "
                                                  "through the glTF file's weights (deformers do apply after skinning)");
    }
    const GltfMotion::Morph* m = motion.morph_of[i];
    int max_shape = -1;
    for (int sh : d.shapes) max_shape = std::max(max_shape, sh);
    if (!m || static_cast<int>(m->position_deltas.size()) <= max_shape) {
      throw InputError(file, d.where + "/shapes",
                       "mesh \"" + rest.meshes[i].name + "\" has " + std::to_string(m ? m->position_deltas.size() : 0) +
                           " morph targets; shape " + std::to_string(max_shape) + " does not exist");
    }
  }
}

// The box: given, or the target's world bounds at rest (all its meshes together, or with
// "per-node" each node's own meshes).
void set_boxes(std::size_t e, const DeformEntry& d, const std::vector<std::size_t>& hit, const renderer::SceneDesc& rest,
               MeshBoxes& mesh_box) {
  auto bounds = [&](const std::vector<std::size_t>& meshes) {
    std::vector<glm::vec3> pts;
    for (std::size_t i : meshes) pts.insert(pts.end(), rest.meshes[i].positions.begin(), rest.meshes[i].positions.end());
    return animation::bounds_of(std::span<const glm::vec3>(pts));
  };
  if (d.spec.box) {
    for (std::size_t i : hit) mesh_box[{e, i}] = *d.spec.box;
  } else if (d.spec.per_node_box) {
    for (std::size_t i : hit) {
      std::vector<std::size_t> same_node;
      for (std::size_t j : hit)
        if (rest.meshes[j].node == rest.meshes[i].node) same_node.push_back(j);
      mesh_box[{e, i}] = bounds(same_node);
    }
  } else {
    const animation::Box b = bounds(hit);
    for (std::size_t i : hit) mesh_box[{e, i}] = b;
  }
}

// Whether any of the entries `used` (indices into entries) changes over time.
bool any_animated(const std::vector<DeformEntry>& entries, const std::vector<std::size_t>& used) {
  bool animated = false;
  for (std::size_t e : used) animated |= entries[e].is_blend ? entries[e].weights.animated() : entries[e].spec.animated();
  return animated;
}

// The entries resolved against rest, in order: per mesh the entries that apply, and their boxes.
struct Resolved {
  MeshBoxes mesh_box{};
  std::vector<std::vector<std::size_t>> per_mesh{};  // entry indices, in order
};

Resolved resolve_entries(const std::vector<DeformEntry>& entries, const renderer::SceneDesc& rest, const RestMotion& motion,
                         const std::string& file, std::vector<std::string>& warnings) {
  Resolved r;
  r.per_mesh.resize(rest.meshes.size());
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::vector<std::size_t> hit = target_meshes(entries[e], rest, motion.skinned, file, warnings);
    if (entries[e].is_blend) check_blend(entries[e], hit, rest, motion, file);
    set_boxes(e, entries[e], hit, rest, r.mesh_box);
    for (std::size_t i : hit) r.per_mesh[i].push_back(e);
  }
  return r;
}

}  // namespace

std::vector<std::string> SceneAnimator::set_deformers(const std::vector<DeformEntry>& entries, renderer::SceneDesc& rest,
                                                      const std::string& file) {
  std::vector<std::string> warnings;
  deformed_.clear();
  entries_ = entries;
  RestMotion motion(rest.meshes.size());
  for (const Part& p : parts_) motion.add(p.motion);
  Resolved r = resolve_entries(entries, rest, motion, file, warnings);
  for (std::size_t i = 0; i < rest.meshes.size(); ++i) {
    if (r.per_mesh[i].empty()) continue;
    Deformed d;
    d.mesh = i;
    d.entries = r.per_mesh[i];
    for (std::size_t e : d.entries) d.boxes.push_back(r.mesh_box[{e, i}]);
    d.rest_positions = rest.meshes[i].positions;
    d.rest_normals = rest.meshes[i].normals;
    if (motion.morph_of[i]) d.morph = std::make_shared<const GltfMotion::Morph>(*motion.morph_of[i]);
    const bool animated = any_animated(entries_, d.entries);
    if (animated || motion.skinned[i] == 2) {  // an animated skin poses it every frame: deformed after that
      rest.meshes[i].dynamic = true;
      deformed_.push_back(std::move(d));
    } else {
      // Constant in time: deform once; the mesh stays static.
      State::Vertices v = deform_at(d, 0.0, nullptr);
      rest.meshes[i].positions = std::move(v.positions);
      if (!v.normals.empty()) rest.meshes[i].normals = std::move(v.normals);
    }
  }
  return warnings;
}

SceneAnimator::State::Vertices SceneAnimator::deform_at(const Deformed& d, double t, const State::Vertices* input) const {
  State::Vertices v;
  if (input) {
    v = *input;
  } else {
    v.mesh = d.mesh;
    v.positions = d.rest_positions;
    v.normals = d.rest_normals;
  }
  // Blends first (on the base shape: the affine combination of base and targets), then the
  // deformers in list order, in world space.
  for (std::size_t e : d.entries) {
    const DeformEntry& entry = entries_[e];
    if (!entry.is_blend || !d.morph) continue;
    const std::vector<double> w = entry.weights.value(t);
    v.positions = d.morph->base_positions;
    if (!d.morph->base_normals.empty()) v.normals = d.morph->base_normals;
    for (std::size_t j = 0; j < entry.shapes.size() && j < w.size(); ++j) {
      const auto wj = static_cast<float>(w[j]);
      const auto sh = static_cast<std::size_t>(entry.shapes[j]);
      for (std::size_t k = 0; k < v.positions.size() && k < d.morph->position_deltas[sh].size(); ++k) v.positions[k] += wj * d.morph->position_deltas[sh][k];
      if (sh < d.morph->normal_deltas.size())
        for (std::size_t k = 0; k < v.normals.size() && k < d.morph->normal_deltas[sh].size(); ++k) v.normals[k] += wj * d.morph->normal_deltas[sh][k];
    }
    for (glm::vec3& n : v.normals) {
      const float l = glm::length(n);
      n = l > 0.0f ? n / l : n;
    }
  }
  animation::DeformStack stack;
  for (std::size_t k = 0; k < d.entries.size(); ++k) {
    const DeformEntry& entry = entries_[d.entries[k]];
    if (!entry.is_blend) stack.push_back(animation::Deformation(entry.spec, d.boxes[k], t));
  }
  if (!stack.empty()) {
    const bool normals = v.normals.size() == v.positions.size();
    // Chunks in parallel; every vertex is a pure function of its rest position: bit-identical
    // for any thread count.
    constexpr std::size_t kChunk = 4096;
    tbb::parallel_for(std::size_t{0}, (v.positions.size() + kChunk - 1) / kChunk, [&](std::size_t c) {
      const std::size_t a = c * kChunk, n = std::min(kChunk, v.positions.size() - a);
      stack.apply(std::span<glm::vec3>(v.positions.data() + a, n),
                  normals ? std::span<glm::vec3>(v.normals.data() + a, n) : std::span<glm::vec3>());
    });
  }
  return v;
}

SceneAnimator::State::Vertices SceneAnimator::pose(const GltfMotion::Skin& k, const std::vector<glm::dmat4>& world,
                                                    const std::vector<std::vector<double>>& weights) const {
  // Morph first (animated weights), then skin; chunks in parallel, each vertex a pure function
  // of its inputs.
  std::vector<glm::vec3> positions = k.base_positions, normals = k.base_normals;
  const std::vector<double>& w = weights[static_cast<std::size_t>(k.node)];
  for (std::size_t i = 0; i < w.size() && i < k.position_deltas.size(); ++i) {
    const auto wi = static_cast<float>(w[i]);
    if (wi == 0.0f) continue;
    for (std::size_t j = 0; j < k.position_deltas[i].size() && j < positions.size(); ++j) positions[j] += wi * k.position_deltas[i][j];
    if (i < k.normal_deltas.size())
      for (std::size_t j = 0; j < k.normal_deltas[i].size() && j < normals.size(); ++j) normals[j] += wi * k.normal_deltas[i][j];
  }
  const std::vector<glm::dmat4> m = k.matrices(world);
  animation::SkinnedVertices out;
  const std::size_t n = positions.size();
  out.positions.resize(n);
  out.normals.resize(normals.empty() ? 0 : n);
  out.tangents.resize(k.base_tangents.empty() ? 0 : n);
  constexpr std::size_t kChunk = 4096;
  tbb::parallel_for(std::size_t{0}, (n + kChunk - 1) / kChunk, [&](std::size_t c) {
    animation::skin_range(*k.influences, m, positions, normals, k.base_tangents, c * kChunk, std::min(n, (c + 1) * kChunk), out);
  });
  return {k.mesh, std::move(out.positions), std::move(out.normals), std::move(out.tangents)};
}

void SceneAnimator::add_state(const GltfMotion& motion, double t, State& s) const {
  std::vector<std::vector<double>> weights;
  const std::vector<glm::dmat4> world = motion.world_transforms(t, &weights);
  for (const GltfMotion::Binding& b : motion.instances) {
    if (b.node >= 0 && static_cast<std::size_t>(b.node) < world.size()) s.instances.emplace_back(b.index, glm::mat4(world[static_cast<std::size_t>(b.node)]));
  }
  for (const GltfMotion::Morph& m : motion.morphs) {
    if (!m.animated) continue;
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
  for (const GltfMotion::Skin& k : motion.skins) {
    if (k.animated) s.meshes.push_back(pose(k, world, weights));
  }
  if (!motion.lights.empty()) {
    if (!s.lights_changed) s.lights = rest_lights_;
    for (const GltfMotion::Binding& b : motion.lights) {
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
    if (!v.tangents.empty()) desc.meshes[v.mesh].tangents = std::move(v.tangents);
  }
  if (s.lights_changed) desc.lights = s.lights;
}

renderer::UpdateStats SceneAnimator::apply(double t, renderer::RayScene& scene, std::span<const double> step_times) const {
  const State s = state_at(t);
  for (const auto& [k, m] : s.instances) scene.set_instance_transform(k, m);
  for (const State::Vertices& v : s.meshes) scene.set_mesh_vertices(v.mesh, v.positions, v.normals, v.tangents);
  if (s.lights_changed) scene.set_lights(s.lights);
  if (scene.desc().motion_steps > 1 && step_times.size() == static_cast<std::size_t>(scene.desc().motion_steps)) {
    send_time_steps(step_times, scene);
  }
  return scene.commit();
}

void SceneAnimator::send_time_steps(std::span<const double> step_times, renderer::RayScene& scene) const {
  std::map<std::size_t, std::vector<glm::mat4>> transforms;
  std::map<std::size_t, std::pair<std::vector<std::vector<glm::vec3>>, std::vector<std::vector<glm::vec3>>>> vertices;
  for (double ts : step_times) {
    State st = state_at(ts);
    for (const auto& [k, m] : st.instances) transforms[k].push_back(m);
    for (State::Vertices& v : st.meshes) {
      auto& [positions, normals] = vertices[v.mesh];
      positions.push_back(std::move(v.positions));
      normals.push_back(std::move(v.normals));
    }
  }
  for (const auto& [k, steps] : transforms) {
    if (steps.size() == step_times.size()) scene.set_instance_motion(k, steps);
  }
  for (auto& [mesh, pn] : vertices) {
    if (pn.first.size() != step_times.size()) continue;
    const bool all_normals = std::all_of(pn.second.begin(), pn.second.end(), [](const auto& n) { return !n.empty(); });
    scene.set_mesh_motion(mesh, pn.first, all_normals ? std::span<const std::vector<glm::vec3>>(pn.second) : std::span<const std::vector<glm::vec3>>());
  }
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
