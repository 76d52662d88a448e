#include "renderer/shading.h"

#include "renderer/error.h"
#include "renderer/pattern.h"
#include "renderer/portable_math.h"
#include "renderer/sampler.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
#include <cmath>
#include <numbers>
#include <optional>

namespace renderer {
namespace {

constexpr float kPi = constants::kPiF;

// The material a mesh names, or the default material for an index out of range.
const Material& material_of(const SceneDesc& desc, const Mesh& mesh) {
  static const Material kFallback;
  return mesh.material < desc.materials.size() ? desc.materials[mesh.material] : kFallback;
}

// The mesh a hit is on, and its instance (null for a drawn mesh): instance hits report the
// instance geometry in inst_id (RayScene's numbering).
struct HitMesh {
  const Mesh* mesh;
  const Instance* inst;
};
HitMesh hit_mesh(const SceneDesc& desc, const RayHit& r) {
  if (r.hit.inst_id != kNoHit && r.hit.inst_id >= desc.meshes.size()) {
    const Instance* inst = &desc.instances[r.hit.inst_id - desc.meshes.size()];
    return {&desc.meshes[inst->mesh], inst};
  }
  return {&desc.meshes[r.hit.geom_id], nullptr};
}

// pbrt's gamma(n) = n eps / (1 - n eps): the relative error bound of n rounded operations.
constexpr float gamma_bound(int n) {
  constexpr float eps = std::numeric_limits<float>::epsilon() * 0.5f;
  return static_cast<float>(n) * eps / (1.0f - static_cast<float>(n) * eps);
}

}  // namespace

glm::vec3 offset_origin(const glm::vec3& p, const glm::vec3& n, const glm::vec3& error) {
  const float d = kOriginSafety * glm::dot(glm::abs(n), error);
  const glm::vec3 o = p + d * n;
  glm::vec3 out;
  next_float_along3(&o.x, &n.x, &out.x);
  return out;
}

StepLerp step_lerp(std::size_t steps, float time) {
  if (steps < 2) return {};
  const float f = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(steps - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(f), steps - 2);
  return {k, f - static_cast<float>(k)};
}

glm::mat4 instance_transform(const Instance& inst, float time) {
  if (inst.step_transforms.size() < 2) return inst.transform;
  const StepLerp l = step_lerp(inst.step_transforms.size(), time);
  return (1.0f - l.w) * inst.step_transforms[l.k] + l.w * inst.step_transforms[l.k + 1];
}

glm::vec3 mesh_position(const Mesh& m, std::uint32_t index, float time) {
  if (m.step_positions.size() < 2) return m.positions[index];
  const StepLerp l = step_lerp(m.step_positions.size(), time);
  return (1.0f - l.w) * m.step_positions[l.k][index] + l.w * m.step_positions[l.k + 1][index];
}

glm::vec3 mesh_normal(const Mesh& m, std::uint32_t index, float time) {
  if (m.step_normals.size() < 2 || m.step_normals[0].size() != m.positions.size()) return m.normals[index];
  const StepLerp l = step_lerp(m.step_normals.size(), time);
  return (1.0f - l.w) * m.step_normals[l.k][index] + l.w * m.step_normals[l.k + 1][index];
}

glm::vec3 barycentric_error(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2, float b0, float b1, float b2) {
  return gamma_bound(7) * (glm::abs(b0 * v0) + glm::abs(b1 * v1) + glm::abs(b2 * v2));
}

void set_origins(SurfacePoint& sp, const glm::vec3& error) {
  sp.origin = offset_origin(sp.p, sp.ng, error);
  sp.origin_back = offset_origin(sp.p, -sp.ng, error);
  sp.origin_shadow = sp.origin;
}

bool light_incidence(const Light& light, const glm::vec3& origin, glm::vec3& wi, float& tfar, glm::vec3& e) {
  e = light.intensity;
  tfar = std::numeric_limits<float>::infinity();
  if (light.type == Light::Type::kDirectional) {
    wi = -glm::normalize(light.direction);
  } else {
    const glm::vec3 d = light.position - origin;
    const float dist = glm::length(d);
    if (!(dist > 0.0f)) return false;
    wi = d / dist;
    tfar = dist * (1.0f - 1e-4f);
    float window = 1.0f;
    if (light.range > 0.0f) {
      const float q = dist / light.range;
      window = std::clamp(1.0f - q * q * q * q, 0.0f, 1.0f);
    }
    e *= window / (dist * dist);
    if (light.type == Light::Type::kSpot) {
      const float c = glm::dot(-wi, glm::normalize(light.direction));
      const float ci = portable::cos(light.inner_cone), co = portable::cos(light.outer_cone);
      const float x = ci > co ? std::clamp((c - co) / (ci - co), 0.0f, 1.0f) : (c >= co ? 1.0f : 0.0f);
      e *= x * x * (3.0f - 2.0f * x);
    }
  }
  return e.x + e.y + e.z > 0.0f;
}

void check_tile_size(int tile) {
  if (tile < 4 || tile > 256 || tile % 4 != 0) {
    throw Error("tile size " + std::to_string(tile) + ": expected a multiple of 4 in [4, 256]");
  }
}

void TileFilm::begin(int x0, int y0, int tile, int width, int height) {
  pixels.clear();
  for (int k = 0; k < tile * tile; ++k) {
    const int px = x0 + tile_pixel_x(k, tile), py = y0 + tile_pixel_y(k, tile);
    if (px < width && py < height) pixels.push_back({px, py});
  }
  const std::size_t n = pixels.size();
  sum.assign(n, glm::vec3(0.0f));
  normal.assign(n, glm::vec3(0.0f));
  albedo.assign(n, glm::vec3(0.0f));
  coverage.assign(n, 0.0f);
  depth.assign(n, std::numeric_limits<float>::infinity());
  object_id.assign(n, 0.0f);
  material_id.assign(n, 0.0f);
}

void TileFilm::primary_hit(std::size_t k, float z, std::uint32_t geom_id, std::uint32_t material, const glm::vec3& ns,
                           const glm::vec3& albedo_value) {
  coverage[k] += 1.0f;
  normal[k] += ns;
  albedo[k] += albedo_value;
  if (z < depth[k]) {
    depth[k] = z;
    object_id[k] = static_cast<float>(geom_id + 1);
    material_id[k] = static_cast<float>(material + 1);
  }
}

void TileFilm::write(Image& image, int spp, const AovSet& aovs) const {
  const float inv = 1.0f / static_cast<float>(spp);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const std::size_t at = static_cast<std::size_t>(pixels[k].y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(pixels[k].x);
    image.pixels[at] = glm::vec4(sum[k] * inv, coverage[k] * inv);
    if (aovs.depth) image.depth[at] = depth[k];
    if (aovs.normal) {
      const float len = glm::length(normal[k]);
      image.normal[at] = len > 0.0f ? normal[k] / len : glm::vec3(0.0f);
    }
    if (aovs.albedo) image.albedo[at] = albedo[k] * inv;
    if (aovs.id) {
      image.object_id[at] = object_id[k];
      image.material_id[at] = material_id[k];
    }
  }
}

Image make_image(int width, int height, const AovSet& aovs) {
  Image image(width, height);
  const std::size_t n = image.pixels.size();
  if (aovs.depth) image.depth.assign(n, std::numeric_limits<float>::infinity());
  if (aovs.normal) image.normal.assign(n, glm::vec3(0.0f));
  if (aovs.albedo) image.albedo.assign(n, glm::vec3(0.0f));
  if (aovs.id) {
    image.object_id.assign(n, 0.0f);
    image.material_id.assign(n, 0.0f);
  }
  return image;
}

void combine_stats(tbb::combinable<FrameStats>& counts, FrameStats* stats) {
  if (!stats) return;
  *stats = FrameStats{};
  counts.combine_each([&](const FrameStats& c) {
    stats->camera_rays += c.camera_rays;
    stats->shadow_rays += c.shadow_rays;
    stats->sky_rays += c.sky_rays;
    for (int k = 0; k < kRayClasses; ++k) {
      stats->class_rays[k] += c.class_rays[k];
      stats->trace_s[k] += c.trace_s[k];
    }
    stats->tile_s += c.tile_s;
  });
}

FrameConstants frame_constants(const SceneDesc& desc, const Camera& camera) {
  FrameConstants c;
  c.sun_dir = glm::normalize(desc.sun.direction);
  c.sun_frame = DirectionFrame(c.sun_dir);
  c.sun_cos_max = portable::cos(std::max(desc.sun.angular_radius_rad, 1e-5f));
  c.sun_on = desc.sun.irradiance.x + desc.sun.irradiance.y + desc.sun.irradiance.z > 0.0f;
  c.forward = camera.forward();
  c.pixel_angle = camera.pixel_angle();
  c.pixel_size = camera.pixel_size();
  return c;
}

glm::vec3 ensure_valid_reflection(const glm::vec3& ng, const glm::vec3& wo, const glm::vec3& n) {
  // Cycles' ensure_valid_reflection: the mirror direction of wo about n must leave at least
  // `threshold` above the geometric surface; otherwise n is turned towards ng, in their plane,
  // just far enough.
  const glm::vec3 r = 2.0f * glm::dot(n, wo) * n - wo;
  const float threshold = std::min(0.9f * glm::dot(ng, wo), 0.01f);
  if (glm::dot(ng, r) >= threshold) return n;
  const glm::vec3 xv = n - glm::dot(n, ng) * ng;
  const float xl = glm::length(xv);
  if (!(xl > 0.0f)) return ng;
  const glm::vec3 x = xv / xl;
  const float ix = glm::dot(wo, x), iz = glm::dot(wo, ng);
  const float ix2 = ix * ix, iz2 = iz * iz, a = ix2 + iz2;
  if (!(a > 0.0f)) return ng;
  const float b = std::sqrt(std::max(ix2 * (a - threshold * threshold), 0.0f));
  const float c = iz * threshold + a;
  const float fac = 0.5f / a;
  const float n1z2 = fac * (b + c), n2z2 = fac * (c - b);
  bool valid1 = n1z2 > 1e-5f && n1z2 <= 1.0f + 1e-5f, valid2 = n2z2 > 1e-5f && n2z2 <= 1.0f + 1e-5f;
  float nz2 = 0.0f;
  if (valid1 && valid2) {
    auto reflect_z = [&](float z2) {
      const float nx = std::sqrt(std::max(1.0f - z2, 0.0f)), nz = std::sqrt(std::max(z2, 0.0f));
      return 2.0f * (nx * ix + nz * iz) * nz - iz;
    };
    const float r1 = reflect_z(n1z2), r2 = reflect_z(n2z2);
    valid1 = r1 >= 1e-5f;
    valid2 = r2 >= 1e-5f;
    nz2 = valid1 && valid2 ? (r1 < r2 ? n1z2 : n2z2) : (r1 > r2 ? n1z2 : n2z2);
  } else if (valid1 || valid2) {
    nz2 = valid1 ? n1z2 : n2z2;
  } else {
    return ng;
  }
  return glm::normalize(std::sqrt(std::max(1.0f - nz2, 0.0f)) * x + std::sqrt(std::max(nz2, 0.0f)) * ng);
}

void take_factors(SurfacePoint& sp, const Material& m) {
  sp.material = &m;
  sp.albedo = m.base_color;
  sp.metallic = m.metallic;
  sp.roughness = m.roughness;
  sp.emission = m.emissive;
  sp.specular = m.specular;
  sp.specular_color = m.specular_color;
  sp.transmission = m.transmission;
  sp.thickness = m.thickness;
  sp.clearcoat = m.clearcoat;
  sp.clearcoat_roughness = m.clearcoat_roughness;
  sp.sheen_color = m.sheen_color;
  sp.sheen_roughness = m.sheen_roughness;
}

void DirectionFrame::cosine4(const float* u1, const float* u2, glm::vec3* out) const {
  float sin_phi[4], cos_phi[4];
  sincos_turns4(u2, sin_phi, cos_phi);
#if defined(__SSE2__)
  // around(): r cos t + r sin b + z n, normalised as glm::normalize does (v x 1 / sqrt(v . v)).
  const __m128 u = _mm_loadu_ps(u1);
  const __m128 r = _mm_sqrt_ps(u), z = _mm_sqrt_ps(_mm_max_ps(_mm_sub_ps(_mm_set1_ps(1.0f), u), _mm_setzero_ps()));
  const __m128 rc = _mm_mul_ps(r, _mm_loadu_ps(cos_phi)), rs = _mm_mul_ps(r, _mm_loadu_ps(sin_phi));
  auto axis = [&](int k) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(rc, _mm_set1_ps(t_[k])), _mm_mul_ps(rs, _mm_set1_ps(b_[k]))), _mm_mul_ps(z, _mm_set1_ps(n_[k])));
  };
  const __m128 x = axis(0), y = axis(1), w = axis(2);
  const __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(w, w));
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(len2));
  alignas(16) float ox[4], oy[4], oz[4];
  _mm_store_ps(ox, _mm_mul_ps(x, inv));
  _mm_store_ps(oy, _mm_mul_ps(y, inv));
  _mm_store_ps(oz, _mm_mul_ps(w, inv));
  for (int i = 0; i < 4; ++i) out[i] = glm::vec3(ox[i], oy[i], oz[i]);
