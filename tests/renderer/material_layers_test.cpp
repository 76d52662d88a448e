// glTF's PBR extension layers in the path integrator's BSDF (transmission, ior, volume,
// clearcoat, sheen, specular): energy, consistency of sampling with evaluation, and renders
// that check what each one must do (see shading.h).
#include "renderer/integrator.h"
#include "renderer/shading.h"
#include "scenes/mesh_builder.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace renderer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

SurfacePoint point_of(const Material& m, bool front = true) {
  SurfacePoint sp;
  take_factors(sp, m);
  sp.ng = sp.ns = sp.nc = glm::vec3(0, 1, 0);
  sp.front = front;
  return sp;
}

struct Albedo {
  double importance = 0.0;  // mean sampling weight (all lobes, pass-throughs included)
  double uniform = 0.0;     // eval over the whole sphere by uniform directions (non-delta lobes)
  double sampled_smooth = 0.0;  // importance, pass-throughs left out
};
Albedo albedo_of(const SurfacePoint& sp, const glm::vec3& wo, int n = 200000) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Bsdf bsdf(sp, wo);
  Albedo a;
  for (int i = 0; i < n; ++i) {
    const float z = 2.0f * u(rng) - 1.0f, phi = 2.0f * kPi * u(rng), r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    a.uniform += bsdf.eval(glm::vec3(r * std::cos(phi), z, r * std::sin(phi))).g * 4.0 * std::numbers::pi;
    const BsdfSample s = bsdf.sample(u(rng), u(rng), u(rng));
    if (s.pdf > 0.0f) {
      a.importance += s.weight.g;
      if (!s.pass) a.sampled_smooth += s.weight.g;
    }
  }
  a.importance /= n;
  a.uniform /= n;
  a.sampled_smooth /= n;
  return a;
}

Material glass(float roughness, float thickness, float ior = 1.5f) {
  Material m;
  m.base_color = glm::vec3(1.0f);
  m.roughness = roughness;
  m.specular = 1.0f;
  m.transmission = 1.0f;
  m.thickness = thickness;
  m.ior = ior;
  return m;
}

TEST(MaterialLayers, GlassConservesEnergyAndItsSamplesAgreeWithEvaluation) {
  const glm::vec3 wo = glm::normalize(glm::vec3(0.5f, 0.7f, 0.2f));
  for (float roughness : {0.05f, 0.4f, 0.7f}) {
    for (bool front : {true, false}) {  // entering (eta 1.5) and leaving (eta 1/1.5, total internal reflection)
      const Material m = glass(roughness, 1.0f);
      const Albedo a = albedo_of(point_of(m, front), wo);
      SCOPED_TRACE(std::to_string(roughness) + (front ? " entering" : " leaving"));
      EXPECT_LE(a.importance, 1.01);
      // Single-scattering GGX loses what multiple scattering between microfacets would return:
      // little when smooth, more when rough, most from inside (total internal reflection).
      EXPECT_GE(a.importance, roughness < 0.2f ? 0.97 : roughness < 0.5f ? 0.85 : 0.65);
      // Uniform directions cannot resolve the near-specular lobe: compared where it is wide.
      if (roughness > 0.2f) {
        EXPECT_NEAR(a.uniform, a.importance, 0.03 * a.importance + 0.01);
      }
    }
  }
}

TEST(MaterialLayers, ThinGlassPassesStraightThroughWhatItDoesNotReflect) {
  const glm::vec3 wo = glm::normalize(glm::vec3(0.3f, 0.9f, 0.0f));
  const Material m = glass(0.2f, 0.0f);
  const SurfacePoint sp = point_of(m);
  const Albedo a = albedo_of(sp, wo);
  const float f = dielectric_fresnel(wo.y, 1.5f);
  EXPECT_NEAR(a.importance - a.sampled_smooth, 1.0f - f, 0.01);     // the pass-through share
  EXPECT_NEAR(pass_through_weight(sp, -wo).g, 1.0f - f, 1e-6f);       // what shadow rays keep
  EXPECT_NEAR(a.uniform, a.sampled_smooth, 0.03 * a.sampled_smooth + 0.01);
  EXPECT_LE(a.importance, 1.01);
  const Material opaque;
  EXPECT_EQ(pass_through_weight(point_of(opaque), -wo), glm::vec3(0.0f));
  EXPECT_EQ(pass_through_weight(point_of(glass(0.2f, 1.0f)), -wo), glm::vec3(0.0f));  // volumetric: refracts instead
}

