#include "renderer/shading.h"

#include "renderer/error.h"
#include "renderer/integrator.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <limits>
#include <string>
#include <cmath>
#include <numbers>
#include <optional>

namespace renderer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

}  // namespace

void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  // Duff et al. 2017.
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

glm::vec3 cosine_direction(const glm::vec3& n, float u1, float u2) {
  glm::vec3 t, b;
  basis(n, t, b);
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
  return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + z * n);
}

glm::vec3 cone_direction(const glm::vec3& axis, float cos_max, float u1, float u2) {
  glm::vec3 t, b;
  basis(axis, t, b);
  const float c = 1.0f - u1 * (1.0f - cos_max);
  const float s = std::sqrt(std::max(0.0f, 1.0f - c * c)), phi = 2.0f * kPi * u2;
  return glm::normalize(s * std::cos(phi) * t + s * std::sin(phi) * b + c * axis);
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
      const float ci = std::cos(light.inner_cone), co = std::cos(light.outer_cone);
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
  });
}

FrameConstants frame_constants(const SceneDesc& desc, const Camera& camera) {
  FrameConstants c;
  c.sun_dir = glm::normalize(desc.sun.direction);
  c.sun_cos_max = std::cos(std::max(desc.sun.angular_radius_rad, 1e-5f));
  c.sun_on = desc.sun.irradiance.x + desc.sun.irradiance.y + desc.sun.irradiance.z > 0.0f;
  c.forward = camera.forward();
  c.pixel_angle = camera.pixel_angle();
  c.pixel_size = camera.pixel_size();
  return c;
}