#else
  for (int i = 0; i < 4; ++i) out[i] = cosine(u1[i], u2[i]);
#endif
}

namespace {

// The base colour of a procedural pattern filtered over the pixel's footprint on the surface
// (minor axis `width` metres, major axis the vector `major`; zero: a `width` square): the mean
// of 3 x 3 evaluations spread over it, so patterns are antialiased like MIP-mapped textures.
glm::vec3 pattern_albedo(const Material& m, const SurfacePoint& sp, float width, const glm::vec3& major) {
  if (m.pattern == Pattern::kSolid) return m.base_color;
  glm::vec3 t, b;
  basis(sp.ng, t, b);
  glm::vec3 u = t * width, v = b * width;
  if (major != glm::vec3(0.0f)) {
    v = major;
    u = glm::normalize(glm::cross(sp.ng, major)) * width;
  }
  glm::vec3 sum(0.0f);
  // All nine points one colour: the same sum, without the nine evaluations.
  if (const std::optional<glm::vec3> c = pattern_uniform(m, sp.p, u, v, sp.ns)) {
    for (int k = 0; k < 9; ++k) sum += *c;
    return sum / 9.0f;
  }
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) sum += surface_albedo(m, sp.p + (static_cast<float>(i) / 3.0f) * u + (static_cast<float>(j) / 3.0f) * v, sp.ns);
  return sum / 9.0f;
}

