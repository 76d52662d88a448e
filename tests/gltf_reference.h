// tests/gltf_reference.h: glTF values computed independently of scenes/, for conformance
// tests: accessors read with tinygltf directly and the glTF 2.0 Appendix C formulas.
//
//   const tinygltf::Model m = test_support::read_model(file);
//   std::vector<std::vector<double>> w;
//   const std::vector<glm::dmat4> world = test_support::expected_world(m, 1.25, &w);
#pragma once

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace test_support {

inline tinygltf::Model read_model(const std::filesystem::path& file) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = file.extension() == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, file.string())
                                             : loader.LoadASCIIFromFile(&m, &err, &warn, file.string());
  EXPECT_TRUE(ok) << err;
  return m;
}

// Float accessor values (plain float component type only: what these sample files use).
inline std::vector<float> floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const tinygltf::BufferView& bv = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const std::size_t stride = bv.byteStride ? bv.byteStride : sizeof(float) * static_cast<std::size_t>(n);
  const unsigned char* base = m.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
  std::vector<float> out(a.count * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * static_cast<std::size_t>(n)], base + i * stride, sizeof(float) * static_cast<std::size_t>(n));
  return out;
}

// One channel sampled as the specification says, written independently of animation/keyframes.
inline std::vector<double> expected_value(const tinygltf::Model& m, const tinygltf::AnimationSampler& s, int n, bool rotation, double t) {
  const std::vector<float> in = floats(m, s.input), out = floats(m, s.output);
  const bool cubic = s.interpolation == "CUBICSPLINE";
  auto key = [&](std::size_t k, int part) {  // part: 0 in-tangent, 1 value, 2 out-tangent
    const std::size_t off = cubic ? (3 * k + static_cast<std::size_t>(part)) * static_cast<std::size_t>(n) : k * static_cast<std::size_t>(n);
    return std::vector<double>(out.begin() + static_cast<std::ptrdiff_t>(off), out.begin() + static_cast<std::ptrdiff_t>(off) + n);
  };
  auto unit = [&](std::vector<double> v) {
    if (!rotation) return v;
    double l = 0;
    for (double x : v) l += x * x;
    for (double& x : v) x /= std::sqrt(l);
    return v;
  };
  if (t <= in.front()) return unit(key(0, 1));
  if (t >= in.back()) return unit(key(in.size() - 1, 1));
  std::size_t k = 0;
  while (!(t < in[k + 1])) ++k;
  const double td = in[k + 1] - in[k], u = (t - in[k]) / td;
  const std::vector<double> a = key(k, 1), b = key(k + 1, 1);
  std::vector<double> v(static_cast<std::size_t>(n));
  if (s.interpolation == "STEP") return unit(a);
  if (!cubic) {
    if (rotation) {
      const glm::dquat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
      const glm::dquat q = glm::slerp(qa, qb, u);  // GLM: shortest path
      return unit({q.x, q.y, q.z, q.w});
    }
    for (int c = 0; c < n; ++c) v[static_cast<std::size_t>(c)] = a[static_cast<std::size_t>(c)] + u * (b[static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)]);
    return v;
  }
  const std::vector<double> bo = key(k, 2), ai = key(k + 1, 0);
  for (int c = 0; c < n; ++c) {
    const auto i = static_cast<std::size_t>(c);
    v[i] = (2 * u * u * u - 3 * u * u + 1) * a[i] + td * (u * u * u - 2 * u * u + u) * bo[i] + (-2 * u * u * u + 3 * u * u) * b[i] +
           td * (u * u * u - u * u) * ai[i];
  }
  return unit(v);
}

// Expected world matrices of every node at t (all animations), by the parents of the file.
inline std::vector<glm::dmat4> expected_world(const tinygltf::Model& m, double t, std::vector<std::vector<double>>* weights) {
  const std::size_t n = m.nodes.size();
  std::vector<glm::dvec3> T(n, glm::dvec3(0.0)), S(n, glm::dvec3(1.0));
  std::vector<glm::dquat> R(n, glm::dquat(1, 0, 0, 0));
  weights->assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    const tinygltf::Node& nd = m.nodes[i];
    if (nd.translation.size() == 3) T[i] = {nd.translation[0], nd.translation[1], nd.translation[2]};
    if (nd.rotation.size() == 4) R[i] = glm::dquat(nd.rotation[3], nd.rotation[0], nd.rotation[1], nd.rotation[2]);
    if (nd.scale.size() == 3) S[i] = {nd.scale[0], nd.scale[1], nd.scale[2]};
    (*weights)[i] = !nd.weights.empty() ? nd.weights : nd.mesh >= 0 ? m.meshes[static_cast<std::size_t>(nd.mesh)].weights : std::vector<double>{};
  }
  for (const tinygltf::Animation& a : m.animations) {
    for (const tinygltf::AnimationChannel& c : a.channels) {
      const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
      const auto i = static_cast<std::size_t>(c.target_node);
      if (c.target_path == "translation") {
        const auto v = expected_value(m, s, 3, false, t);
        T[i] = {v[0], v[1], v[2]};
      } else if (c.target_path == "rotation") {
        const auto v = expected_value(m, s, 4, true, t);
        R[i] = glm::dquat(v[3], v[0], v[1], v[2]);
      } else if (c.target_path == "scale") {
        const auto v = expected_value(m, s, 3, false, t);
        S[i] = {v[0], v[1], v[2]};
      } else if (c.target_path == "weights") {
        const int k = static_cast<int>(m.meshes[static_cast<std::size_t>(m.nodes[i].mesh)].primitives[0].targets.size());
        (*weights)[i] = expected_value(m, s, k, false, t);
      }
    }
  }
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (int c : m.nodes[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::vector<glm::dmat4> world(n);
  for (std::size_t i = 0; i < n; ++i) {
    glm::dmat4 w(1.0);
    for (int j = static_cast<int>(i); j >= 0; j = parent[static_cast<std::size_t>(j)]) {
      const auto k = static_cast<std::size_t>(j);
      const glm::dmat4 local = m.nodes[k].matrix.size() == 16
                                   ? glm::dmat4(glm::make_mat4(m.nodes[k].matrix.data()))
                                   : glm::translate(glm::dmat4(1.0), T[k]) * glm::mat4_cast(glm::normalize(R[k])) * glm::scale(glm::dmat4(1.0), S[k]);
      w = local * w;
    }
    world[i] = w;
  }
  return world;
}

}  // namespace test_support
