// Procedural materials baked to textures and uvs (scenes::PatternBaker): the texture looked up
// at a baked mesh's uvs gives surface_albedo's colour wherever the pattern is not about to change.
#include "scenes/pattern_bake.h"

#include "renderer/error.h"
#include "renderer/integrator.h"
#include "scenes/builtin_scenes.h"
#include "scenes/mesh_builder.h"
#include "tests/scenes/pattern_check.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace scenes {
namespace {

// The built-in city's materials: 0 asphalt (grid), 2..7 facades (windows).
const renderer::Material& city_material(std::size_t i) {
  static const renderer::SceneDesc city = builtin_scene("city");
  return city.materials.at(i);
}

// A vertical quad from a to b (at y = 0), y0 to y1, with its face normal.
void add_wall(renderer::Mesh& m, const glm::vec3& a, const glm::vec3& b, float y0, float y1) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  const glm::vec3 n = glm::normalize(glm::cross(b - a, glm::vec3(0, 1, 0)));
  for (const glm::vec3& p : {a + glm::vec3(0, y0, 0), b + glm::vec3(0, y0, 0), b + glm::vec3(0, y1, 0), a + glm::vec3(0, y1, 0)}) {
    m.positions.push_back(p);
    m.normals.push_back(n);
  }
  m.triangles.push_back({base, base + 1, base + 2});
  m.triangles.push_back({base, base + 2, base + 3});
}