// A hit on points or lines: a ray-facing disc or ribbon, shaded by base colour x COLOR_0
// (interpolated along a segment) and emission; no textures, no layers.
SurfacePoint strand_at(const SceneDesc& desc, const Mesh& mesh, const RayHit& r, SurfacePoint sp) {
  const Material& mat = material_of(desc, mesh);
  const glm::vec3 dir = r.ray.direction;
  sp.p = r.ray.origin + r.ray.tfar * dir;
  sp.ng = sp.ns = sp.nc = -glm::normalize(dir);
  take_factors(sp, mat);
  // o + t d rounds in a few operations; Embree's disc and curve distances carry more.
  set_origins(sp, gamma_bound(16) * (glm::abs(r.ray.origin) + glm::abs(r.ray.tfar * dir)));
  if (mesh.colors.size() == mesh.positions.size()) {
    glm::vec4 c = mesh.colors[std::min<std::size_t>(r.hit.prim_id, mesh.colors.size() - 1)];
    if (mesh.kind == Mesh::Kind::kLines && r.hit.prim_id < mesh.segments.size()) {
      const glm::uvec2 sg = mesh.segments[r.hit.prim_id];
      c = glm::mix(mesh.colors[sg.x], mesh.colors[sg.y], std::clamp(r.hit.uv.x, 0.0f, 1.0f));
    }
    sp.albedo *= glm::vec3(c);
  }
  return sp;
}

}  // namespace

namespace {

// A hit on a triangle, in world space, and the steps that shade it (surface_at).
class TriangleHit {
 public:
  TriangleHit(const SceneDesc& desc, const Mesh& mesh, const Instance* inst, const RayHit& r)
      : desc_(desc), mesh_(mesh), inst_(inst), tri_(mesh.triangles[r.hit.prim_id]), dir_(r.ray.direction), time_(r.ray.time) {
    b1_ = r.hit.uv.x, b2_ = r.hit.uv.y, b0_ = 1.0f - b1_ - b2_;
    if (inst) xform_ = instance_transform(*inst, time_);
    v0_ = world_point(local(tri_.x));
    e1_ = world_point(local(tri_.y)) - v0_, e2_ = world_point(local(tri_.z)) - v0_;
    // Vertex normals (the only users of the normal matrix) go to world space by the inverse transpose.
    if (inst && !mesh.normals.empty()) normal_matrix_ = glm::transpose(glm::inverse(glm::mat3(xform_)));
  }

  // Geometric normal (from the world-space triangle, facing the ray), front side, shading
  // normal. Runs before footprint().
  void normals(SurfacePoint& sp) {
    glm::vec3 ng = glm::cross(e1_, e2_);
    const float ngl = glm::length(ng);
    world_area_ = ngl;  // twice the triangle's area, which footprint() needs
    sp.ng = ngl > 0.0f ? ng / ngl : -dir_;
    // The front is the counter-clockwise side in the mesh's own space (a mirroring instance
    // turns the world-space winding over).
    const bool mirrored = inst_ && glm::determinant(glm::mat3(xform_)) < 0.0f;
    sp.front = (glm::dot(sp.ng, dir_) < 0.0f) != mirrored;
    if (glm::dot(sp.ng, dir_) > 0.0f) sp.ng = -sp.ng;  // double-sided: face the incoming ray
    sp.ns = sp.ng;
    if (mesh_.normals.empty()) return;
    glm::vec3 interp = b0_ * normal(tri_.x) + b1_ * normal(tri_.y) + b2_ * normal(tri_.z);
    if (inst_) interp = normal_matrix_ * interp;
    const float len = glm::length(interp);
    if (len > 0.0f) {
      sp.ns = interp / len;
      if (glm::dot(sp.ns, sp.ng) < 0.0f) sp.ns = -sp.ns, normal_side_ = -1.0f;
    }
  }

  // Shadow rays start on the smooth surface the vertex normals describe (Hanika 2021, "Hacking
  // the shadow terminator"): p moves out along each vertex normal by how far it lies below
  // that vertex's tangent plane, weighted by the barycentrics, so a smooth-shaded low-poly
  // mesh does not shadow itself facet by facet. `error` is point_error().
  void shadow_origin(SurfacePoint& sp, const glm::vec3& error) const {
    sp.origin_shadow = sp.origin;
    if (mesh_.normals.size() != mesh_.positions.size()) return;
    const glm::vec3 vs[3] = {v0_, v0_ + e1_, v0_ + e2_};
    const std::uint32_t ids[3] = {tri_.x, tri_.y, tri_.z};
    const float bs[3] = {b0_, b1_, b2_};
    glm::vec3 lift(0.0f);
    for (int k = 0; k < 3; ++k) {
      glm::vec3 n = normal_matrix_ * normal(ids[k]);
      const float nl = glm::length(n);
      if (!(nl > 0.0f)) continue;
      n *= normal_side_ / nl;
      lift += bs[k] * std::max(0.0f, -glm::dot(sp.p - vs[k], n)) * n;
    }
    if (std::isfinite(lift.x + lift.y + lift.z)) sp.origin_shadow = offset_origin(sp.p + lift, sp.ng, error + gamma_bound(8) * glm::abs(lift));
  }

  // The hit point from the barycentrics of the world-space vertices (more exact than
  // origin + t dir, whose error grows with t), and a bound on its rounding error per axis
  // (pbrt-v4: gamma(7) sum |b_i v_i|, plus the instance transform's gamma(3) (|M| |v| + |t|)).
  glm::vec3 point() const { return b0_ * v0_ + b1_ * (v0_ + e1_) + b2_ * (v0_ + e2_); }
  glm::vec3 point_error() const {
    glm::vec3 err = barycentric_error(v0_, v0_ + e1_, v0_ + e2_, b0_, b1_, b2_);
    if (inst_) {
      const glm::vec3 at = std::abs(b0_) * glm::abs(local(tri_.x)) + std::abs(b1_) * glm::abs(local(tri_.y)) + std::abs(b2_) * glm::abs(local(tri_.z));
      const glm::mat4& m = xform_;
      const glm::mat3 am(glm::abs(m[0]), glm::abs(m[1]), glm::abs(m[2]));
      err += gamma_bound(3) * (am * at + glm::abs(glm::vec3(m[3])));
    }
    return err;
  }

  // Texture lookups share one footprint, the pixel's on the surface: an ellipse `width` metres
  // across and width / cos(view) along the view direction projected onto the surface. The
  // minor axis against the triangle's texel density (texels per metre) gives the MIP level;
  // up to kMaxTaps trilinear taps spread along the major axis filter the rest (anisotropic
  // filtering, as GPUs do), so lines seen at grazing angles stay sharp across. Returns the
  // major axis in world space (zero when the footprint is round).
  glm::vec3 footprint(const SurfacePoint& sp, float width) {
    constexpr int kMaxTaps = 8;
    width_ = width;
    const float cos_view = std::max(std::abs(glm::dot(sp.ng, dir_)), 0.05f);
    const float ratio = 1.0f / cos_view;
    const glm::vec3 along = dir_ - sp.ng * glm::dot(dir_, sp.ng);  // the major axis, in the surface plane
    // World vector w in the triangle's plane -> barycentric-edge weights (s, t): w = s e1 + t e2.
    const float g11 = glm::dot(e1_, e1_), g12 = glm::dot(e1_, e2_), g22 = glm::dot(e2_, e2_), gdet = g11 * g22 - g12 * g12;
    const bool anisotropic = ratio > 1.5f && gdet > 0.0f && glm::dot(along, along) > 0.0f;
    if (!anisotropic) return glm::vec3(0.0f);
    const glm::vec3 a = glm::normalize(along) * (width * ratio);
    const float ae1 = glm::dot(a, e1_), ae2 = glm::dot(a, e2_);
    major_st_ = glm::vec2(g22 * ae1 - g12 * ae2, g11 * ae2 - g12 * ae1) / gdet;
    taps_ = std::min(static_cast<int>(std::ceil(ratio)), kMaxTaps);
    tap_widen_ = ratio / static_cast<float>(taps_);  // taps further apart than the minor width
    return a;
  }

