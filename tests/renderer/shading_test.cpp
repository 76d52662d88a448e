#include "renderer/shading.h"

#include "renderer/mesh_ops.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <bit>
#include <numbers>
#include <random>

namespace renderer {
namespace {

SurfacePoint flat_point(const Material& m) {
  SurfacePoint sp;
  take_factors(sp, m);
  sp.ng = sp.ns = glm::vec3(0, 1, 0);
  sp.nc = sp.ns;
  return sp;
}

TEST(DirectionFrame, FourCosineDirectionsAtOnceAreTheScalarOnesBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), c(-1.0f, 1.0f);
  auto same = [](const glm::vec3& a, const glm::vec3& b) {
    for (int k = 0; k < 3; ++k) {
      if (std::bit_cast<std::uint32_t>(a[k]) != std::bit_cast<std::uint32_t>(b[k])) return false;
    }
    return true;
  };
  for (int trial = 0; trial < 20000; ++trial) {
    glm::vec3 n(c(rng), c(rng), c(rng));
    if (trial % 7 == 0) n = glm::vec3(0.0f, 0.0f, trial % 2 ? 1.0f : -1.0f);  // the basis' branch at the poles
    if (!(glm::length(n) > 1e-3f)) continue;
    const DirectionFrame frame(glm::normalize(n));
    float u1[4], u2[4];
    for (int i = 0; i < 4; ++i) u1[i] = u(rng), u2[i] = u(rng);
    if (trial % 5 == 0) u1[0] = 0.0f, u2[1] = 0.0f, u1[2] = std::nextafter(1.0f, 0.0f);
    glm::vec3 out[4];
    frame.cosine4(u1, u2, out);
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(same(out[i], frame.cosine(u1[i], u2[i]))) << trial << " lane " << i;
  }
}

TEST(Bsdf, EvalWithPdfIsEvalAndPdfBitForBit) {
  // Plain materials take one pass for both; layered and glass ones the two calls: either way
  // the bits of eval(wi) and pdf(wi).
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), c(-1.0f, 1.0f);
  auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  for (int trial = 0; trial < 4000; ++trial) {
    Material m;
    m.base_color = glm::vec3(u(rng), u(rng), u(rng));
    m.metallic = trial % 3 == 0 ? 0.0f : u(rng);
    m.roughness = u(rng);
    m.specular = trial % 5 == 0 ? 0.0f : 1.0f;
    if (trial % 4 == 1) m.clearcoat = u(rng);
    if (trial % 4 == 2) m.transmission = u(rng), m.thickness = trial % 8 == 2 ? 0.0f : 0.1f;
    if (trial % 4 == 3) m.sheen_color = glm::vec3(u(rng));
    const SurfacePoint sp = flat_point(m);
    const Bsdf bsdf(sp, glm::normalize(glm::vec3(c(rng), u(rng) + 0.01f, c(rng))));
    const glm::vec3 wi = glm::normalize(glm::vec3(c(rng), c(rng), c(rng)));
    float pdf = -1.0f;
    const glm::vec3 f = bsdf.eval(wi, &pdf);
    const glm::vec3 want = bsdf.eval(wi);
    ASSERT_EQ(bits(pdf), bits(bsdf.pdf(wi))) << trial;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bits(f[k]), bits(want[k])) << trial;
  }
}

