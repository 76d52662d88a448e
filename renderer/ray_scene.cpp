#include "renderer/ray_scene.h"

#include "renderer/error.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace renderer {

static_assert(sizeof(Ray) == sizeof(RTCRay), "Ray must match RTCRay's layout");
static_assert(sizeof(RayHit) == sizeof(RTCRayHit), "RayHit must match RTCRayHit's layout");
static_assert(alignof(RayHit) >= alignof(RTCRayHit));

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::mutex mutex;
  std::string last_error;

  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard lock(self->mutex);
    self->last_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                       (message ? message : "(no message)");
  }

  // Throws if the device reported an error since the last check.
  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    std::lock_guard lock(mutex);
    if (code != RTC_ERROR_NONE || !last_error.empty()) {
      const std::string msg = std::string(what) + ": " +
                              (last_error.empty() ? "Embree error " + std::to_string(static_cast<int>(code))
                                                  : last_error);
      last_error.clear();
      throw Error(msg);
    }
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(const SceneDesc& desc, const std::string& device_config)
    : impl_(std::make_unique<Impl>()), desc_(desc) {
  impl_->device = rtcNewDevice(device_config.empty() ? nullptr : device_config.c_str());
  if (!impl_->device) {
    throw Error("rtcNewDevice(\"" + device_config + "\") failed: Embree error " +
                std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(impl_->device, &Impl::on_error, impl_.get());

  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_NONE);
  impl_->check("rtcNewScene");

  for (std::size_t i = 0; i < desc_.meshes.size(); ++i) {
    const Mesh& m = desc_.meshes[i];
    if (m.positions.empty() || m.triangles.empty()) continue;
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // rtcSetNewGeometryBuffer pads the allocation so 16-byte loads past the end are safe.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), m.triangles.size()));
    impl_->check("rtcSetNewGeometryBuffer");
    std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(glm::vec3));
    std::memcpy(t, m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3));
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    impl_->check(("geometry of mesh '" + m.name + "'").c_str());
  }
  rtcCommitScene(impl_->scene);
  impl_->check("rtcCommitScene");
}

RayScene::~RayScene() = default;

void RayScene::intersect(std::span<RayHit> rays, bool coherent) const {
  if (rays.empty()) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (auto& r : rays) {
    r.hit.geom_id = RTC_INVALID_GEOMETRY_ID;
    r.hit.inst_id = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect1M(impl_->scene, &ctx, reinterpret_cast<RTCRayHit*>(rays.data()),
                 static_cast<unsigned>(rays.size()), sizeof(RayHit));
}

void RayScene::occluded(std::span<Ray> rays, bool coherent) const {
  if (rays.empty()) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(impl_->scene, &ctx, reinterpret_cast<RTCRay*>(rays.data()),
                static_cast<unsigned>(rays.size()), sizeof(Ray));
}

void RayScene::intersect1(RayHit& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ray.hit.geom_id = RTC_INVALID_GEOMETRY_ID;
  ray.hit.inst_id = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, reinterpret_cast<RTCRayHit*>(&ray));
}

void RayScene::occluded1(Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(impl_->scene, &ctx, reinterpret_cast<RTCRay*>(&ray));
}

}  // namespace renderer