  // A texture reference filtered over the footprint; its uv edge vectors in *duv1 / *duv2.
  // (The test for "no texture" inline: most maps of most materials are absent.)
  std::optional<glm::vec4> lookup(const TextureRef& ref, glm::vec2* duv1 = nullptr, glm::vec2* duv2 = nullptr) const {
    if (ref.texture < 0) return std::nullopt;
    return lookup_texture(ref, duv1, duv2);
  }
  std::optional<glm::vec4> lookup_texture(const TextureRef& ref, glm::vec2* duv1, glm::vec2* duv2) const {
    if (static_cast<std::size_t>(ref.texture) >= desc_.textures.size()) return std::nullopt;
    const std::vector<glm::vec2>& uvs = ref.uv == 1 ? mesh_.uv1 : mesh_.uv0;
    if (uvs.empty()) return std::nullopt;
    const Texture& tex = desc_.textures[static_cast<std::size_t>(ref.texture)];
    const glm::vec2 uv = ref.apply(b0_ * uvs[tri_.x] + b1_ * uvs[tri_.y] + b2_ * uvs[tri_.z]);
    const glm::vec2 size(static_cast<float>(tex.width()), static_cast<float>(tex.height()));
    const glm::vec2 d1 = ref.apply_delta(uvs[tri_.y] - uvs[tri_.x]), d2 = ref.apply_delta(uvs[tri_.z] - uvs[tri_.x]);
    if (duv1) *duv1 = d1;
    if (duv2) *duv2 = d2;
    const float texel_area = std::abs(d1.x * d2.y - d1.y * d2.x) * size.x * size.y;
    const float density = world_area_ > 0.0f ? std::sqrt(texel_area / world_area_) : 0.0f;
    const float level = mip_level(std::max(width_ * std::max(tap_widen_, 1.0f) * density, 1e-8f));
    if (taps_ == 1) return tex.sample(uv, level);
    const glm::vec2 major = major_st_.x * d1 + major_st_.y * d2;  // the major axis in uv
    glm::vec4 sum(0.0f);
    for (int k = 0; k < taps_; ++k) sum += tex.sample(uv + major * ((static_cast<float>(k) + 0.5f) / static_cast<float>(taps_) - 0.5f), level);
    return sum / static_cast<float>(taps_);
  }

  // A normal map tilts `n` (unit, ng's side) in the tangent frame: the mesh's per-vertex
  // tangents (glTF TANGENT, or generated by the loader), else the triangle's frame from its uv
  // derivatives; orthogonalised against n. Red tilts towards +u, green up the image (towards
  // -v), as glTF defines. n is kept where the result is not finite or faces away from ng.
  glm::vec3 perturb(const TextureRef& map, float strength, const glm::vec3& n, const glm::vec3& ng) const {
    glm::vec2 d1, d2;
    const std::optional<glm::vec4> nm = lookup(map, &d1, &d2);
    if (!nm) return n;
    glm::vec3 t(0.0f);
    float handedness = 1.0f;
    if (mesh_.tangents.size() == mesh_.positions.size()) {
      t = glm::vec3(b0_ * mesh_.tangents[tri_.x] + b1_ * mesh_.tangents[tri_.y] + b2_ * mesh_.tangents[tri_.z]);
      handedness = mesh_.tangents[tri_.x].w < 0.0f ? -1.0f : 1.0f;
      if (inst_) {
        const glm::mat3 m(xform_);
        t = m * t;
        if (glm::determinant(m) < 0.0f) handedness = -handedness;
      }
    } else {
      const float det = d1.x * d2.y - d1.y * d2.x;
      if (!(std::abs(det) > 1e-20f)) return n;
      t = (e1_ * d2.y - e2_ * d1.y) / det;
      const glm::vec3 b = (e2_ * d1.x - e1_ * d2.x) / det;
      handedness = glm::dot(glm::cross(n, t), b) > 0.0f ? -1.0f : 1.0f;  // bitangent along -v
    }
    t = t - n * glm::dot(n, t);
    const float tl = glm::length(t);
    if (!(tl > 0.0f)) return n;
    t /= tl;
    const glm::vec3 bb = handedness * glm::cross(n, t);
    const glm::vec3 tn(strength * (2.0f * nm->r - 1.0f), strength * (2.0f * nm->g - 1.0f), 2.0f * nm->b - 1.0f);
    const glm::vec3 out = glm::normalize(tn.x * t + tn.y * bb + tn.z * n);
    return std::isfinite(out.x + out.y + out.z) && glm::dot(out, ng) > 0.0f ? out : n;
  }

  // The emissive texture at the hit times the coverage of glTF's alpha modes (0 or 1 for MASK,
  // alpha for BLEND, as the hit filters see it).
  glm::vec3 emission_and_coverage(const Material& mat) const {
    glm::vec3 e(1.0f);
    if (auto t = lookup(mat.emissive_map)) e = glm::vec3(*t);
    if (mat.alpha_mode == Material::Alpha::kOpaque) return e;
    float alpha = mat.base_alpha;
    if (auto c = lookup(mat.base_color_map)) alpha *= c->a;
    if (mesh_.colors.size() == mesh_.positions.size()) alpha *= b0_ * mesh_.colors[tri_.x].a + b1_ * mesh_.colors[tri_.y].a + b2_ * mesh_.colors[tri_.z].a;
    if (mat.alpha_mode == Material::Alpha::kMask) return alpha < mat.alpha_cutoff ? glm::vec3(0.0f) : e;
    return e * std::clamp(alpha, 0.0f, 1.0f);
  }