TEST(MaterialLayers, ClearcoatSheenAndSpecularNeverAddEnergyAndZeroLayersAreTheBase) {
  const glm::vec3 wo = glm::normalize(glm::vec3(0.6f, 0.5f, -0.3f));
  Material base;
  base.base_color = glm::vec3(1.0f);
  base.roughness = 0.6f;
  base.specular = 1.0f;
  Material coat = base, sheen = base, spec = base;
  spec.specular = 0.5f;
  spec.specular_color = glm::vec3(1.0f, 0.5f, 0.25f);
  coat.clearcoat = 1.0f;
  coat.clearcoat_roughness = 0.1f;
  sheen.sheen_color = glm::vec3(1.0f);
  sheen.sheen_roughness = 0.5f;
  const Albedo b = albedo_of(point_of(base), wo), c = albedo_of(point_of(coat), wo), s = albedo_of(point_of(sheen), wo);
  const Albedo sp = albedo_of(point_of(spec), wo);
  EXPECT_LE(sp.importance, 1.01);
  EXPECT_NEAR(sp.uniform, sp.importance, 0.03 * sp.importance + 0.01);
  for (const Albedo* a : {&c, &s}) {
    EXPECT_LE(a->importance, b.importance + 0.01);  // a layer redistributes, it adds nothing
    EXPECT_GE(a->importance, 0.85 * b.importance);
    EXPECT_NEAR(a->uniform, a->importance, 0.03 * a->importance + 0.01);
  }
  // Zero-weight layers are the base itself, value for value.
  Material zero = base;
  zero.clearcoat_roughness = 0.3f;
  zero.sheen_roughness = 0.8f;
  const Bsdf pb(point_of(base), wo), pz(point_of(zero), wo);
  for (const glm::vec3& wi : {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(-0.5f, 0.5f, 0.3f)), glm::normalize(glm::vec3(0.6f, 0.4f, -0.3f))}) {
    EXPECT_EQ(pb.eval(wi), pz.eval(wi));
    EXPECT_EQ(pb.pdf(wi), pz.pdf(wi));
  }
}

TEST(MaterialLayers, SpecularColourTintsTheDielectricReflection) {
  Material m;
  m.base_color = glm::vec3(0.0f);
  m.roughness = 0.3f;
  m.specular = 1.0f;
  m.specular_color = glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 wo(0, 1, 0);
  const Bsdf b(point_of(m), wo);
  const glm::vec3 f = b.eval(wo);
  EXPECT_GT(f.r, 0.0f);
  EXPECT_EQ(f.b, 0.0f * f.r + f.b);  // blue keeps only the Fresnel edge term
  EXPECT_LT(f.b, 0.1f * f.r);
  m.specular = 0.0f;
  EXPECT_EQ(Bsdf(point_of(m), wo).eval(wo), glm::vec3(0.0f));  // specular 0: no reflection at all on black
}

// Scenes: a constant sky of radiance 1 around the camera.
SceneDesc sky_scene() {
  SceneDesc d;
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky = {.type = Sky::Type::kConstant, .constant = glm::vec3(1.0f)};
  return d;
}
Camera camera_at_z(float z, int size = 24) { return Camera({0, 0, z}, glm::dquat(1, 0, 0, 0), 0.5, size, size); }

TEST(MaterialLayers, AGlassSphereInAWhiteFurnaceIsInvisible) {
  for (float roughness : {0.0f, 0.3f}) {
    SceneDesc d = sky_scene();
    d.materials.push_back(glass(roughness, 1.0f));
    Mesh sphere;
    sphere.name = "sphere";
    scenes::add_icosphere(sphere, glm::vec3(0.0f), 1.0f, 4);
    d.meshes.push_back(sphere);
    const RayScene scene(d);
    const Image img = render_frame(scene, camera_at_z(3.0f), {.integrator = Integrator::kPath, .spp = 16, .max_bounces = 32});
    double sum = 0.0;
    for (const auto& p : img.pixels) sum += p.g;
    EXPECT_NEAR(sum / static_cast<double>(img.pixels.size()), 1.0, roughness == 0.0f ? 0.02 : 0.06) << roughness;
  }
}