// Directional albedo by uniform hemisphere sampling of eval(), and by importance sampling.
TEST(Bsdf, SamplingWeightsAgreeWithEvaluationAndConserveEnergy) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float metallic : {0.0f, 1.0f}) {
    for (float roughness : {0.3f, 0.7f, 1.0f}) {
      Material m;
      m.base_color = glm::vec3(0.9f);
      m.metallic = metallic;
      m.roughness = roughness;
      m.specular = 1.0f;
      const SurfacePoint sp = flat_point(m);
      const glm::vec3 wo = glm::normalize(glm::vec3(0.4f, 0.8f, 0.1f));
      const Bsdf bsdf(sp, wo);
      double uniform = 0.0, importance = 0.0, pdf_integral = 0.0;
      const int n = 200000;
      for (int i = 0; i < n; ++i) {
        // Uniform hemisphere direction.
        const float z = u(rng), phi = 2.0f * std::numbers::pi_v<float> * u(rng), r = std::sqrt(1.0f - z * z);
        const glm::vec3 wi(r * std::cos(phi), z, r * std::sin(phi));
        uniform += bsdf.eval(wi).g * 2.0 * std::numbers::pi;
        pdf_integral += bsdf.pdf(wi) * 2.0 * std::numbers::pi;
        const BsdfSample s = bsdf.sample(u(rng), u(rng), u(rng));
        if (s.pdf > 0.0f) importance += s.weight.g;
      }
      uniform /= n;
      importance /= n;
      pdf_integral /= n;
      EXPECT_NEAR(importance, uniform, 0.02 * uniform + 0.005) << metallic << " " << roughness;
      EXPECT_LE(importance, 1.0 + 0.01);                          // no energy gain
      // The pdf integrates to at most 1 over the upper hemisphere (GGX reflections below the
      // horizon are rejected samples), and to 1 for the diffuse-dominated rough cases.
      EXPECT_LE(pdf_integral, 1.0 + 0.02) << metallic << " " << roughness;
      if (metallic == 0.0f && roughness == 1.0f) {
        EXPECT_NEAR(pdf_integral, 1.0, 0.05);
      }
    }
  }
}

// A floor quad (+u along +x, +v along -z) with a one-texel normal map (0.75, 0.5, 0.75):
// tangent-space normal (0.5, 0, 0.5), 45 degrees towards +u; hit straight down at uv (0.6, 0.3).
struct NormalMapQuad {
  SceneDesc d;
  RayHit r;
  NormalMapQuad() {
    Material m;
    m.normal_map.texture = 0;
    d.materials.push_back(m);
    const std::vector<std::uint8_t> texel = {191, 128, 191, 255};
    d.textures.push_back(Texture::from_8bit(1, 1, 4, texel, false, Wrap::kRepeat, Wrap::kRepeat));
    Mesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, -1}, {0, 0, -1}};
    quad.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    quad.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    d.meshes.push_back(quad);
    r.ray.origin = {0.6f, 1.0f, -0.3f};
    r.ray.direction = {0, -1, 0};
    r.ray.tfar = 1.0f;
    r.hit.ng = {0, 1, 0};
    r.hit.geom_id = 0;
    r.hit.prim_id = 0;
    r.hit.uv = {0.3f, 0.3f};
  }
  glm::vec3 shading_normal() const { return surface_at(d, r, 0.001f, 0.0f).ns; }
};

TEST(Shading, NormalMapTiltsTheShadingNormalAlongTheUvTangent) {
  NormalMapQuad q;
  q.d.meshes[0].normals.clear();  // flat: the shading normal starts from the geometric one
  const SurfacePoint sp = surface_at(q.d, q.r, 0.001f, 0.0f);
  const glm::vec3 want = glm::normalize(glm::vec3(1, 1, 0));
  EXPECT_NEAR(glm::dot(sp.ns, want), 1.0f, 2e-2f) << sp.ns.x << " " << sp.ns.y << " " << sp.ns.z;
  EXPECT_EQ(sp.ng, glm::vec3(0, 1, 0));
}

TEST(Shading, VertexTangentsOrientTheNormalMap) {
  // TANGENT-style vertex tangents override the uv frame: +u along -z now.
  NormalMapQuad q;
  q.d.meshes[0].tangents.assign(4, glm::vec4(0, 0, -1, 1));
  EXPECT_NEAR(glm::dot(q.shading_normal(), glm::normalize(glm::vec3(0, 1, -1))), 1.0f, 2e-2f);
  // Generated tangents of the plain quad agree with the per-triangle uv frame (+x).
  NormalMapQuad g;
  ASSERT_TRUE(generate_tangents(g.d.meshes[0], g.d.materials[0].normal_map));
  for (const glm::vec4& t : g.d.meshes[0].tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6f);
    EXPECT_EQ(t.w, -1.0f);  // bitangent (-v, up the image) runs along +z = -cross(+y, +x)
  }
  EXPECT_NEAR(glm::dot(g.shading_normal(), glm::normalize(glm::vec3(1, 1, 0))), 1.0f, 2e-2f);
}