  // Every map of `mat` on the factors already in sp (base colour, COLOR_0, metallic-roughness,
  // emission, occlusion, the normal maps, the PBR extensions).
  void apply_maps(SurfacePoint& sp, const Material& mat) const {
    if (auto c = lookup(mat.base_color_map)) sp.albedo *= glm::vec3(*c);
    if (mesh_.colors.size() == mesh_.positions.size()) {
      sp.albedo *= glm::vec3(b0_ * mesh_.colors[tri_.x] + b1_ * mesh_.colors[tri_.y] + b2_ * mesh_.colors[tri_.z]);
    }
    if (auto mr = lookup(mat.metallic_roughness_map)) {
      sp.roughness *= mr->g;
      sp.metallic *= mr->b;
    }
    if (auto e = lookup(mat.emissive_map)) sp.emission *= glm::vec3(*e);
    if (auto ao = lookup(mat.occlusion_map)) sp.occlusion = 1.0f + mat.occlusion_strength * (ao->r - 1.0f);
    sp.nc = sp.ns;  // the coat's normal: the vertex normal unless it has a normal map of its own
    sp.ns = ensure_valid_reflection(sp.ng, -dir_, perturb(mat.normal_map, mat.normal_scale, sp.ns, sp.ng));
    if (auto t = lookup(mat.specular_map)) sp.specular *= t->a;
    if (auto t = lookup(mat.specular_color_map)) sp.specular_color *= glm::vec3(*t);
    if (auto t = lookup(mat.transmission_map)) sp.transmission *= t->r;
    if (auto t = lookup(mat.thickness_map)) sp.thickness *= t->g;
    if (auto t = lookup(mat.clearcoat_map)) sp.clearcoat *= t->r;
    if (auto t = lookup(mat.clearcoat_roughness_map)) sp.clearcoat_roughness *= t->g;
    if (sp.clearcoat > 0.0f) sp.nc = ensure_valid_reflection(sp.ng, -dir_, perturb(mat.clearcoat_normal_map, 1.0f, sp.nc, sp.ng));
    if (auto t = lookup(mat.sheen_color_map)) sp.sheen_color *= glm::vec3(*t);
    if (auto t = lookup(mat.sheen_roughness_map)) sp.sheen_roughness *= t->a;
  }

 private:
  // log2(x), kept for the next map: a hit's maps mostly share their size and uv set, so their level.
  float mip_level(float x) const {
    if (x != last_x_) last_x_ = x, last_level_ = portable::log2(x);  // (NaN never matches)
    return last_level_;
  }
  glm::vec3 world_point(const glm::vec3& q) const { return inst_ ? glm::vec3(xform_ * glm::vec4(q, 1.0f)) : q; }
  // A vertex's object-space position and normal at the ray's time (motion blur steps).
  // (Without motion steps, the frame-time arrays directly: no call per vertex.)
  glm::vec3 local(std::uint32_t i) const { return mesh_.step_positions.size() < 2 ? mesh_.positions[i] : mesh_position(mesh_, i, time_); }
  glm::vec3 normal(std::uint32_t i) const { return mesh_.step_normals.size() < 2 ? mesh_.normals[i] : mesh_normal(mesh_, i, time_); }

  const SceneDesc& desc_;
  const Mesh& mesh_;
  const Instance* inst_;
  glm::uvec3 tri_;
  glm::vec3 dir_, v0_{0.0f}, e1_{0.0f}, e2_{0.0f};
  float time_ = 0.0f;          // the ray's time in [0, 1] across the shutter
  glm::mat4 xform_{1.0f};      // the instance's transform at that time
  float b0_ = 0.0f, b1_ = 0.0f, b2_ = 0.0f;
  glm::mat3 normal_matrix_{1.0f};
  float normal_side_ = 1.0f;  // -1: the vertex normals point away from the side the ray came from
  float width_ = 0.0f, world_area_ = 0.0f, tap_widen_ = 1.0f;
  int taps_ = 1;
  glm::vec2 major_st_{0.0f};
  mutable float last_x_ = std::numeric_limits<float>::quiet_NaN(), last_level_ = 0.0f;  // mip_level's
};

}  // namespace

SurfacePoint surface_at(const SceneDesc& desc, const RayHit& r, float pixel_angle, float distance_before, float pixel_size) {
  SurfacePoint sp;
  // Direct hit, or a hit on an instance of a prototype (object space -> world by its transform).
  const auto [mesh_ptr, inst] = hit_mesh(desc, r);
  const Mesh& mesh = *mesh_ptr;
  sp.mesh = &mesh;
  sp.object = inst ? r.hit.inst_id : r.hit.geom_id;
  sp.p = r.ray.origin + r.ray.tfar * r.ray.direction;
  if (mesh.kind != Mesh::Kind::kTriangles) return strand_at(desc, mesh, r, sp);
  TriangleHit hit(desc, mesh, inst, r);
  hit.normals(sp);
  const Material& mat = material_of(desc, mesh);
  take_factors(sp, mat);  // then textures multiply them
  sp.p = hit.point();
  const glm::vec3 error = hit.point_error();
  set_origins(sp, error);
  hit.shadow_origin(sp, error);
  const float width = pixel_size + (distance_before + r.ray.tfar) * pixel_angle;
  const glm::vec3 major = hit.footprint(sp, width);
  sp.albedo = pattern_albedo(mat, sp, width, major);
  hit.apply_maps(sp, mat);
  return sp;
}

namespace {

Ray lens_ray(const Camera& camera, std::uint32_t frame, std::uint32_t px, std::uint32_t py, std::uint32_t si, float x, float y) {
  Ray r;
  if (camera.aperture_radius() > 0.0) {
    const SamplePair lens = sample_pair(frame, px, py, si, kDimLens);
    camera.ray(x, y, lens.u0, lens.u1, r.origin, r.direction);
  } else {
    r.origin = camera.origin(x, y);
    r.direction = camera.direction(x, y);
  }
  r.tfar = std::numeric_limits<float>::infinity();
  return r;
}

}  // namespace

Ray camera_ray(const Camera& camera, const RenderSettings& settings, std::uint32_t px, std::uint32_t py, std::uint32_t si, float x, float y) {
  if (!settings.camera_at) return lens_ray(camera, settings.frame, px, py, si, x, y);
  const float time = sample_value(settings.frame, px, py, si, kDimTime);
  Ray r = lens_ray(settings.camera_at(time), settings.frame, px, py, si, x, y);
  r.time = time;
  return r;
}

glm::vec3 emitted_radiance(const SceneDesc& desc, const RayHit& r) {
  const auto [mesh_ptr, inst] = hit_mesh(desc, r);
  const Mesh& mesh = *mesh_ptr;
  if (mesh.kind != Mesh::Kind::kTriangles || mesh.material >= desc.materials.size()) return glm::vec3(0.0f);
  const Material& mat = desc.materials[mesh.material];
  SurfacePoint sp;
  TriangleHit hit(desc, mesh, inst, r);
  hit.normals(sp);
  if (!mat.double_sided && !sp.front) return glm::vec3(0.0f);
  take_factors(sp, mat);
  hit.footprint(sp, 0.0f);  // the finest level: the radiance at the point
  return sp.emission * hit.emission_and_coverage(mat);
}

namespace {

float ggx_d(float a2, float nh) {
  const float dd = nh * nh * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * dd * dd);
}
float smith_g1(float a2, float c) {
  c = std::abs(c);
  return 2.0f * c / (c + std::sqrt(a2 + (1.0f - a2) * c * c));
}
// A GGX microfacet normal about n: cos^2(theta_h) = (1 - u) / (1 + (a^2 - 1) u).
glm::vec3 ggx_normal(const glm::vec3& n, float a2, float u1, float u2) {
  const float c2 = (1.0f - u1) / (1.0f + (a2 - 1.0f) * u1);
  const float c = std::sqrt(std::max(c2, 0.0f)), sn = std::sqrt(std::max(1.0f - c2, 0.0f));
  glm::vec3 t, b;
  basis(n, t, b);
  float sin_phi, cos_phi;
  sincos_turns(u2, sin_phi, cos_phi);
  return glm::normalize(sn * cos_phi * t + sn * sin_phi * b + c * n);
}
// A GGX reflection lobe with a constant factor: f cos (F applied by the caller) and its pdf.
float ggx_reflect_eval(const glm::vec3& n, float a2, const glm::vec3& wo, const glm::vec3& wi, float* pdf) {
  const float ci = glm::dot(n, wi), co = glm::dot(n, wo);
  if (!(ci > 0.0f) || !(co > 0.0f)) return *pdf = 0.0f;
  const glm::vec3 h = glm::normalize(wi + wo);
  const float nh = glm::dot(n, h), d = ggx_d(a2, nh);
  *pdf = d * nh / (4.0f * std::max(glm::dot(wo, h), 1e-8f));
  return d * smith_g1(a2, ci) * smith_g1(a2, co) / (4.0f * co);
}