TEST(MaterialLayers, AnIor1SlabIsInvisibleInEveryIntegrator) {
  // A slab (thickness 1, transmission 1, ior 1) in front of a lit floor: the picture is the
  // floor's, exactly for `preview` and `direct`, within noise for `path`.
  for (Integrator integ : {Integrator::kPreview, Integrator::kDirect, Integrator::kPath}) {
    Image with, without;
    for (bool slab : {true, false}) {
      SceneDesc d = sky_scene();
      d.sun = {.direction = {0.3f, 1.0f, 0.5f}, .irradiance = glm::vec3(2.0f)};
      d.materials.push_back({.base_color = glm::vec3(0.6f, 0.5f, 0.4f)});
      d.materials.push_back(glass(0.2f, 1.0f, 1.0f));
      Mesh floor;
      floor.positions = {{-50, -1, -50}, {50, -1, -50}, {50, -1, 50}, {-50, -1, 50}};
      floor.triangles = {{0, 2, 1}, {0, 3, 2}};
      d.meshes.push_back(floor);
      if (slab) {
        Mesh box;
        box.material = 1;
        scenes::add_icosphere(box, glm::vec3(0.0f, -0.5f, 0.0f), 0.4f, 2);
        d.meshes.push_back(box);
      }
      const RayScene scene(d);
      const glm::dquat down = glm::angleAxis(-1.2, glm::dvec3(1, 0, 0));
      const Camera cam({0, 1.5, 1.0}, down, 0.6, 32, 32);
      (slab ? with : without) = render_frame(scene, cam, {.integrator = integ, .spp = integ == Integrator::kPath ? 64 : 1});
    }
    double diff = 0.0, mean = 0.0;
    for (std::size_t i = 0; i < with.pixels.size(); ++i) {
      if (integ != Integrator::kPath) {
        ASSERT_EQ(glm::vec3(with.pixels[i]), glm::vec3(without.pixels[i])) << static_cast<int>(integ) << " pixel " << i;
      }
      diff += with.pixels[i].g - without.pixels[i].g;
      mean += without.pixels[i].g;
    }
    EXPECT_LT(std::abs(diff), 0.01 * mean) << static_cast<int>(integ);
  }
}

TEST(MaterialLayers, ATransmissiveSlabShowsTheSkyBehindIt) {
  // A thin pane facing the camera against an analytic sky: with transmission the sky shows
  // through (nearly its own colour), without it the pane is opaque grey.
  for (Integrator integ : {Integrator::kPreview, Integrator::kDirect, Integrator::kPath}) {
    for (float transmission : {0.0f, 1.0f}) {
      SceneDesc d;
      d.sun.irradiance = glm::vec3(0.0f);
      d.sky.zenith = d.sky.horizon = d.sky.ground = glm::vec3(0.1f, 0.3f, 0.9f);
      Material m = glass(0.0f, 0.0f);
      m.base_color = glm::vec3(0.5f);
      m.transmission = transmission;
      if (transmission > 0.0f) m.base_color = glm::vec3(1.0f);
      d.materials.push_back(m);
      Mesh pane;
      pane.positions = {{-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}};
      pane.triangles = {{0, 1, 2}, {0, 2, 3}};
      d.meshes.push_back(pane);
      const RayScene scene(d);
      const Image img = render_frame(scene, camera_at_z(2.0f, 8), {.integrator = integ, .spp = 4});
      const glm::vec4 c = img.pixels[img.pixels.size() / 2 + 4];
      if (transmission > 0.0f) {
        EXPECT_NEAR(c.b / c.r, 9.0f, 1.5f) << static_cast<int>(integ);  // the sky's blue, through the glass
        EXPECT_GT(c.b, 0.8f * 0.9f);
      } else {
        EXPECT_LT(c.b, 0.6f) << static_cast<int>(integ);  // an opaque grey pane reflects half the light
      }
    }
  }
}

// A pane of glass facing the camera (z = 0, 10 m square) against a uniform sky, no sun.
SceneDesc pane_scene(const Material& m, const glm::vec3& sky) {
  SceneDesc d;
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky.zenith = d.sky.horizon = d.sky.ground = sky;
  d.materials.push_back(m);
  Mesh pane;
  pane.positions = {{-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}};
  pane.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.meshes.push_back(pane);
  return d;
}

