// scenes/gltf_motion.h: what moves in a loaded glTF scene, and where it is at time t.
//
//   scenes::GltfScene g = scenes::load_gltf("BoxAnimated.glb");        // g.motion: channels etc.
//   std::vector<glm::dmat4> world = g.motion.world_transforms(1.5);   // every node at t = 1.5 s
//
// The loader (gltf_loader.h) fills a GltfMotion with the node hierarchy (rest TRS or matrix),
// the channels of the selected animations (node translation / rotation / scale / morph
// weights, sampled as animation/keyframes.h defines: STEP, LINEAR with slerp, CUBICSPLINE;
// clamped outside each channel's keys) and the bindings from the renderer::SceneDesc it built
// back to nodes: instances placed by animated nodes, meshes whose morph weights are animated,
// lights and cameras on animated nodes. Everything not listed is static and baked at rest.
// All animations selected play on one timeline in seconds from 0 (glTF key times as given).
#pragma once

#include "animation/keyframes.h"
#include "animation/skinning.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace scenes {

struct GltfMotion {
  struct Node {
    int parent = -1;
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    bool has_matrix = false;  // a matrix node (never animated, glTF forbids it)
    glm::dmat4 matrix{1.0};
    std::vector<double> weights;  // rest morph weights (the node's, else its mesh's)
  };
  enum class Path : std::uint8_t { kTranslation, kRotation, kScale, kWeights };
  struct Channel {
    int node = 0;
    Path path = Path::kTranslation;
    animation::KeyframeCurve curve;  // 3, 4 (x y z w) or one per morph target components
  };
  // A mesh (index into SceneDesc::meshes, a prototype in object space) whose vertices are its
  // base plus the node's morph weights times the target deltas.
  // Meshes with morph targets that are not animated are listed too (animated false; baked
  // meshes in world space: base, deltas and mesh all world space), for shot-file blends.
  struct Morph {
    std::uint32_t mesh = 0;
    int node = 0;
    bool animated = true;  // the node's weights are animated (the mesh is an object-space prototype)
    std::vector<glm::vec3> base_positions, base_normals;
    std::vector<std::vector<glm::vec3>> position_deltas, normal_deltas;  // per target (may be empty)
  };
  // A skinned mesh (glTF skin; index into SceneDesc::meshes, baked in world space): its bind
  // vertices in the mesh's object space (default morph weights applied), moved per vertex by
  // sum_k w_k world(joint_k) x inverse_bind_k (animation/skinning.h). The node's own transform
  // is ignored, as glTF says; a vertex without weights follows the node's world matrix. With
  // animated morph weights, the deltas are added first (morph, then skin). Listed for every
  // skinned mesh; `animated` when a joint (or an ancestor of one) moves or the weights change.
  struct Skin {
    std::uint32_t mesh = 0;
    int node = 0;                          // the node holding mesh and skin
    std::vector<int> joints;               // node index per joint slot
    std::vector<glm::dmat4> inverse_bind;  // per joint slot (identity when the file has none)
    std::shared_ptr<const animation::SkinWeights> influences;
    std::vector<glm::vec3> base_positions, base_normals;
    std::vector<glm::vec4> base_tangents;
    std::vector<std::vector<glm::vec3>> position_deltas, normal_deltas;  // only when the weights are animated
    bool animated = false;
    // Joint matrices for world transforms `world` (world_transforms()), the fallback last.
    std::vector<glm::dmat4> matrices(const std::vector<glm::dmat4>& world) const;
  };
  struct Binding {
    std::uint32_t index = 0;  // instance, light or camera index
    int node = 0;
  };

  glm::dmat4 root{1.0};  // GltfOptions::transform, on top of the root nodes
  std::vector<Node> nodes;
  std::vector<Channel> channels;
  std::vector<std::string> animations;  // names of the selected animations ("animations[i]" when unnamed)
  double start = 0.0, end = 0.0;        // earliest and latest key time of the selected channels
  std::vector<Binding> instances, lights, cameras;
  std::vector<Morph> morphs;
  std::vector<Skin> skins;
  // For lights: the light's own direction in its node's frame is -z.

  bool animated() const { return !channels.empty(); }
  // World matrix of every node with no animation applied (the file's TRS / matrices).
  std::vector<glm::dmat4> rest_transforms() const;
  // World matrix of every node at time t; weights (if non-null) gets every node's morph weights.
  std::vector<glm::dmat4> world_transforms(double t, std::vector<std::vector<double>>* weights = nullptr) const;
};

}  // namespace scenes