// Charlie sheen (Estevez and Kulla 2017) with Ashikhmin's visibility: f cos without colour.
float sheen_eval(const glm::vec3& n, float alpha, const glm::vec3& wo, const glm::vec3& wi) {
  const float ci = glm::dot(n, wi), co = glm::dot(n, wo);
  if (!(ci > 0.0f) || !(co > 0.0f)) return 0.0f;
  const glm::vec3 h = glm::normalize(wi + wo);
  const float nh = std::clamp(glm::dot(n, h), 0.0f, 1.0f), sin2 = std::max(1.0f - nh * nh, 0.0f);
  const float inv = 1.0f / alpha;
  const float d = (2.0f + inv) * portable::pow(sin2, 0.5f * inv) / (2.0f * kPi);
  return d / (4.0f * (ci + co - ci * co)) * ci;
}
constexpr float kSheenAlphaMin = 0.07f;

// Directional albedo E(cos_o, alpha) of the sheen lobe, integrated once by midpoint quadrature
// over the hemisphere (cosine-weighted in theta, uniform in phi) on a 32 x 16 table.
float sheen_albedo(float cos_o, float alpha) {
  constexpr int kCos = 32, kAlpha = 16, kTheta = 48, kPhi = 48;
  static const std::vector<float> table = [] {
    std::vector<float> t(kCos * kAlpha);
    const glm::vec3 n(0, 0, 1);
    for (int a = 0; a < kAlpha; ++a) {
      const float alpha_a = kSheenAlphaMin + (1.0f - kSheenAlphaMin) * static_cast<float>(a) / (kAlpha - 1);
      for (int c = 0; c < kCos; ++c) {
        const float co = std::max(static_cast<float>(c) / (kCos - 1), 1e-3f);
        const glm::vec3 wo(std::sqrt(1.0f - co * co), 0.0f, co);
        double sum = 0.0;
        for (int i = 0; i < kTheta; ++i)
          for (int j = 0; j < kPhi; ++j) {
            // Cosine-weighted directions: pdf cos / pi, so E = mean(f cos / pdf) = mean(pi f).
            const float u1 = (static_cast<float>(i) + 0.5f) / kTheta, u2 = (static_cast<float>(j) + 0.5f) / kPhi;
            const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
            const glm::vec3 wi(r * portable::cos(phi), r * portable::sin(phi), std::sqrt(1.0f - u1));
            sum += kPi * sheen_eval(n, alpha_a, wo, wi) / std::max(wi.z, 1e-6f);
          }
        t[static_cast<std::size_t>(a * kCos + c)] = static_cast<float>(sum / (kTheta * kPhi));
      }
    }
    return t;
  }();
  const float x = std::clamp(cos_o, 0.0f, 1.0f) * (kCos - 1);
  const float y = std::clamp((alpha - kSheenAlphaMin) / (1.0f - kSheenAlphaMin), 0.0f, 1.0f) * (kAlpha - 1);
  const int x0 = std::min(static_cast<int>(x), kCos - 2), y0 = std::min(static_cast<int>(y), kAlpha - 2);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  auto at = [&](int a, int c) { return table[static_cast<std::size_t>(a * kCos + c)]; };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) + fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

float schlick(float f0, float c) {
  const float k = 1.0f - std::clamp(c, 0.0f, 1.0f);
  return f0 + (1.0f - f0) * (k * k * k * k * k);
}

}  // namespace

