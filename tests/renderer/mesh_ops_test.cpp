#include "renderer/mesh_ops.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace renderer {
namespace {

// The unit cube's top face and its +x and +z sides around the shared corner (1, 1, 1), the top
// face split into 4 triangles (fan around its centre), the sides into 2: corner angles weight
// each face by 90 degrees in total either way.
Mesh cube_corner() {
  Mesh m;
  m.positions = {{1, 1, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {0.5f, 1, 0.5f},  // top + centre
                 {1, 0, 1}, {1, 0, 0}, {0, 0, 1}};
  m.triangles = {{4, 0, 3}, {4, 3, 2}, {4, 2, 1}, {4, 1, 0},  // top, counter-clockwise from +y
                 {0, 5, 6}, {0, 6, 3},                        // +x side
                 {0, 1, 7}, {0, 7, 5}};                       // +z side
  return m;
}

TEST(MeshOps, VertexNormalsWeightFacesByCornerAngle) {
  Mesh m = cube_corner();
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  const glm::vec3 diagonal = glm::normalize(glm::vec3(1, 1, 1));
  EXPECT_NEAR(glm::dot(m.normals[0], diagonal), 1.0f, 1e-6f);  // not biased towards the top's 2 triangles
  EXPECT_NEAR(glm::dot(m.normals[4], glm::vec3(0, 1, 0)), 1.0f, 1e-6f);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
  // A degenerate triangle contributes nothing; an unused vertex gets (0, 0, 0).
  m.positions.push_back({5, 5, 5});
  m.triangles.push_back({0, 0, 1});
  compute_vertex_normals(m);
  EXPECT_NEAR(glm::dot(m.normals[0], diagonal), 1.0f, 1e-6f);
  EXPECT_EQ(m.normals.back(), glm::vec3(0.0f));
}

TEST(MeshOps, TangentsFollowUAndTheirHandednessFollowsV) {
  // A 2 x 2 floor grid facing +y; u along +x, v along +z, so up the image (-v) is -z =
  // cross(n, t): w = +1; then u mirrored (t along -x, w = -1).
  for (float su : {1.0f, -1.0f}) {
    Mesh m;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        m.positions.push_back({static_cast<float>(i), 0.0f, static_cast<float>(j)});
        m.normals.push_back({0, 1, 0});
        m.uv0.push_back({su * 0.5f * static_cast<float>(i), 0.5f * static_cast<float>(j)});
      }
    for (unsigned j = 0; j < 2; ++j)
      for (unsigned i = 0; i < 2; ++i) {
        const unsigned a = j * 3 + i;
        m.triangles.push_back({a, a + 3, a + 1});  // counter-clockwise seen from +y
        m.triangles.push_back({a + 1, a + 3, a + 4});
      }
    TextureRef ref;
    ASSERT_TRUE(generate_tangents(m, ref));
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    for (const glm::vec4& t : m.tangents) {
      EXPECT_NEAR(t.x, su, 1e-6f);
      EXPECT_NEAR(t.y, 0.0f, 1e-6f);
      EXPECT_NEAR(t.z, 0.0f, 1e-6f);
      EXPECT_EQ(t.w, su > 0 ? 1.0f : -1.0f);
    }
    // Tangents come out perpendicular to tilted normals (Gram-Schmidt).
    for (glm::vec3& n : m.normals) n = glm::normalize(glm::vec3(1, 1, 0));
    ASSERT_TRUE(generate_tangents(m, ref));
    for (std::size_t i = 0; i < m.tangents.size(); ++i) {
      EXPECT_NEAR(glm::dot(glm::vec3(m.tangents[i]), m.normals[i]), 0.0f, 1e-6f);
      EXPECT_NEAR(glm::length(glm::vec3(m.tangents[i])), 1.0f, 1e-6f);
    }
  }
  // Without normals or the uv set there is nothing to build on.
  Mesh bare = cube_corner();
  TextureRef ref;
  EXPECT_FALSE(generate_tangents(bare, ref));
  EXPECT_TRUE(bare.tangents.empty());
}

}  // namespace
}  // namespace renderer
