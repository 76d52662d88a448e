// renderer/ray_scene.h: the Embree device and the committed ray-tracing scene.
//
//   renderer::RayScene scene(desc);            // builds the BVH once; throws renderer::Error
//   scene.intersect(rays, /*coherent=*/true);  // rtcIntersect1M over a batch
//
// Every rtc* call of the project lives in ray_scene.cpp. The device's error callback records
// the message; the calling function then throws renderer::Error with it. The scene is immutable
// after construction and may be traced from any number of threads.
#pragma once

#include "renderer/scene_desc.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace renderer {

// One ray (and its hit) in the layout the batch calls use. tfar shrinks to the hit distance;
// geom_id is kNoHit where nothing was hit.
struct alignas(16) Ray {
  glm::vec3 origin{0.0f};
  float tnear = 0.0f;
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  float time = 0.0f;
  float tfar = 0.0f;
  std::uint32_t mask = 0xffffffffu;
  std::uint32_t id = 0;
  std::uint32_t flags = 0;
};

struct Hit {
  glm::vec3 ng{0.0f};  // geometric normal, unnormalised, from the triangle's winding
  glm::vec2 uv{0.0f};  // barycentrics of vertices 1 and 2
  std::uint32_t prim_id = 0;
  std::uint32_t geom_id = 0;
  std::uint32_t inst_id = 0;
};

struct RayHit {
  Ray ray;
  Hit hit;
};

inline constexpr std::uint32_t kNoHit = 0xffffffffu;

class RayScene {
 public:
  // Builds one Embree geometry per mesh (geometry id = mesh index) at high build quality, and
  // for every instance an Embree instance (geometry id = meshes.size() + instance index) of its
  // prototype's own scene; instance hits report the prototype's geometry id 0 in geom_id and
  // the instance geometry id in inst_id.
  // Meshes whose material uses alpha MASK or BLEND get intersection and occlusion filter
  // functions that skip transparent hits (see Material::Alpha).
  // `device_config` is passed to rtcNewDevice (e.g. "threads=1", "isa=sse4.2").
  explicit RayScene(const SceneDesc& desc, const std::string& device_config = "");
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Closest hits for a batch (rtcIntersect1M). `coherent` selects Embree's coherent stream mode;
  // use one value per class of rays so results never depend on the query path.
  void intersect(std::span<RayHit> rays, bool coherent) const;
  // Occlusion for a batch (rtcOccluded1M): on return tfar is -inf for occluded rays.
  void occluded(std::span<Ray> rays, bool coherent) const;
  // One ray at a time (rtcIntersect1 / rtcOccluded1, default incoherent context); for benchmarks
  // that compare against the batched path. Not used by the integrators.
  void intersect1(RayHit& ray) const;
  void occluded1(Ray& ray) const;

  const SceneDesc& desc() const { return desc_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SceneDesc desc_;
};

}  // namespace renderer