float dielectric_fresnel(float cos_i, float eta) {
  cos_i = std::clamp(std::abs(cos_i), 0.0f, 1.0f);
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

glm::vec3 absorption(const Material& m) {
  if (!(m.attenuation_distance > 0.0f)) return glm::vec3(0.0f);
  return -portable::log(glm::max(m.attenuation_color, glm::vec3(1e-6f))) / m.attenuation_distance;
}

glm::vec3 pass_through_weight(const SurfacePoint& sp, const glm::vec3& dir) {
  const float a_g = glass_weight(sp);
  if (!(a_g > 0.0f) || !thin_walled(sp)) return glm::vec3(0.0f);
  const float c = std::abs(glm::dot(sp.ns, dir));
  float under = 1.0f;  // what coat and sheen let through
  if (sp.clearcoat > 0.0f) under *= 1.0f - sp.clearcoat * schlick(0.04f, std::abs(glm::dot(sp.nc, dir)));
  const float sheen = std::max({sp.sheen_color.r, sp.sheen_color.g, sp.sheen_color.b});
  if (sheen > 0.0f) under *= 1.0f - sheen * sheen_albedo(c, std::max(sp.sheen_roughness * sp.sheen_roughness, kSheenAlphaMin));
  const float f = sp.material->ior == 1.0f ? 0.0f : dielectric_fresnel(c, sp.material->ior);
  return under * a_g * (1.0f - f) * sp.albedo;
}

bool has_thin_glass(const SceneDesc& desc) {
  return std::any_of(desc.materials.begin(), desc.materials.end(), [](const Material& m) { return m.transmission > 0.0f; });
}

namespace {

void add_rays(FrameStats& stats, RayClass c, std::size_t n, std::chrono::steady_clock::time_point t0) {
  stats.trace_s[c] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats.class_rays[c] += n;
  (c == kShadowRays ? stats.shadow_rays : c == kSkyRays ? stats.sky_rays : stats.camera_rays) += n;
}

}  // namespace

void trace(const RayScene& scene, std::span<RayHit> rays, bool coherent, RayClass c, FrameStats& stats) {
  const auto t0 = std::chrono::steady_clock::now();
  scene.intersect(rays, coherent);
  add_rays(stats, c, rays.size(), t0);
}

void trace(const RayScene& scene, std::span<Ray> rays, bool coherent, RayClass c, FrameStats& stats) {
  const auto t0 = std::chrono::steady_clock::now();
  scene.occluded(rays, coherent);
  add_rays(stats, c, rays.size(), t0);
}

void shadow_transmittance(const RayScene& scene, std::span<Ray> rays, std::span<glm::vec3> value, bool coherent, RayClass c,
                          FrameStats& count) {
  const SceneDesc& desc = scene.desc();
  if (!has_thin_glass(desc)) {
    trace(scene, rays, coherent, c, count);
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (rays[i].tfar < 0.0f) value[i] = glm::vec3(0.0f);
    return;
  }
  // Closest hits, layer by layer: thin glass attenuates and lets the ray go on from its far
  // side; anything else stops it.
  constexpr int kMaxLayers = 16;
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (rays[i].tfar >= 0.0f) active.push_back(i);
  std::vector<RayHit> hits;
  for (int layer = 0; layer < kMaxLayers && !active.empty(); ++layer) {
    hits.assign(active.size(), RayHit{});
    for (std::size_t k = 0; k < active.size(); ++k) hits[k].ray = rays[active[k]];
    trace(scene, hits, coherent && layer == 0, c, count);
    std::vector<std::size_t> next;
    for (std::size_t k = 0; k < active.size(); ++k) {
      const std::size_t i = active[k];
      if (hits[k].hit.geom_id == kNoHit) continue;  // reached its end: transmitted
      const SurfacePoint sp = surface_at(desc, hits[k], 0.0f, 0.0f);
      const glm::vec3 w = pass_through_weight(sp, rays[i].direction);
      value[i] *= w;
      if (!(w.x + w.y + w.z > 0.0f)) {
        rays[i].tfar = -std::numeric_limits<float>::infinity();
        continue;
      }
      rays[i].origin = sp.origin_back;
      rays[i].tfar -= hits[k].ray.tfar;
      next.push_back(i);
    }
    active.swap(next);
  }
  for (std::size_t i : active) {  // still inside layers: treated as blocked
    value[i] = glm::vec3(0.0f);
    rays[i].tfar = -std::numeric_limits<float>::infinity();
  }
}

Bsdf::Bsdf(const SurfacePoint& sp, const glm::vec3& wo) : n_(sp.ns), wo_(wo), base_(sp.albedo) {
  const Material& m = *sp.material;
  ng_ = sp.ng;
  a_glass_ = glass_weight(sp);
  const float a_opaque = 1.0f - a_glass_;
  metallic_ = a_glass_ > 0.0f ? (a_opaque > 0.0f ? std::clamp(sp.metallic, 0.0f, 1.0f) / a_opaque : 0.0f) : std::clamp(sp.metallic, 0.0f, 1.0f);
  const float r = std::clamp(sp.roughness, 0.03f, 1.0f);
  alpha_ = r * r;
  cos_o_ = glm::dot(n_, wo_);
  const float a2 = alpha_ * alpha_;
  if (cos_o_ > 0.0f) g1_o_ = smith_g1(a2, cos_o_);
  const float s = std::clamp(sp.specular, 0.0f, 1.0f);
  // glTF's dielectric F0: f0(ior) x specular colour (capped at 1) x specular; exactly 0.04 at
  // the default ior 1.5.
  const float f0_ior = m.ior == 1.5f ? 0.04f : ((m.ior - 1.0f) / (m.ior + 1.0f)) * ((m.ior - 1.0f) / (m.ior + 1.0f));
  const glm::vec3 f0_d = sp.specular_color == glm::vec3(1.0f) ? glm::vec3(f0_ior * s) : glm::min(f0_ior * sp.specular_color, glm::vec3(1.0f)) * s;
  f0_ = glm::mix(f0_d, base_, metallic_);
  f90_ = glm::vec3(s + (1.0f - s) * metallic_);
  const float spec = luminance(fresnel(std::max(cos_o_, 0.0f)));
  const float diffuse = (1.0f - metallic_) * luminance(base_) * (1.0f - spec);
  p_spec_ = spec + diffuse > 0.0f ? std::clamp(spec / (spec + diffuse), 0.05f, 0.95f) : 0.5f;
  if (s == 0.0f && metallic_ == 0.0f) p_spec_ = 0.0f;  // pure Lambert
  // Layers over the base: coat, then sheen; under_ is what reaches the base.
  const float co = std::max(cos_o_, 0.0f);
  float w_coat = 0.0f, w_sheen = 0.0f;
  if (sp.clearcoat > 0.0f) {
    nc_ = sp.nc;
    coat_ = std::clamp(sp.clearcoat, 0.0f, 1.0f);
    const float cr = std::clamp(sp.clearcoat_roughness, 0.03f, 1.0f);
    coat_alpha_ = cr * cr;
    w_coat = coat_ * schlick(0.04f, std::max(glm::dot(nc_, wo_), 0.0f));
    under_ = 1.0f - w_coat;
  }
  const float sheen = std::max({sp.sheen_color.r, sp.sheen_color.g, sp.sheen_color.b});
  if (sheen > 0.0f) {
    sheen_ = glm::clamp(sp.sheen_color, 0.0f, 1.0f);
    sheen_alpha_ = std::max(sp.sheen_roughness * sp.sheen_roughness, kSheenAlphaMin);
    const float e = sheen * sheen_albedo(co, sheen_alpha_);
    w_sheen = under_ * e;
    under_ *= 1.0f - e;
  }
  if (a_glass_ > 0.0f) {
    thin_ = thin_walled(sp);
    eta_ = sp.front ? m.ior : 1.0f / m.ior;
    f_thin_ = m.ior == 1.0f ? 0.0f : dielectric_fresnel(co, m.ior);
  }
  // Lobe probabilities: each layer's share of the reflected energy (roughly), the glass by its weight.
  const float w_base = under_ * (a_opaque * std::max(luminance(f0_) + diffuse, 1e-3f) + a_glass_);
  const float total = w_coat + w_sheen + w_base;
  if (total > 0.0f && (w_coat > 0.0f || w_sheen > 0.0f || a_glass_ > 0.0f)) {
    p_coat_ = w_coat / total;
    p_sheen_ = w_sheen / total;
    p_glass_ = under_ * a_glass_ / total;
  }
}

glm::vec3 Bsdf::fresnel(float c) const {
  const float k = 1.0f - std::clamp(c, 0.0f, 1.0f);
  return f0_ + (f90_ - f0_) * (k * k * k * k * k);
}

glm::vec3 Bsdf::eval_opaque(const glm::vec3& wi, float* pdf) const {
  const float ci = glm::dot(n_, wi), co = cos_o_;
  if (pdf) *pdf = 0.0f;
  if (!(ci > 0.0f) || !(co > 0.0f)) return glm::vec3(0.0f);
  const glm::vec3 h = glm::normalize(wi + wo_);
  const glm::vec3 F = fresnel(glm::dot(wi, h));
  glm::vec3 f = (1.0f - metallic_) * (glm::vec3(1.0f) - F) * base_ / kPi;
  if (pdf) *pdf = (1.0f - p_spec_) * ci / kPi;
  if (p_spec_ > 0.0f) {
    const float a2 = alpha_ * alpha_, nh = glm::dot(n_, h);
    const float dd = nh * nh * (a2 - 1.0f) + 1.0f;
    const float D = a2 / (kPi * dd * dd);
    f += D * smith_g1(a2, ci) * g1_o_ * F / (4.0f * ci * co);
    if (pdf) *pdf += p_spec_ * D * nh / (4.0f * std::max(glm::dot(wo_, h), 1e-8f));
  }
  return f * ci;
}

float Bsdf::pdf_opaque(const glm::vec3& wi) const {
  float pdf = 0.0f;
  eval_opaque(wi, &pdf);
  return pdf;
}

glm::vec3 Bsdf::eval_layers(const glm::vec3& wi, float* pdf) const {
  glm::vec3 f(0.0f);
  *pdf = 0.0f;
  if (coat_ > 0.0f) {
    float p = 0.0f;
    const float v = ggx_reflect_eval(nc_, coat_alpha_ * coat_alpha_, wo_, wi, &p);
    if (v > 0.0f) f += glm::vec3(coat_ * schlick(0.04f, glm::dot(wi, glm::normalize(wi + wo_))) * v);
    *pdf += p_coat_ * p;
  }
  if (sheen_alpha_ > 0.0f) {
    f += sheen_ * (1.0f - coat_ * schlick(0.04f, std::max(glm::dot(nc_, wo_), 0.0f))) * sheen_eval(n_, sheen_alpha_, wo_, wi);
    *pdf += p_sheen_ * std::max(glm::dot(n_, wi), 0.0f) / kPi;
  }
  return f;
}

// Glass: reflection on wo's side, refraction (volumetric) on the far side; pdf includes the
// glass lobe's probability within the glass (Fresnel).
glm::vec3 Bsdf::eval_glass(const glm::vec3& wi, float* pdf) const {
  *pdf = 0.0f;
  const float co = cos_o_, ci = glm::dot(n_, wi);
  if (!(co > 0.0f)) return glm::vec3(0.0f);
  const float a2 = alpha_ * alpha_;
  if (ci > 0.0f) {
    if (thin_) {
      const float v = ggx_reflect_eval(n_, a2, wo_, wi, pdf);
      *pdf *= f_thin_;
      return glm::vec3(f_thin_ * v);
    }
    const glm::vec3 h = glm::normalize(wi + wo_);
    const float F = dielectric_fresnel(glm::dot(wo_, h), eta_);
    const float v = ggx_reflect_eval(n_, a2, wo_, wi, pdf);
    *pdf *= F;
    return glm::vec3(F * v);
  }
  if (thin_ || !(ci < 0.0f) || eta_ == 1.0f) return glm::vec3(0.0f);
  // Refraction (pbrt's MicrofacetTransmission in importance mode): h from wo + eta wi.
  glm::vec3 h = wo_ + eta_ * wi;
  const float hl = glm::length(h);
  if (!(hl > 0.0f)) return glm::vec3(0.0f);
  h /= hl;
  if (glm::dot(h, n_) < 0.0f) h = -h;
  const float oh = glm::dot(wo_, h), ih = glm::dot(wi, h);
  if (!(oh > 0.0f) || !(ih < 0.0f)) return glm::vec3(0.0f);  // not a refraction through this facet
  const float F = dielectric_fresnel(oh, eta_);
  const float denom = oh + eta_ * ih;
  const float nh = glm::dot(n_, h), D = ggx_d(a2, nh);
  const float jacobian = eta_ * eta_ * std::abs(ih) / (denom * denom);
  *pdf = (1.0f - F) * D * nh * jacobian;
  const float G = smith_g1(a2, co) * smith_g1(a2, ci);
  return (1.0f - F) * D * G * std::abs(oh) * jacobian / co * base_;
}

glm::vec3 Bsdf::eval(const glm::vec3& wi, float* pdf) const {
  if (p_coat_ == 0.0f && p_sheen_ == 0.0f && a_glass_ == 0.0f) return eval_opaque(wi, pdf);
  float p_layers = 0.0f, p_glass = 0.0f, p_base = 0.0f;
  glm::vec3 f = eval_layers(wi, &p_layers);
  if (a_glass_ < 1.0f) {
    f += under_ * (1.0f - a_glass_) * eval_opaque(wi, pdf ? &p_base : nullptr);
  } else if (pdf) {
    p_base = pdf_opaque(wi);
  }
  if (a_glass_ > 0.0f) f += under_ * a_glass_ * eval_glass(wi, &p_glass);
  if (pdf) {
    const float p_opaque = 1.0f - p_coat_ - p_sheen_ - p_glass_;
    *pdf = p_layers + p_glass_ * p_glass + (p_opaque > 0.0f ? p_opaque * p_base : 0.0f);
  }
  return f;
}

float Bsdf::pdf(const glm::vec3& wi) const {
  float p = 0.0f;
  eval(wi, &p);
  return p;
}

BsdfSample Bsdf::sample_opaque(float u_lobe, float u1, float u2) const {
  BsdfSample s;
  if (u_lobe < p_spec_) {
    const glm::vec3 h = ggx_normal(n_, alpha_ * alpha_, u1, u2);
    s.wi = glm::reflect(-wo_, h);
  } else {
    s.wi = cosine_direction(n_, u1, u2);
  }
  return s;
}

BsdfSample Bsdf::sample_glass(float u_lobe, float u1, float u2) const {
  BsdfSample s;
  const float a2 = alpha_ * alpha_;
  if (thin_ || eta_ == 1.0f) {
    const float f = thin_ ? f_thin_ : 0.0f;
    if (u_lobe < f) {
      s.wi = glm::reflect(-wo_, ggx_normal(n_, a2, u1, u2));
      if (!(glm::dot(s.wi, n_) > 0.0f)) s.wi = glm::vec3(0.0f);  // below the surface: no sample
      return s;
    }
    // Straight through: a delta event of probability p_glass (1 - f) within the mixture.
    s.wi = -wo_;
    s.pass = s.transmitted = true;
    s.pdf = p_glass_ * (1.0f - f);
    s.weight = s.pdf > 0.0f ? under_ * a_glass_ * (1.0f - f) * base_ / s.pdf : glm::vec3(0.0f);
    return s;
  }
  const glm::vec3 h = ggx_normal(n_, a2, u1, u2);
  const float oh = glm::dot(wo_, h);
  const float F = dielectric_fresnel(oh, eta_);
  // Each sample must land on its own side of the surface, where pdf() counts it (a steep
  // microfacet can send a reflection below or a refraction above: no sample).
  if (u_lobe < F) {
    s.wi = glm::reflect(-wo_, h);
    if (!(glm::dot(s.wi, n_) > 0.0f)) s.wi = glm::vec3(0.0f);
  } else {
    s.wi = glm::refract(-wo_, h, 1.0f / eta_);  // zero at total internal reflection (where F = 1: not reached)
    if (!(glm::dot(s.wi, n_) < 0.0f)) s.wi = glm::vec3(0.0f);
    s.transmitted = true;
  }
  return s;
}

BsdfSample Bsdf::sample(float u_lobe, float u1, float u2) const {
  if (!(cos_o_ > 0.0f)) return BsdfSample{};
  BsdfSample s;
  if (p_coat_ == 0.0f && p_sheen_ == 0.0f && a_glass_ == 0.0f) {
    s = sample_opaque(u_lobe, u1, u2);
  } else if (u_lobe < p_coat_) {
    s.wi = glm::reflect(-wo_, ggx_normal(nc_, coat_alpha_ * coat_alpha_, u1, u2));
  } else if (u_lobe < p_coat_ + p_sheen_) {
    s.wi = cosine_direction(n_, u1, u2);
  } else if (u_lobe < p_coat_ + p_sheen_ + p_glass_) {
    s = sample_glass((u_lobe - p_coat_ - p_sheen_) / p_glass_, u1, u2);
    if (s.pass) return s;
  } else {
    const float p_opaque = 1.0f - p_coat_ - p_sheen_ - p_glass_;
    s = sample_opaque(std::min((u_lobe - p_coat_ - p_sheen_ - p_glass_) / p_opaque, 0.99999994f), u1, u2);
  }
  if (glm::dot(s.wi, s.wi) == 0.0f) return BsdfSample{};
  s.transmitted = glm::dot(s.wi, ng_) < 0.0f && a_glass_ > 0.0f && !thin_;
  const glm::vec3 f = eval(s.wi, &s.pdf);
  if (!(s.pdf > 0.0f)) return BsdfSample{};
  s.weight = f / s.pdf;
  return s;
}

}  // namespace renderer