SurfacePoint surface_at(const SceneDesc& desc, const RayHit& r, float pixel_angle, float distance_before, float pixel_size) {
  static const Material kFallback;
  SurfacePoint sp;
  // Direct hit, or a hit on an instance of a prototype (object space -> world by its transform).
  const bool instanced = r.hit.inst_id != kNoHit && r.hit.inst_id >= desc.meshes.size();
  const Instance* inst = instanced ? &desc.instances[r.hit.inst_id - desc.meshes.size()] : nullptr;
  const Mesh& mesh = instanced ? desc.meshes[inst->mesh] : desc.meshes[r.hit.geom_id];
  sp.mesh = &mesh;
  sp.object = instanced ? r.hit.inst_id : r.hit.geom_id;
  const glm::vec3 dir = r.ray.direction;
  sp.p = r.ray.origin + r.ray.tfar * dir;
  const glm::uvec3 tri = mesh.triangles[r.hit.prim_id];
  const float b1 = r.hit.uv.x, b2 = r.hit.uv.y, b0 = 1.0f - b1 - b2;
  auto world_point = [&](const glm::vec3& q) { return instanced ? glm::vec3(inst->transform * glm::vec4(q, 1.0f)) : q; };
  const glm::vec3 v0 = world_point(mesh.positions[tri.x]);
  const glm::vec3 e1 = world_point(mesh.positions[tri.y]) - v0, e2 = world_point(mesh.positions[tri.z]) - v0;
  // The geometric normal from the world-space triangle (the same for direct and instance hits).
  glm::vec3 ng = glm::cross(e1, e2);
  const float ngl = glm::length(ng);
  sp.ng = ngl > 0.0f ? ng / ngl : -dir;
  if (glm::dot(sp.ng, dir) > 0.0f) sp.ng = -sp.ng;  // double-sided: face the incoming ray
  sp.ns = sp.ng;
  if (!mesh.normals.empty()) {
    glm::vec3 interp = b0 * mesh.normals[tri.x] + b1 * mesh.normals[tri.y] + b2 * mesh.normals[tri.z];
    if (instanced) interp = glm::transpose(glm::inverse(glm::mat3(inst->transform))) * interp;
    const float len = glm::length(interp);
    if (len > 0.0f) {
      sp.ns = interp / len;
      if (glm::dot(sp.ns, sp.ng) < 0.0f) sp.ns = -sp.ns;
    }
  }
  const Material& mat = mesh.material < desc.materials.size() ? desc.materials[mesh.material] : kFallback;
  sp.material = &mat;
  const float scale = 1.0f + std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  sp.origin = sp.p + sp.ng * (2e-5f * scale);
  sp.albedo = surface_albedo(mat, sp.p, sp.ns);
  sp.metallic = mat.metallic;
  sp.roughness = mat.roughness;
  sp.emission = mat.emissive;
  // Texture lookups share one footprint: the pixel's footprint on the surface against the
  // triangle's texel density (texels per metre) gives the MIP level.
  const float world_area = glm::length(glm::cross(e1, e2));
  const float cos_view = std::max(std::abs(glm::dot(sp.ng, dir)), 0.05f);
  const float footprint = (pixel_size + (distance_before + r.ray.tfar) * pixel_angle) / std::sqrt(cos_view);
  auto lookup = [&](const TextureRef& ref, glm::vec2* duv1 = nullptr, glm::vec2* duv2 = nullptr) -> std::optional<glm::vec4> {
    if (ref.texture < 0 || static_cast<std::size_t>(ref.texture) >= desc.textures.size()) return std::nullopt;
    const std::vector<glm::vec2>& uvs = ref.uv == 1 ? mesh.uv1 : mesh.uv0;
    if (uvs.empty()) return std::nullopt;
    const Texture& tex = desc.textures[static_cast<std::size_t>(ref.texture)];
    const glm::vec2 uv = ref.apply(b0 * uvs[tri.x] + b1 * uvs[tri.y] + b2 * uvs[tri.z]);
    const glm::vec2 size(static_cast<float>(tex.width()), static_cast<float>(tex.height()));
    const glm::vec2 d1 = ref.apply_delta(uvs[tri.y] - uvs[tri.x]), d2 = ref.apply_delta(uvs[tri.z] - uvs[tri.x]);
    if (duv1) *duv1 = d1;
    if (duv2) *duv2 = d2;
    const float texel_area = std::abs(d1.x * d2.y - d1.y * d2.x) * size.x * size.y;
    const float density = world_area > 0.0f ? std::sqrt(texel_area / world_area) : 0.0f;
    return tex.sample(uv, std::log2(std::max(footprint * density, 1e-8f)));
  };
  if (auto c = lookup(mat.base_color_map)) sp.albedo *= glm::vec3(*c);
  if (mesh.colors.size() == mesh.positions.size()) sp.albedo *= glm::vec3(b0 * mesh.colors[tri.x] + b1 * mesh.colors[tri.y] + b2 * mesh.colors[tri.z]);
  if (auto mr = lookup(mat.metallic_roughness_map)) {
    sp.roughness *= mr->g;
    sp.metallic *= mr->b;
  }
  if (auto e = lookup(mat.emissive_map)) sp.emission *= glm::vec3(*e);
  if (auto ao = lookup(mat.occlusion_map)) sp.occlusion = 1.0f + mat.occlusion_strength * (ao->r - 1.0f);
  glm::vec2 d1, d2;
  if (auto nm = lookup(mat.normal_map, &d1, &d2)) {
    // Tangent frame: the mesh's per-vertex tangents (glTF TANGENT, or generated by the loader),
    // else the triangle's frame from its uv derivatives; orthogonalised against the shading
    // normal. Red tilts towards +u, green up the image (towards -v), as glTF defines.
    glm::vec3 t(0.0f);
    float handedness = 1.0f;
    bool have_frame = false;
    if (mesh.tangents.size() == mesh.positions.size()) {
      const glm::vec4 t4 = b0 * mesh.tangents[tri.x] + b1 * mesh.tangents[tri.y] + b2 * mesh.tangents[tri.z];
      t = glm::vec3(t4);
      handedness = mesh.tangents[tri.x].w < 0.0f ? -1.0f : 1.0f;
      if (instanced) {
        const glm::mat3 m(inst->transform);
        t = m * t;
        if (glm::determinant(m) < 0.0f) handedness = -handedness;
      }
      have_frame = true;
    } else {
      const float det = d1.x * d2.y - d1.y * d2.x;
      if (std::abs(det) > 1e-20f) {
        t = (e1 * d2.y - e2 * d1.y) / det;
        const glm::vec3 b = (e2 * d1.x - e1 * d2.x) / det;
        handedness = glm::dot(glm::cross(sp.ns, t), b) > 0.0f ? -1.0f : 1.0f;  // bitangent along -v
        have_frame = true;
      }
    }
    if (have_frame) {
      t = t - sp.ns * glm::dot(sp.ns, t);
      const float tl = glm::length(t);
      if (tl > 0.0f) {
        t /= tl;
        const glm::vec3 bb = handedness * glm::cross(sp.ns, t);
        const glm::vec3 tn(mat.normal_scale * (2.0f * nm->r - 1.0f), mat.normal_scale * (2.0f * nm->g - 1.0f), 2.0f * nm->b - 1.0f);
        const glm::vec3 n = glm::normalize(tn.x * t + tn.y * bb + tn.z * sp.ns);
        if (std::isfinite(n.x + n.y + n.z) && glm::dot(n, sp.ng) > 0.0f) sp.ns = n;
      }
    }
  }
  return sp;
}