TEST(Shading, NormalMapGreenPointsUpTheImage) {
  // Texel (0.5, 0.75, 0.75): tangent-space (0, 0.5, 0.5), 45 degrees up the image: towards -v,
  // which on this quad (v along -z) is +z; with and without generated tangents.
  for (bool generated : {false, true}) {
    NormalMapQuad q;
    q.d.textures[0] = Texture::from_8bit(1, 1, 4, std::vector<std::uint8_t>{128, 191, 191, 255}, false, Wrap::kRepeat, Wrap::kRepeat);
    if (generated) {
      ASSERT_TRUE(generate_tangents(q.d.meshes[0], q.d.materials[0].normal_map));
    }
    EXPECT_NEAR(glm::dot(q.shading_normal(), glm::normalize(glm::vec3(0, 1, 1))), 1.0f, 2e-2f) << generated;
  }
}

TEST(Shading, TextureTransformRotatesTheNormalMapFrame) {
  // KHR_texture_transform rotation by 90 degrees: u' = v, so +u' runs along -z.
  for (bool generated : {false, true}) {
    NormalMapQuad q;
    const float c = 0.0f, s = 1.0f;  // cos, sin of the rotation
    q.d.materials[0].normal_map.transform = glm::mat3(c, -s, 0, s, c, 0, 0, 0, 1);
    if (generated) {
      ASSERT_TRUE(generate_tangents(q.d.meshes[0], q.d.materials[0].normal_map));
    }
    EXPECT_NEAR(glm::dot(q.shading_normal(), glm::normalize(glm::vec3(0, 1, -1))), 1.0f, 2e-2f) << generated;
  }
}

TEST(Shading, TextureTransformAppliesToEveryMap) {
  // A 2 x 1 data texture: texel centres at u = 0.25 (value 0.2) and 0.75 (value 0.8). The hit's
  // uv is (0.25, 0.5); an offset of 0.5 in u moves every map's lookup to the other texel.
  SceneDesc d;
  const std::vector<float> texels = {0.2f, 0.2f, 0.2f, 1.0f, 0.8f, 0.8f, 0.8f, 1.0f};
  d.textures.push_back(Texture::from_float(2, 1, 4, texels, Wrap::kRepeat, Wrap::kRepeat));
  Mesh quad;
  quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, -1}, {0, 0, -1}};
  quad.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.meshes.push_back(quad);
  RayHit r;
  r.ray.origin = {0.25f, 1.0f, -0.5f};
  r.ray.direction = {0, -1, 0};
  r.ray.tfar = 1.0f;
  r.hit.geom_id = 0;
  r.hit.prim_id = 1;            // triangle (0, 2, 3): uv = b1 (1, 1) + b2 (0, 1)
  r.hit.uv = {0.25f, 0.25f};    // b0 = 0.5: uv = (0.25, 0.5)
  for (bool shifted : {false, true}) {
    TextureRef ref;
    ref.texture = 0;
    if (shifted) ref.transform = glm::mat3(1, 0, 0, 0, 1, 0, 0.5f, 0, 1);
    Material m;
    m.base_color = glm::vec3(1.0f);
    m.emissive = glm::vec3(1.0f);
    m.base_color_map = m.metallic_roughness_map = m.occlusion_map = m.emissive_map = ref;
    d.materials.assign(1, m);
    const SurfacePoint sp = surface_at(d, r, 1e-4f, 0.0f);
    const float want = shifted ? 0.8f : 0.2f;
    EXPECT_NEAR(sp.albedo.g, want, 1e-3f) << shifted;
    EXPECT_NEAR(sp.roughness, want, 1e-3f) << shifted;
    EXPECT_NEAR(sp.metallic, 0.0f, 1e-6f);  // factor 0 x texture
    EXPECT_NEAR(sp.occlusion, want, 1e-3f) << shifted;
    EXPECT_NEAR(sp.emission.g, want, 1e-3f) << shifted;
  }
}

TEST(Bsdf, DefaultMaterialIsLambert) {
  const Material m;  // specular 0, metallic 0
  const Bsdf bsdf(flat_point(m), glm::vec3(0, 1, 0));
  const glm::vec3 wi = glm::normalize(glm::vec3(0.3f, 0.5f, -0.2f));
  EXPECT_NEAR(bsdf.eval(wi).r, m.base_color.r / std::numbers::pi_v<float> * wi.y, 1e-6f);
  EXPECT_NEAR(bsdf.pdf(wi), wi.y / std::numbers::pi_v<float>, 1e-6f);
}

}  // namespace
}  // namespace renderer
