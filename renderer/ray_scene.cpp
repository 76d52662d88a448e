#include "renderer/ray_scene.h"

#include "renderer/error.h"
#include "renderer/sampler.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <vector>

namespace renderer {

static_assert(sizeof(Ray) == sizeof(RTCRay), "Ray must match RTCRay's layout");
static_assert(sizeof(RayHit) == sizeof(RTCRayHit), "RayHit must match RTCRayHit's layout");
static_assert(alignof(RayHit) >= alignof(RTCRayHit));

namespace {

// What an alpha filter needs about one mesh; owned by RayScene::Impl, pointing into its desc_.
struct AlphaData {
  const Mesh* mesh = nullptr;
  const Material* material = nullptr;
  const Texture* texture = nullptr;  // base colour texture (alpha channel), or null
};

float coverage_at(const AlphaData& a, unsigned prim, float u, float v) {
  float alpha = a.material->base_alpha;
  if (a.texture) {
    const TextureRef& ref = a.material->base_color_map;
    const std::vector<glm::vec2>& uvs = ref.uv == 1 ? a.mesh->uv1 : a.mesh->uv0;
    if (!uvs.empty() && prim < a.mesh->triangles.size()) {
      const glm::uvec3 t = a.mesh->triangles[prim];
      alpha *= a.texture->sample(ref.apply((1.0f - u - v) * uvs[t.x] + u * uvs[t.y] + v * uvs[t.z]), 0.0f).a;
    }
  }
  return alpha;
}

std::uint32_t float_bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// Rejects hits on transparent parts (both for closest hits and occlusion).
void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const auto* a = static_cast<const AlphaData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float alpha = coverage_at(*a, prim, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
    bool pass;
    if (a->material->alpha_mode == Material::Alpha::kMask) {
      pass = alpha < a->material->alpha_cutoff;
    } else {
      // A pure function of the ray and the triangle, so every query path gives the same answer.
      std::uint32_t h = hash32(prim + 0x51ed270bu);
      for (float f : {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i),
                      RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)}) {
        h = hash32(h ^ float_bits(f));
      }
      pass = static_cast<float>(h >> 8) * (1.0f / 16777216.0f) >= alpha;
    }
    if (pass) args->valid[i] = 0;
  }
}

}  // namespace

struct RayScene::Impl {
  std::vector<AlphaData> alpha;  // per mesh that needs an alpha filter (stable addresses)
  std::vector<RTCScene> prototypes;  // per mesh: its own scene when it is a prototype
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
    for (RTCScene p : prototypes)
      if (p) rtcReleaseScene(p);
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

  impl_->alpha.reserve(desc_.meshes.size());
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
    if (m.material < desc_.materials.size() && desc_.materials[m.material].alpha_mode != Material::Alpha::kOpaque) {
      const Material& mat = desc_.materials[m.material];
      const int tex = mat.base_color_map.texture;
      const bool textured = tex >= 0 && static_cast<std::size_t>(tex) < desc_.textures.size();
      impl_->alpha.push_back({&m, &mat, textured ? &desc_.textures[static_cast<std::size_t>(tex)] : nullptr});
      rtcSetGeometryUserData(g, &impl_->alpha.back());
      rtcSetGeometryIntersectFilterFunction(g, &alpha_filter);
      rtcSetGeometryOccludedFilterFunction(g, &alpha_filter);
    }
    rtcCommitGeometry(g);
    if (m.prototype) {
      // Its own scene, instanced below.
      impl_->prototypes.resize(desc_.meshes.size(), nullptr);
      RTCScene proto = rtcNewScene(impl_->device);
      rtcSetSceneBuildQuality(proto, RTC_BUILD_QUALITY_HIGH);
      rtcAttachGeometryByID(proto, g, 0);
      rtcCommitScene(proto);
      impl_->prototypes[i] = proto;
    } else {
      rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(i));
    }
    rtcReleaseGeometry(g);
    impl_->check(("geometry of mesh '" + m.name + "'").c_str());
  }
  for (std::size_t k = 0; k < desc_.instances.size(); ++k) {
    const Instance& inst = desc_.instances[k];
    if (inst.mesh >= impl_->prototypes.size() || !impl_->prototypes[inst.mesh]) {
      throw Error("instance " + std::to_string(k) + ": mesh " + std::to_string(inst.mesh) + " is not a prototype with triangles");
    }
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, impl_->prototypes[inst.mesh]);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &inst.transform[0][0]);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(desc_.meshes.size() + k));
    rtcReleaseGeometry(g);
    impl_->check("instance geometry");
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
