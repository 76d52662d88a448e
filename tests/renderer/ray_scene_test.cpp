#include "renderer/error.h"
#include "renderer/ray_scene.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace renderer {
namespace {

Mesh quad(float z) {
  Mesh m;
  m.name = "quad";
  m.positions = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

float hit_distance(const RayScene& s, const glm::vec3& origin) {
  RayHit r;
  r.ray.origin = origin;
  r.ray.direction = {0, 0, -1};
  r.ray.tfar = 1e30f;
  s.intersect1(r);
  return r.hit.geom_id == kNoHit ? -1.0f : r.ray.tfar;
}

TEST(RaySceneUpdate, DynamicMeshesRefitUnlessTheyDeformTooFar) {
  SceneDesc d;
  d.materials.emplace_back();
  Mesh moving = quad(0.0f);
  moving.dynamic = true;
  d.meshes.push_back(moving);
  Mesh still = quad(-10.0f);
  for (glm::vec3& p : still.positions) p.x += 5.0f;
  d.meshes.push_back(still);
  RayScene s(d);
  EXPECT_FLOAT_EQ(hit_distance(s, {0, 0, 5}), 5.0f);
  // A rigid move by 3 m (more than the 10% of the 2.83 m diagonal) is still a refit.
  std::vector<glm::vec3> p = moving.positions;
  for (glm::vec3& v : p) v.z -= 3.0f;
  s.set_mesh_vertices(0, p);
  UpdateStats u = s.commit();
  EXPECT_EQ(u.refitted, 1u);
  EXPECT_EQ(u.rebuilt, 0u);
  EXPECT_EQ(u.vertices, 4u);
  EXPECT_FLOAT_EQ(hit_distance(s, {0, 0, 5}), 8.0f);
  EXPECT_FLOAT_EQ(hit_distance(s, {5, 0, 5}), 15.0f);  // the static mesh is where it was
  // One corner moving 1 m relative to the rest (> 0.283 m): rebuilt, and then the reference.
  p[2].z += 1.0f;
  s.set_mesh_vertices(0, p);
  u = s.commit();
  EXPECT_EQ(u.rebuilt, 1u);
  EXPECT_EQ(u.refitted, 0u);
  p[2].z += 0.1f;  // small against the new reference
  s.set_mesh_vertices(0, p);
  EXPECT_EQ(s.commit().refitted, 1u);
  EXPECT_EQ(s.desc().meshes[0].positions[2], p[2]);  // shading sees the new vertices too
  // Misuse is an error, not a crash.
  EXPECT_THROW(s.set_mesh_vertices(1, still.positions), Error);                  // static mesh
  EXPECT_THROW(s.set_mesh_vertices(0, std::vector<glm::vec3>(3)), Error);        // wrong count
  EXPECT_THROW(s.set_instance_transform(0, glm::mat4(1.0f)), Error);             // no instances
}

TEST(RaySceneUpdate, DynamicInstancesMoveByTheirTransformOnly) {
  SceneDesc d;
  d.materials.emplace_back();
  Mesh proto = quad(0.0f);
  proto.prototype = true;
  d.meshes.push_back(proto);
  d.instances.push_back({.mesh = 0, .transform = glm::mat4(1.0f), .dynamic = true});
  d.instances.push_back({.mesh = 0, .transform = glm::translate(glm::mat4(1.0f), glm::vec3(5, 0, 0)), .dynamic = false});
  RayScene s(d);
  EXPECT_FLOAT_EQ(hit_distance(s, {0, 0, 5}), 5.0f);
  s.set_instance_transform(0, glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -2)));
  const UpdateStats u = s.commit();
  EXPECT_EQ(u.instances, 1u);
  EXPECT_EQ(u.vertices, 0u);
  EXPECT_FLOAT_EQ(hit_distance(s, {0, 0, 5}), 7.0f);
  EXPECT_FLOAT_EQ(hit_distance(s, {5, 0, 5}), 5.0f);
  EXPECT_THROW(s.set_instance_transform(1, glm::mat4(1.0f)), Error);  // not dynamic
}

}  // namespace
}  // namespace renderer
