// Ray origins leave a hit without meeting its own surface again, at any scale (shading.h:
// offset_origin): the tiny MetalRoughSpheresNoTextures (spheres 0.7 mm across, at the origin)
// and the same model scaled to 50 m, near the origin and 10 km away.
#include "renderer/ray_scene.h"
#include "renderer/shading.h"
#include "scenes/gltf_loader.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

namespace renderer {
namespace {

namespace fs = std::filesystem;

fs::path spheres_model() {
  return fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "MetalRoughSpheresNoTextures" / "MetalRoughSpheresNoTextures.glb";
}

// The model with `to_world` applied to its meshes and instances; *centre and *size: its box.
SceneDesc placed(const scenes::GltfScene& g, const glm::mat4& to_world, glm::vec3* centre, float* size) {
  SceneDesc d = g.desc;
  for (Mesh& m : d.meshes) {
    if (m.prototype) continue;
    for (glm::vec3& p : m.positions) p = glm::vec3(to_world * glm::vec4(p, 1.0f));
  }
  for (Instance& i : d.instances) i.transform = to_world * i.transform;
  *centre = glm::vec3(to_world * glm::vec4(glm::vec3(0.5 * (g.bounds_min + g.bounds_max)), 1.0f));
  *size = static_cast<float>(glm::length(g.bounds_max - g.bounds_min)) * glm::length(glm::vec3(to_world[0]));
  return d;
}

struct Spawned {
  int hits = 0, rays = 0, self = 0;
  float max_offset = 0.0f;  // max |origin - p| / model size
  float max_ulps = 0.0f;    // max |origin - p| in float ulps of the point's largest coordinate
};

// Camera rays from a sphere around the model; from each hit, rays leave on both sides (from
// origin above, origin_back below): none may hit the primitive it starts on.
Spawned spawn_from_hits(const SceneDesc& d, const glm::vec3& centre, float size) {
  const RayScene scene(d);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto unit = [&] {
    const float z = 2.0f * u(rng) - 1.0f, phi = 6.2831853f * u(rng), r = std::sqrt(1.0f - z * z);
    return glm::vec3(r * std::cos(phi), z, r * std::sin(phi));
  };
  Spawned out;
  for (int i = 0; i < 3000; ++i) {
    RayHit cam{};
    cam.ray.origin = centre + unit() * size;
    cam.ray.direction = glm::normalize(centre + unit() * (0.3f * size) - cam.ray.origin);
    cam.ray.tfar = std::numeric_limits<float>::infinity();
    scene.intersect1(cam);
    if (cam.hit.geom_id == kNoHit) continue;
    ++out.hits;
    const SurfacePoint sp = surface_at(d, cam, 0.0f, 0.0f);
    const float offset = std::max(glm::length(sp.origin - sp.p), glm::length(sp.origin_back - sp.p));
    const float big = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
    out.max_offset = std::max(out.max_offset, offset / size);
    out.max_ulps = std::max(out.max_ulps, offset / (std::nextafter(big, 2.0f * big + 1.0f) - big));
    for (int k = 0; k < 8; ++k) {
      glm::vec3 w = unit();
      const bool above = k % 2 == 0;
      if ((glm::dot(w, sp.ng) > 0.0f) != above) w = -w;
      RayHit r{};
      r.ray.origin = above ? sp.origin : sp.origin_back;
      r.ray.direction = w;
      r.ray.tfar = std::numeric_limits<float>::infinity();
      scene.intersect1(r);
      ++out.rays;
      out.self += r.hit.geom_id == cam.hit.geom_id && r.hit.inst_id == cam.hit.inst_id && r.hit.prim_id == cam.hit.prim_id;
    }
  }
  return out;
}

// No self-hits, and offsets far below anything a thin wall could be (a fixed 2e-5 m offset was
// 3% of the tiny spheres' radius): 1e-5 of the model's size, and a few dozen ulps of the
// coordinates where they are large (10 km from the origin a float's ulp is 1 mm).
void expect_clean(const Spawned& s, bool far) {
  EXPECT_GT(s.hits, 500);
  EXPECT_EQ(s.self, 0) << "of " << s.rays << " rays";
  EXPECT_GT(s.max_offset, 0.0f);
  if (far) {
    EXPECT_LT(s.max_ulps, 64.0f);
  } else {
    EXPECT_LT(s.max_offset, 1e-5f);
  }
}

void expect_clean_50m(const glm::vec3& where) {
  const scenes::GltfScene g = scenes::load_gltf(spheres_model());
  const float extent = static_cast<float>(glm::length(g.bounds_max - g.bounds_min));
  const glm::mat4 to_world = glm::scale(glm::translate(glm::mat4(1.0f), where), glm::vec3(50.0f / extent));
  glm::vec3 centre;
  float size;
  const SceneDesc d = placed(g, to_world, &centre, &size);
  ASSERT_NEAR(size, 50.0f, 0.01f);
  expect_clean(spawn_from_hits(d, centre, size), glm::length(where) > 1000.0f);
}

TEST(RayOrigins, TinyModelAtTheOriginHasNoSelfIntersection) {
  const scenes::GltfScene g = scenes::load_gltf(spheres_model());
  glm::vec3 centre;
  float size;
  const SceneDesc d = placed(g, glm::mat4(1.0f), &centre, &size);
  ASSERT_LT(size, 0.02f);  // the model really is tiny: 11 mm across
  expect_clean(spawn_from_hits(d, centre, size), false);
}

TEST(RayOrigins, FiftyMetreModelHasNoSelfIntersection) { expect_clean_50m(glm::vec3(30.0f, 20.0f, -10.0f)); }

TEST(RayOrigins, FiftyMetreModelTenKilometresAwayHasNoSelfIntersection) { expect_clean_50m(glm::vec3(1.0e4f, 20.0f, -3.0e3f)); }

TEST(RayOrigins, OffsetsScaleWithTheMagnitudeOfThePoint) {
  const glm::vec3 n(0.0f, 1.0f, 0.0f);
  for (float mag : {1e-4f, 1.0f, 1e4f}) {
    const glm::vec3 p(mag, mag, -mag), err = 1e-6f * glm::abs(p);
    const glm::vec3 o = offset_origin(p, n, err);
    EXPECT_GT(o.y, p.y);  // always moved, at least one ulp
    EXPECT_NEAR((o.y - p.y) / mag, kOriginSafety * 1e-6f, 1e-6f);
    EXPECT_EQ(o.x, p.x);
    EXPECT_EQ(o.z, p.z);
  }
  EXPECT_GT(offset_origin(glm::vec3(0.0f), n, glm::vec3(0.0f)).y, 0.0f);  // zero error: one ulp
}

}  // namespace
}  // namespace renderer