float area(const renderer::Mesh& m) {
  float a = 0.0f;
  for (const glm::uvec3& t : m.triangles) a += 0.5f * glm::length(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
  return a;
}

glm::vec4 colour_of(const glm::vec3& p) { return {p.x / 100.0f + 0.5f, p.y / 100.0f, p.z / 100.0f + 0.5f, 1.0f}; }

TEST(PatternBake, WindowFacadesLookUpTheirProceduralColours) {
  renderer::SceneDesc scene;
  scene.materials.push_back(city_material(2));
  renderer::Mesh building;
  building.name = "building";
  add_box(building, {3.3f, 0.18f, -7.9f}, {11.1f, 26.0f, -1.2f});            // walls across the ground floor, a roof
  add_wall(building, {20.0f, 0.0f, 0.0f}, {34.0f, 0.0f, -8.1f}, 0.18f, 19.0f);  // turned 30 degrees: cut across whole metres
  add_wall(building, {-8.0f, 0.0f, 5.0f}, {-6.0f, 0.0f, 17.0f}, 2.0f, 9.0f);    // |n.x| > |n.z|: cells along z
  building.colors.clear();
  for (const glm::vec3& p : building.positions) building.colors.push_back(colour_of(p));
  PatternBaker baker(scene);
  ASSERT_TRUE(baker.bakes(0));
  ASSERT_EQ(baker.uv_set(0), 0);
  const renderer::Mesh baked = baker.bake(building);
  const renderer::Texture tex = baker.texture(0);
  EXPECT_EQ(tex.width(), 512);
  EXPECT_EQ(tex.height(), 544);
  EXPECT_EQ(tex.wrap_s(), renderer::Wrap::kClamp);

  // The same surface, cut at the window cells, each piece with its own vertices.
  EXPECT_GT(baked.triangles.size(), 10 * building.triangles.size());
  EXPECT_NEAR(area(baked), area(building), 1e-4f * area(building));
  ASSERT_EQ(baked.uv0.size(), baked.positions.size());
  ASSERT_EQ(baked.normals.size(), baked.positions.size());
  ASSERT_EQ(baked.colors.size(), baked.positions.size());
  for (std::size_t k = 0; k < baked.positions.size(); ++k) {
    EXPECT_LT(glm::distance(baked.colors[k], colour_of(baked.positions[k])), 1e-4f);  // interpolated attributes
    EXPECT_NEAR(glm::length(baked.normals[k]), 1.0f, 1e-5f);
    ASSERT_TRUE(baked.uv0[k].x >= 0.0f && baked.uv0[k].x <= 1.0f && baked.uv0[k].y >= 0.0f && baked.uv0[k].y <= 1.0f);
  }
  for (const glm::uvec3& t : baked.triangles) {  // winding kept: the geometric normal agrees with the vertex normal
    const glm::vec3 g = glm::cross(baked.positions[t.y] - baked.positions[t.x], baked.positions[t.z] - baked.positions[t.x]);
    if (glm::length(g) > 1e-6f) {
      EXPECT_GT(glm::dot(g, baked.normals[t.x]), 0.0f);
    }
  }

  // Two texels of a 2.6 m x 3.4 m cell at 32 texels are 0.21 m.
  const pattern_check::Agreement r = pattern_check::compare(scene.materials[0], baked, tex, 0, 0.25f);
  EXPECT_EQ(r.mismatches, 0) << r.first_mismatch;
  EXPECT_GT(r.compared, r.samples / 2);
  EXPECT_GT(r.colours.size(), 20u);  // the wall and many different window glasses
}

TEST(PatternBake, GridUvsArePlanarAndTheTileKeepsThinLines) {
  renderer::SceneDesc scene;
  scene.materials.push_back(city_material(0));  // 0.25 m lines every 36 m, offset 18 m
  renderer::Mesh ground;
  ground.name = "ground";
  add_box(ground, {-100.0f, -1.0f, -80.0f}, {90.0f, 0.0f, 120.0f});
  PatternBaker baker(scene);
  const renderer::Mesh baked = baker.bake(ground);
  EXPECT_EQ(baked.positions, ground.positions);
  EXPECT_EQ(baked.triangles, ground.triangles);
  ASSERT_EQ(baked.uv0.size(), ground.positions.size());
  for (std::size_t k = 0; k < baked.uv0.size(); ++k) {
    EXPECT_FLOAT_EQ(baked.uv0[k].x, (ground.positions[k].x - 18.0f) / 36.0f);
    EXPECT_FLOAT_EQ(baked.uv0[k].y, (ground.positions[k].z - 18.0f) / 36.0f);
  }
  const renderer::Texture tex = baker.texture(0);
  ASSERT_EQ(tex.width(), 256);  // lines 1.78 texels wide
  EXPECT_EQ(tex.wrap_s(), renderer::Wrap::kRepeat);
  EXPECT_EQ(tex.wrap_t(), renderer::Wrap::kRepeat);
  const glm::vec3 line = scene.materials[0].secondary_color, asphalt = scene.materials[0].base_color;
  EXPECT_EQ(glm::vec3(tex.texel(0, 0)), line);          // the lines run along the tile's edges
  EXPECT_EQ(glm::vec3(tex.texel(255, 0)), line);
  EXPECT_EQ(glm::vec3(tex.texel(0, 128)), line);
  EXPECT_EQ(glm::vec3(tex.texel(2, 2)), asphalt);
  EXPECT_EQ(glm::vec3(tex.texel(128, 128)), asphalt);
  const pattern_check::Agreement r = pattern_check::compare(scene.materials[0], baked, tex, 0, 0.3f);
  EXPECT_EQ(r.mismatches, 0) << r.first_mismatch;
  EXPECT_GT(r.compared, r.samples / 2);

  // The tower's paving: 5 cm lines every 2 m need only 64 texels.
  renderer::SceneDesc tower = builtin_scene("tower");
  EXPECT_EQ(PatternBaker(tower).texture(0).width(), 64);
}

TEST(PatternBake, TheBakeTakesAFreeUvSetAndLeavesOtherMaterialsAlone) {
  renderer::SceneDesc scene;
  scene.textures.push_back(renderer::Texture::from_float(1, 1, 3, std::vector<float>{1, 1, 1}, renderer::Wrap::kRepeat, renderer::Wrap::kRepeat));
  renderer::Material windows = city_material(2);
  scene.materials.push_back({});                  // 0: solid
  scene.materials.push_back(windows);             // 1: baked on set 0
  windows.normal_map.texture = 0;
  scene.materials.push_back(windows);             // 2: set 0 read by the normal map: set 1
  windows.occlusion_map.texture = 0;
  windows.occlusion_map.uv = 1;
  scene.materials.push_back(windows);             // 3: both sets read: not baked
  windows = city_material(2);
  windows.base_color_map.texture = 0;
  scene.materials.push_back(windows);             // 4: has a base colour texture: not baked
  windows = city_material(2);
  windows.normal_map.texture = 9;
  scene.materials.push_back(windows);             // 5: a map without a texture reads nothing
  PatternBaker baker(scene);
  EXPECT_FALSE(baker.bakes(0));
  EXPECT_EQ(baker.uv_set(1), 0);
  EXPECT_EQ(baker.uv_set(2), 1);
  EXPECT_FALSE(baker.bakes(3));
  EXPECT_FALSE(baker.bakes(4));
  EXPECT_EQ(baker.uv_set(5), 0);
  EXPECT_FALSE(baker.bakes(6));

  // On set 1, the mesh's uv0 stays as it was; a mesh of an unbaked material is returned as is.
  renderer::Mesh wall;
  add_wall(wall, {0, 0, 0}, {10, 0, 0}, 0.0f, 10.0f);
  wall.uv0.assign(wall.positions.size(), glm::vec2(0.25f, 0.75f));
  wall.material = 2;
  const renderer::Mesh baked = baker.bake(wall);
  ASSERT_EQ(baked.uv1.size(), baked.positions.size());
  ASSERT_EQ(baked.uv0.size(), baked.positions.size());
  for (const glm::vec2& uv : baked.uv0) EXPECT_LT(glm::distance(uv, glm::vec2(0.25f, 0.75f)), 1e-6f);
  wall.material = 3;
  EXPECT_EQ(baker.bake(wall).positions, wall.positions);
}

TEST(PatternBake, WindowsTooFineToBakeAreAnErrorNamingTheMesh) {
  renderer::SceneDesc scene;
  scene.materials.push_back(city_material(2));
  scene.materials[0].scale = 1e-5f;  // 10 million cells along a 100 m wall
  renderer::Mesh wall;
  wall.name = "fine";
  add_wall(wall, {0, 0, 0.5f}, {100, 0, 0.5f}, 4.0f, 6.0f);
  PatternBaker baker(scene);
  try {
    baker.bake(wall);
    FAIL() << "expected renderer::Error";
  } catch (const renderer::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mesh fine: a triangle spans too many window cells"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace scenes
