// Per-surface features of real assets: back-face culling of single-sided materials (camera,
// shadow and instance rays) and vertex colours, in every integrator and the albedo AOV.
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <numbers>

namespace renderer {
namespace {

constexpr Integrator kAll[] = {Integrator::kPreview, Integrator::kDirect, Integrator::kPath};

// A 2 m quad at height y whose front (counter-clockwise side) faces +y when `up`.
Mesh quad(float y, bool up, std::uint32_t material) {
  Mesh m;
  m.name = "quad";
  m.positions = {{-1, y, -1}, {1, y, -1}, {1, y, 1}, {-1, y, 1}};
  m.triangles = up ? std::vector<glm::uvec3>{{0, 2, 1}, {0, 3, 2}} : std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}};
  m.material = material;
  return m;
}

Camera looking(double y, bool down, int size = 16) {
  const glm::dquat q = glm::angleAxis((down ? -1.0 : 1.0) * std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  return Camera({0, y, 0}, q, 0.5, size, size);
}

double coverage(const Image& img) {
  double a = 0;
  for (const auto& p : img.pixels) a += p.a;
  return a / static_cast<double>(img.pixels.size());
}

TEST(SurfaceFeatures, SingleSidedQuadsAreSeenFromTheFrontOnly) {
  for (Integrator integ : kAll) {
    for (bool two_sided : {false, true}) {
      SceneDesc d;
      d.materials.push_back({.base_color = glm::vec3(0.5f), .double_sided = two_sided});
      d.meshes.push_back(quad(0.0f, true, 0));
      const RayScene scene(d);
      const RenderSettings s{.integrator = integ, .spp = 1};
      EXPECT_EQ(coverage(render_frame(scene, looking(3.0, true), s)), 1.0);  // from the front
      EXPECT_EQ(coverage(render_frame(scene, looking(-3.0, false), s)), two_sided ? 1.0 : 0.0) << static_cast<int>(integ);
    }
  }
}

TEST(SurfaceFeatures, ShadowRaysPassThroughBackFaces) {
  // A floor lit by a sun straight above, under a single-sided roof: shadow rays from the floor
  // meet the roof from below, so a roof facing up shows them its back and casts no shadow;
  // facing down it does.
  for (bool roof_up : {false, true}) {
    SceneDesc d;
    d.materials.push_back({.base_color = glm::vec3(0.5f)});
    d.materials.push_back({.base_color = glm::vec3(0.5f), .double_sided = false});
    Mesh floor = quad(0.0f, true, 0);
    for (auto& p : floor.positions) p *= glm::vec3(50, 1, 50);
    d.meshes.push_back(floor);
    Mesh roof = quad(2.0f, roof_up, 1);
    for (auto& p : roof.positions) p *= glm::vec3(20, 1, 20);
    d.meshes.push_back(roof);
    d.sky = {.zenith = glm::vec3(0.0f), .horizon = glm::vec3(0.0f), .ground = glm::vec3(0.0f)};
    d.sun = {.direction = {0, 1, 0}, .irradiance = glm::vec3(2.0f), .angular_radius_rad = 0.001f};
    const RayScene scene(d);
    // Under the roof, looking down at the floor.
    const Image img = render_frame(scene, looking(1.0, true), {.integrator = Integrator::kDirect, .spp = 1});
    const float lit = 0.5f * 2.0f / std::numbers::pi_v<float>;
    for (const auto& p : img.pixels) EXPECT_NEAR(p.r, roof_up ? lit : 0.0f, 1e-4f) << roof_up;
  }
}

TEST(SurfaceFeatures, InstancesKeepTheirFrontThroughRotationsAndMirrors) {
  // One prototype facing +y, placed three times side by side: as it is, turned over (its front
  // faces down: culled from above), and mirrored in x (glTF: a negative determinant keeps the
  // front, so it stays visible).
  SceneDesc d;
  d.materials.push_back({.base_color = glm::vec3(0.5f), .double_sided = false});
  Mesh proto = quad(0.0f, true, 0);
  proto.prototype = true;
  d.meshes.push_back(proto);
  const glm::mat4 plain = glm::translate(glm::mat4(1.0f), {-3, 0, 0});
  const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float>, glm::vec3(1, 0, 0));
  const glm::mat4 mirrored = glm::scale(glm::translate(glm::mat4(1.0f), {3, 0, 0}), {-1, 1, 1});
  d.instances = {{0, plain}, {0, turned}, {0, mirrored}};
  const RayScene scene(d);
  const glm::dquat down = glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  const Camera cam = Camera::orthographic({0, 5, 0}, down, 3.0, 48, 16);  // 9 m x 3 m: the three quads in thirds
  RenderSettings s{.integrator = Integrator::kPreview, .spp = 1};
  s.aovs.id = true;
  const Image img = render_frame(scene, cam, s);
  auto seen = [&](int third) {
    int n = 0;
    for (int y = 0; y < 16; ++y)
      for (int x = third * 16; x < third * 16 + 16; ++x) n += img.at(x, y).a > 0.0f;
    return n;
  };
  EXPECT_GT(seen(0), 40);
  EXPECT_EQ(seen(1), 0);
  EXPECT_GT(seen(2), 40);
}