Bsdf::Bsdf(const SurfacePoint& sp, const glm::vec3& wo) : n_(sp.ns), wo_(wo), base_(sp.albedo) {
  const Material& m = *sp.material;
  metallic_ = std::clamp(sp.metallic, 0.0f, 1.0f);
  const float r = std::clamp(sp.roughness, 0.03f, 1.0f);
  alpha_ = r * r;
  const float s = std::clamp(m.specular, 0.0f, 1.0f);
  f0_ = glm::mix(glm::vec3(0.04f * s), base_, metallic_);
  f90_ = glm::vec3(s + (1.0f - s) * metallic_);
  const float spec = luminance(fresnel(std::max(glm::dot(n_, wo_), 0.0f)));
  const float diffuse = (1.0f - metallic_) * luminance(base_) * (1.0f - spec);
  p_spec_ = spec + diffuse > 0.0f ? std::clamp(spec / (spec + diffuse), 0.05f, 0.95f) : 0.5f;
  if (s == 0.0f && metallic_ == 0.0f) p_spec_ = 0.0f;  // pure Lambert
}

glm::vec3 Bsdf::fresnel(float c) const {
  const float k = 1.0f - std::clamp(c, 0.0f, 1.0f);
  return f0_ + (f90_ - f0_) * (k * k * k * k * k);
}

glm::vec3 Bsdf::eval(const glm::vec3& wi) const {
  const float ci = glm::dot(n_, wi), co = glm::dot(n_, wo_);
  if (!(ci > 0.0f) || !(co > 0.0f)) return glm::vec3(0.0f);
  const glm::vec3 h = glm::normalize(wi + wo_);
  const glm::vec3 F = fresnel(glm::dot(wi, h));
  glm::vec3 f = (1.0f - metallic_) * (glm::vec3(1.0f) - F) * base_ / kPi;
  if (p_spec_ > 0.0f) {
    const float a2 = alpha_ * alpha_, nh = glm::dot(n_, h);
    const float dd = nh * nh * (a2 - 1.0f) + 1.0f;
    const float D = a2 / (kPi * dd * dd);
    auto g1 = [&](float c) { return 2.0f * c / (c + std::sqrt(a2 + (1.0f - a2) * c * c)); };
    f += D * g1(ci) * g1(co) * F / (4.0f * ci * co);
  }
  return f * ci;
}

float Bsdf::pdf(const glm::vec3& wi) const {
  const float ci = glm::dot(n_, wi);
  if (!(ci > 0.0f) || !(glm::dot(n_, wo_) > 0.0f)) return 0.0f;
  float pdf = (1.0f - p_spec_) * ci / kPi;
  if (p_spec_ > 0.0f) {
    const glm::vec3 h = glm::normalize(wi + wo_);
    const float a2 = alpha_ * alpha_, nh = glm::dot(n_, h);
    const float dd = nh * nh * (a2 - 1.0f) + 1.0f;
    const float D = a2 / (kPi * dd * dd);
    pdf += p_spec_ * D * nh / (4.0f * std::max(glm::dot(wo_, h), 1e-8f));
  }
  return pdf;
}

BsdfSample Bsdf::sample(float u_lobe, float u1, float u2) const {
  BsdfSample s;
  if (!(glm::dot(n_, wo_) > 0.0f)) return s;
  if (u_lobe < p_spec_) {
    // GGX: cos^2(theta_h) = (1 - u) / (1 + (a^2 - 1) u).
    const float a2 = alpha_ * alpha_;
    const float c2 = (1.0f - u1) / (1.0f + (a2 - 1.0f) * u1);
    const float c = std::sqrt(std::max(c2, 0.0f)), sn = std::sqrt(std::max(1.0f - c2, 0.0f)), phi = 2.0f * kPi * u2;
    glm::vec3 t, b;
    basis(n_, t, b);
    const glm::vec3 h = glm::normalize(sn * std::cos(phi) * t + sn * std::sin(phi) * b + c * n_);
    s.wi = glm::reflect(-wo_, h);
  } else {
    s.wi = cosine_direction(n_, u1, u2);
  }
  s.pdf = pdf(s.wi);
  if (!(s.pdf > 0.0f)) return BsdfSample{};
  s.weight = eval(s.wi) / s.pdf;
  return s;
}

}  // namespace renderer
