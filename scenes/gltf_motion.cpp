#include "scenes/gltf_motion.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace scenes {

std::vector<glm::dmat4> GltfMotion::world_transforms(double t, std::vector<std::vector<double>>* weights) const {
  std::vector<Node> now = nodes;
  double v[64];
  for (const Channel& c : channels) {
    if (c.node < 0 || static_cast<std::size_t>(c.node) >= now.size()) continue;
    Node& n = now[static_cast<std::size_t>(c.node)];
    const int k = c.curve.components();
    c.curve.sample(t, std::span<double>(v, static_cast<std::size_t>(k)));
    switch (c.path) {
      case Path::kTranslation: n.translation = {v[0], v[1], v[2]}; break;
      case Path::kRotation: n.rotation = glm::dquat(v[3], v[0], v[1], v[2]); break;  // glTF stores x y z w
      case Path::kScale: n.scale = {v[0], v[1], v[2]}; break;
      case Path::kWeights: n.weights.assign(v, v + k); break;
    }
  }
  std::vector<glm::dmat4> world(now.size(), glm::dmat4(1.0));
  std::vector<char> done(now.size(), 0);
  // Parents before children: resolve each chain on demand (the loader rejected cycles).
  std::vector<std::size_t> chain;
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (done[i]) continue;
    chain.clear();
    for (int j = static_cast<int>(i); j >= 0 && !done[static_cast<std::size_t>(j)]; j = now[static_cast<std::size_t>(j)].parent) {
      chain.push_back(static_cast<std::size_t>(j));
      if (chain.size() > now.size()) break;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const Node& n = now[*it];
      const glm::dmat4 local = n.has_matrix ? n.matrix
                                            : glm::translate(glm::dmat4(1.0), n.translation) * glm::mat4_cast(n.rotation) *
                                                  glm::scale(glm::dmat4(1.0), n.scale);
      world[*it] = (n.parent >= 0 ? world[static_cast<std::size_t>(n.parent)] : root) * local;
      done[*it] = 1;
    }
  }
  if (weights) {
    weights->resize(now.size());
    for (std::size_t i = 0; i < now.size(); ++i) (*weights)[i] = now[i].weights;
  }
  return world;
}

std::vector<glm::dmat4> GltfMotion::rest_transforms() const {
  GltfMotion still;
  still.root = root;
  still.nodes = nodes;
  return still.world_transforms(0.0);
}

std::vector<glm::dmat4> GltfMotion::Skin::matrices(const std::vector<glm::dmat4>& world) const {
  std::vector<glm::dmat4> m(joints.size() + 1, glm::dmat4(1.0));
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto n = static_cast<std::size_t>(joints[j]);
    if (n < world.size()) m[j] = world[n] * inverse_bind[j];
  }
  if (static_cast<std::size_t>(node) < world.size()) m.back() = world[static_cast<std::size_t>(node)];
  return m;
}

}  // namespace scenes