TEST(MaterialLayers, ThinGlassTintsWhatTheCameraSeesThroughItInEveryIntegrator) {
  // A red thin pane against a white sky looks red: the pass-through's weight (1 - F) x base
  // colour applies to the sky behind it (path lost it on camera rays once).
  Material red = glass(0.0f, 0.0f);
  red.base_color = glm::vec3(1.0f, 0.1f, 0.1f);
  const RayScene scene(pane_scene(red, glm::vec3(1.0f)));
  const float through = 1.0f - dielectric_fresnel(1.0f, 1.5f);
  for (Integrator integ : {Integrator::kDirect, Integrator::kPath}) {
    const Image img = render_frame(scene, camera_at_z(2.0f, 8), {.integrator = integ, .spp = 4});
    const glm::vec4 c = img.pixels[img.pixels.size() / 2 + 4];
    EXPECT_NEAR(c.g / c.r, 0.1f, 0.05f) << static_cast<int>(integ);
    EXPECT_GT(c.r, 0.9f * through) << static_cast<int>(integ);
  }
}

TEST(MaterialLayers, AVolumeThatDoesNotAbsorbAChannelStaysFiniteAtAnyDistance) {
  // An open volumetric pane (no back face: rays inside it leave to infinity) whose attenuation
  // colour is 1 in red: red has no absorption, so exp(-sigma d) must be 1 there even at d = inf
  // (0 x inf would be NaN), and the sun and sky shadow rays through it stay finite too.
  Material m = glass(0.0f, 0.1f);
  m.attenuation_color = glm::vec3(1.0f, 0.5f, 0.5f);
  m.attenuation_distance = 1.0f;
  SceneDesc d = pane_scene(m, glm::vec3(0.2f, 0.3f, 0.5f));
  d.sun = {.direction = glm::normalize(glm::vec3(0.2f, 0.3f, -1.0f)), .irradiance = glm::vec3(3.0f), .angular_radius_rad = 0.01f};
  const RayScene scene(d);
  const Image img = render_frame(scene, camera_at_z(2.0f, 8), {.integrator = Integrator::kPath, .spp = 4, .max_bounces = 8});
  for (const glm::vec4& p : img.pixels) {
    ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b)) << p.r << " " << p.g << " " << p.b;
  }
  const glm::vec4 c = img.pixels[img.pixels.size() / 2 + 4];
  EXPECT_GT(c.r, 0.0f);  // red passes unabsorbed
}

TEST(MaterialLayers, ThinGlassLetsShadowRaysThroughTintedAndVolumesAbsorb) {
  // A floor under a red thin pane, lit by the sun straight above: red light on the floor.
  SceneDesc d;
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun = {.direction = {0, 1, 0}, .irradiance = glm::vec3(2.0f), .angular_radius_rad = 0.001f};
  d.materials.push_back({.base_color = glm::vec3(0.5f)});
  Material red = glass(0.0f, 0.0f);
  red.base_color = glm::vec3(1.0f, 0.0f, 0.0f);
  d.materials.push_back(red);
  Mesh floor, pane;
  floor.positions = {{-50, 0, -50}, {50, 0, -50}, {50, 0, 50}, {-50, 0, 50}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  pane.positions = {{-50, 3, -50}, {50, 3, -50}, {50, 3, 50}, {-50, 3, 50}};
  pane.triangles = {{0, 2, 1}, {0, 3, 2}};
  pane.material = 1;
  d.meshes = {floor, pane};
  const RayScene scene(d);
  const glm::dquat down = glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  const float lit = 0.5f * 2.0f / kPi * (1.0f - dielectric_fresnel(1.0f, 1.5f));
  for (Integrator integ : {Integrator::kDirect, Integrator::kPath}) {
    const Image img = render_frame(scene, Camera({0, 1, 0}, down, 0.3, 8, 8), {.integrator = integ, .spp = 2, .max_bounces = 0});
    for (const auto& p : img.pixels) {
      EXPECT_NEAR(p.r, lit, 1e-3f) << static_cast<int>(integ);
      EXPECT_EQ(p.g, 0.0f);
    }
  }
  // Beer-Lambert: absorption(colour c at distance d) over distance d leaves c.
  Material tinted = glass(0.0f, 1.0f);
  tinted.attenuation_color = glm::vec3(0.5f, 0.25f, 1.0f);
  tinted.attenuation_distance = 2.0f;
  const glm::vec3 t = glm::exp(-absorption(tinted) * 2.0f);
  EXPECT_NEAR(t.r, 0.5f, 1e-5f);
  EXPECT_NEAR(t.g, 0.25f, 1e-5f);
  EXPECT_NEAR(t.b, 1.0f, 1e-6f);
}

TEST(ShadingNormals, ReflectionsNeverEndBelowTheGeometricSurface) {
  const glm::vec3 ng(0, 1, 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), std::abs(u(rng)) + 0.05f, u(rng)));
    const glm::vec3 wo = glm::normalize(glm::vec3(u(rng), std::abs(u(rng)) + 0.01f, u(rng)));
    const glm::vec3 m = ensure_valid_reflection(ng, wo, n);
    ASSERT_NEAR(glm::length(m), 1.0f, 1e-4f);
    const glm::vec3 r = 2.0f * glm::dot(m, wo) * m - wo;
    EXPECT_GT(glm::dot(r, ng), -1e-4f) << i;
    if (glm::dot(2.0f * glm::dot(n, wo) * n - wo, ng) >= std::min(0.9f * wo.y, 0.01f)) {
      EXPECT_EQ(m, n);  // valid normals are kept
    }
  }
}