TEST(SurfaceFeatures, VertexColoursMultiplyTheBaseColourInEveryIntegratorAndTheAlbedoAov) {
  for (Integrator integ : kAll) {
    SceneDesc d;
    d.materials.push_back({.base_color = glm::vec3(1.0f)});
    Mesh m = quad(0.0f, true, 0);
    m.colors.assign(4, glm::vec4(0.8f, 0.0f, 0.0f, 1.0f));
    d.meshes.push_back(m);
    d.sun.irradiance = glm::vec3(0.0f);
    d.sky = {.type = Sky::Type::kConstant, .constant = glm::vec3(1.0f)};
    const RayScene scene(d);
    RenderSettings s{.integrator = integ, .spp = 2};
    s.aovs.albedo = true;
    const Image img = render_frame(scene, looking(1.0, true), s);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      EXPECT_NEAR(img.albedo[i].r, 0.8f, 1e-3f);
      EXPECT_EQ(img.albedo[i].g, 0.0f);
      EXPECT_GT(img.pixels[i].r, 0.1f);
      EXPECT_EQ(img.pixels[i].g, 0.0f) << static_cast<int>(integ);
    }
  }
}

TEST(SurfaceFeatures, VertexColourAlphaIsCoverageForMaskedMaterials) {
  SceneDesc d;
  d.materials.push_back({.base_color = glm::vec3(1.0f), .alpha_mode = Material::Alpha::kMask});
  Mesh m = quad(0.0f, true, 0);
  m.colors = {{1, 1, 1, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}};
  d.meshes.push_back(m);
  const RayScene scene(d);
  EXPECT_EQ(coverage(render_frame(scene, looking(3.0, true), {.integrator = Integrator::kPreview, .spp = 1})), 0.0);
}

// Coverage (sum of alpha) per image row and column.
std::vector<double> row_coverage(const Image& img) {
  std::vector<double> rows(static_cast<std::size_t>(img.height), 0.0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) rows[static_cast<std::size_t>(y)] += img.at(x, y).a;
  return rows;
}

TEST(SurfaceFeatures, PointsAndLinesAreDrawnAtTheirWidthInPixelsAtAnyDistance) {
  for (double distance : {3.0, 30.0}) {
    for (bool ortho : {false, true}) {
      SceneDesc d;
      d.materials.push_back({.base_color = glm::vec3(1.0f)});
      Mesh pts;
      pts.kind = Mesh::Kind::kPoints;
      pts.width_px = 6.0f;
      pts.positions = {{0, 0, 0}};
      pts.colors = {{1, 0, 0, 1}};
      d.meshes.push_back(pts);
      Mesh line;
      line.kind = Mesh::Kind::kLines;
      line.width_px = 3.0f;
      line.positions = {{-1000, 0.25f * static_cast<float>(distance), 0}, {1000, 0.25f * static_cast<float>(distance), 0}};
      line.segments = {{0, 1}};
      d.meshes.push_back(line);
      const RayScene scene(d);
      const glm::dvec3 eye(0, 0, distance);
      const Camera cam = ortho ? Camera::orthographic(eye, glm::dquat(1, 0, 0, 0), distance, 64, 64) : Camera(eye, glm::dquat(1, 0, 0, 0), 2 * std::atan(0.5), 64, 64);
      RenderSettings s{.integrator = Integrator::kPreview, .spp = 16};
      s.aovs.albedo = true;
      const Image img = render_frame(scene, cam, s);
      // The line: 3 pixels tall wherever it crosses the image (rows sum to 64 x 3).
      const std::vector<double> rows = row_coverage(img);
      double line_px = 0.0, point_px = 0.0;
      for (std::size_t y = 0; y < rows.size(); ++y) (y < 24 ? line_px : point_px) += rows[y];
      SCOPED_TRACE(std::to_string(distance) + (ortho ? " ortho" : " pinhole"));
      EXPECT_NEAR(line_px / 64.0, 3.0, 0.2);
      EXPECT_NEAR(point_px, std::numbers::pi * 9.0, 2.5);  // a 6-pixel disc
      EXPECT_NEAR(img.albedo[static_cast<std::size_t>(32 * 64 + 32)].r, 1.0f, 1e-3f);  // its COLOR_0
      EXPECT_NEAR(img.albedo[static_cast<std::size_t>(32 * 64 + 32)].g, 0.0f, 1e-3f);
    }
  }
}

}  // namespace
}  // namespace renderer
