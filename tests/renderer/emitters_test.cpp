// Emissive triangles as lights (emitters.h): an emissive quad above a diffuse plane gives the
// analytic irradiance (the form factor) by next-event estimation and by BSDF sampling alike,
// MIS keeps a glossy surface unbiased, and light sampling converges much faster.
#include "renderer/emitters.h"
#include "renderer/integrator.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace renderer {
namespace {

constexpr double kPi = std::numbers::pi;

// Form factor from a differential area to a parallel a x b rectangle at distance c, the
// point below one corner (Howell's catalogue, configuration B-3).
double corner_form_factor(double a, double b, double c) {
  const double x = a / c, y = b / c, sx = std::sqrt(1.0 + x * x), sy = std::sqrt(1.0 + y * y);
  return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2.0 * kPi);
}

Mesh quad(const glm::vec3& corner, const glm::vec3& e1, const glm::vec3& e2, std::uint32_t material) {
  Mesh m;
  m.positions = {corner, corner + e1, corner + e1 + e2, corner + e2};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.material = material;
  return m;
}

// A black world with a 1 m x 1 m panel of radiance 1 facing down at height h over the origin,
// above a large plane of material 0 (the panel's own material 1 is black: nothing reflects).
SceneDesc panel_scene(const Material& floor, float h) {
  SceneDesc d;
  d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
  d.sun.irradiance = glm::vec3(0.0f);
  d.materials.push_back(floor);
  d.materials.push_back({.base_color = glm::vec3(0.0f), .emissive = glm::vec3(1.0f)});
  d.meshes.push_back(quad({-20, 0, -20}, {0, 0, 40}, {40, 0, 0}, 0));
  d.meshes.push_back(quad({-0.5f, h, -0.5f}, {1, 0, 0}, {0, 0, 1}, 1));
  return d;
}

// Mean radiance of a 1 cm patch of the floor at the origin, and the RMS of its pixels about
// `expected`, seen by a narrow camera from the side.
struct Patch {
  double mean = 0.0, rms = 0.0;
};
Patch floor_patch(const SceneDesc& d, RenderSettings s, double expected, const glm::vec3& eye = {3.0f, 0.3f, 0.0f}) {
  const RayScene scene(d);
  const glm::dvec3 e(eye), f = glm::normalize(-e);
  const glm::dquat look = glm::quatLookAtRH(f, glm::dvec3(0, 1, 0));
  const Image img = render_frame(scene, Camera(e, look, 0.0035, 32, 32), s);
  Patch p;
  for (const auto& px : img.pixels) {
    p.mean += px.g;
    p.rms += (px.g - expected) * (px.g - expected);
  }
  p.mean /= static_cast<double>(img.pixels.size());
  p.rms = std::sqrt(p.rms / static_cast<double>(img.pixels.size()));
  return p;
}

Material lambert(float albedo) { return {.base_color = glm::vec3(albedo)}; }

TEST(Emitters, PanelOverADiffusePlaneGivesTheFormFactorByBothEstimators) {
  const SceneDesc d = panel_scene(lambert(0.5f), 1.0f);
  const double f = 4.0 * corner_form_factor(0.5, 0.5, 1.0);  // 0.2394
  const double expected = 0.5 * f;                           // rho/pi x E, E = pi L F
  for (Integrator integ : {Integrator::kPath, Integrator::kDirect}) {
    for (bool nee : {true, false}) {
      if (integ == Integrator::kDirect && !nee) continue;  // `direct` has no BSDF sampling
      RenderSettings s{.integrator = integ, .spp = 256, .sky_samples = 0, .max_bounces = 1};
      s.sample_emitters = nee;
      const Patch p = floor_patch(d, s, expected);
      SCOPED_TRACE(std::string(integ == Integrator::kPath ? "path" : "direct") + (nee ? " with NEE" : " by BSDF sampling"));
      EXPECT_NEAR(p.mean, expected, 0.01 * expected);
    }
  }
}

TEST(Emitters, LightSamplingConvergesMuchFasterThanBsdfSampling) {
  const SceneDesc d = panel_scene(lambert(0.5f), 1.0f);
  const double expected = 0.5 * 4.0 * corner_form_factor(0.5, 0.5, 1.0);
  RenderSettings s{.integrator = Integrator::kPath, .spp = 4, .sky_samples = 0, .max_bounces = 1};
  const double rms_nee = floor_patch(d, s, expected).rms;
  s.sample_emitters = false;
  const double rms_bsdf = floor_patch(d, s, expected).rms;
  EXPECT_LT(rms_nee, 0.25 * rms_bsdf) << rms_nee << " vs " << rms_bsdf;
}

TEST(Emitters, MisKeepsAGlossyFloorUnbiased) {
  // A rough metal floor seen near the panel's mirror direction: both strategies matter.
  const Material metal{.base_color = glm::vec3(0.9f), .metallic = 1.0f, .roughness = 0.35f, .specular = 1.0f};
  const SceneDesc d = panel_scene(metal, 1.0f);
  RenderSettings s{.integrator = Integrator::kPath, .spp = 1024, .sky_samples = 0, .max_bounces = 1};
  const glm::vec3 eye(-2.0f, 2.0f, 0.0f);
  const double bsdf_only = [&] {
    RenderSettings b = s;
    b.sample_emitters = false;
    return floor_patch(d, b, 0.0, eye).mean;
  }();
  const double mis = floor_patch(d, s, 0.0, eye).mean;
  ASSERT_GT(bsdf_only, 0.05);
  EXPECT_NEAR(mis, bsdf_only, 0.01 * bsdf_only);
}

TEST(Emitters, SelectionFollowsPowerAndPdfMatchesSampling) {
  // Two panels, the second four times as bright: chosen four times as often; the density
  // sample() reports equals pdf() for the same point.
  SceneDesc d = panel_scene(lambert(0.5f), 1.0f);
  d.materials.push_back({.base_color = glm::vec3(0.0f), .emissive = glm::vec3(4.0f)});
  d.meshes.push_back(quad({3.0f, 1.0f, -0.5f}, {1, 0, 0}, {0, 0, 1}, 2));
  const Emitters e(d);
  ASSERT_EQ(e.size(), 4u);
  const RayScene scene(d);
  const glm::vec3 from(1.0f, 0.01f, 0.0f);
  int bright = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const float u = (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
    const EmitterSample s = e.sample(from, 0.0f, u, 0.3f, 0.6f);
    ASSERT_GT(s.pdf, 0.0f);
    bright += s.radiance.x > 2.0f;
    if (i % 97 != 0) continue;
    RayHit r{};
    r.ray.origin = from;
    r.ray.direction = s.wi;
    r.ray.tfar = 1e30f;
    scene.intersect1(r);
    ASSERT_NE(r.hit.geom_id, kNoHit);
    EXPECT_GT(r.ray.tfar, s.tfar);  // the shadow ray stops short of the emitter
    const SurfacePoint sp = surface_at(d, r, 0.0f, 0.0f);
    EXPECT_NEAR(e.pdf(sp, s.wi, r.ray.tfar), s.pdf, 1e-3f * s.pdf);
    EXPECT_EQ(sp.emission, s.radiance);
  }
  EXPECT_NEAR(static_cast<double>(bright) / n, 0.8, 0.01);
}

}  // namespace
}  // namespace renderer