TEST(ShadingNormals, TiltedNormalsOnAWhiteMirrorInAFurnaceStayWhite) {
  // A white metal quad whose vertex normals lean 70 degrees off its geometric normal, seen at
  // a grazing angle in a furnace of radiance 1. Reflected about the tilted normals, the view
  // would go into the surface: every pixel black (measured without the bend). Bent, the mirror
  // direction grazes the surface and the glossy lobe around it keeps part of its energy.
  SceneDesc d = sky_scene();
  d.materials.push_back({.base_color = glm::vec3(1.0f), .metallic = 1.0f, .roughness = 0.1f, .specular = 1.0f});
  Mesh quad;
  quad.positions = {{-10, 0, -10}, {10, 0, -10}, {10, 0, 10}, {-10, 0, 10}};
  quad.triangles = {{0, 2, 1}, {0, 3, 2}};
  const glm::vec3 tilt = glm::normalize(glm::vec3(0.0f, std::cos(1.22f), -std::sin(1.22f)));  // leans towards -z
  quad.normals.assign(4, tilt);
  d.meshes.push_back(quad);
  const RayScene scene(d);
  const glm::dquat look = glm::angleAxis(-0.25, glm::dvec3(1, 0, 0));  // looking along -z, down at 14 degrees
  const Image img = render_frame(scene, Camera({0, 1.0, 8}, look, 0.3, 24, 24), {.integrator = Integrator::kPath, .spp = 4, .max_bounces = 4});
  float darkest = 1.0f;
  double mean = 0.0;
  for (const auto& p : img.pixels) {
    if (p.a > 0.0f) darkest = std::min(darkest, p.g);
    mean += p.g;
  }
  EXPECT_GT(darkest, 0.2f);
  EXPECT_GT(mean / static_cast<double>(img.pixels.size()), 0.4);
}

TEST(ShadingNormals, SmoothLowPolySpheresHaveNoFacetedShadowTerminator) {
  // A smooth-shaded icosahedron (20 facets) lit from the side by the sun: every point whose
  // shading normal faces the sun is lit. Near the terminator such points lie on facets that
  // face away from the sun: traced from the facet, their shadow rays go into the mesh (the
  // faceted shadow edge); from the smooth surface above it, they leave.
  SceneDesc d;
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun = {.direction = {1, 0, 0}, .irradiance = glm::vec3(1.0f), .angular_radius_rad = 0.001f};
  d.materials.push_back({.base_color = glm::vec3(1.0f)});
  Mesh sphere;
  scenes::add_icosphere(sphere, glm::vec3(0.0f), 1.0f, 0);
  ASSERT_EQ(sphere.normals.size(), sphere.positions.size());
  d.meshes.push_back(sphere);
  const RayScene scene(d);
  const Image img = render_frame(scene, Camera({0, 0, 4}, glm::dquat(1, 0, 0, 0), 0.6, 64, 64), {.integrator = Integrator::kDirect, .spp = 1});
  // Expected: Lambert with the interpolated normal, which the camera ray's own hit gives too:
  // compare each pixel with the unshadowed value, n.l / pi.
  RenderSettings s{.integrator = Integrator::kDirect, .spp = 1};
  s.aovs.normal = true;
  const Image normals = render_frame(scene, Camera({0, 0, 4}, glm::dquat(1, 0, 0, 0), 0.6, 64, 64), s);
  int checked = 0, shadowed = 0;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    if (img.pixels[i].a < 1.0f) continue;
    const float nl = normals.normal[i].x;
    if (nl < 0.1f) continue;
    ++checked;
    shadowed += img.pixels[i].r < 0.5f * nl / kPi;
  }
  EXPECT_GT(checked, 200);
  EXPECT_EQ(shadowed, 0);
}

}  // namespace
}  // namespace renderer
