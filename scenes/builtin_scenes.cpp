#include "scenes/builtin_scenes.h"

#include "renderer/sampler.h"
#include "scenes/error.h"
#include "scenes/mesh_builder.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace scenes {
namespace {

// Deterministic value in [0, 1) from integer coordinates.
float unit_hash(int a, int b, int c) {
  using renderer::hash32;
  const std::uint32_t h =
      hash32(hash32(hash32(static_cast<std::uint32_t>(a) + 0x632be5abu) ^ static_cast<std::uint32_t>(b)) ^
             (static_cast<std::uint32_t>(c) * 0x9e3779b9u));
  return static_cast<float>(h >> 8) / 16777216.0f;
}

constexpr int kBlocks = 4;           // blocks from the centre in each direction (9 x 9)
constexpr float kPeriod = 36.0f;     // block + street
constexpr float kHalfBlock = 12.0f;  // pavement half-size
constexpr float kKerb = 0.18f;       // pavement height
constexpr float kLotHalf = 9.5f;     // buildings stay inside this
constexpr float kPi = constants::kPiF;

renderer::Mesh named_mesh(const std::string& name, std::uint32_t material) {
  renderer::Mesh m;
  m.name = name;
  m.material = material;
  return m;
}

// Builds "city" step by step; each step adds its materials and meshes in scene order.
class CityBuilder {
 public:
  renderer::SceneDesc build() {
    add_ground();
    add_pavements();
    add_buildings();
    add_street_trees();
    add_plaza();
    d_.sun = renderer::Sun{.direction = {0.55f, 0.62f, 0.42f},
                           .irradiance = {3.1f, 2.8f, 2.35f},
                           .angular_radius_rad = 0.00465f};
    d_.sky = renderer::Sky{.zenith = {0.22f, 0.42f, 0.85f}, .horizon = {0.78f, 0.84f, 0.92f}, .ground = {0.3f, 0.28f, 0.26f}};
    return std::move(d_);
  }

 private:
  std::uint32_t material(const renderer::Material& m) {
    d_.materials.push_back(m);
    return static_cast<std::uint32_t>(d_.materials.size() - 1);
  }

  // Calls f(bx, bz, centre) for every block, bx then bz from -kBlocks to kBlocks.
  template <typename F>
  static void for_each_block(F&& f) {
    for (int bx = -kBlocks; bx <= kBlocks; ++bx) {
      for (int bz = -kBlocks; bz <= kBlocks; ++bz) {
        f(bx, bz, glm::vec3(static_cast<float>(bx) * kPeriod, 0.0f, static_cast<float>(bz) * kPeriod));
      }
    }
  }

  // Ground: asphalt with pale lane lines along the street centres.
  void add_ground() {
    const auto asphalt = material({.base_color = {0.09f, 0.09f, 0.10f},
                                   .pattern = renderer::Pattern::kGrid,
                                   .secondary_color = {0.75f, 0.72f, 0.60f},
                                   .scale = kPeriod,
                                   .line_width = 0.25f,
                                   .offset = kPeriod / 2});
    renderer::Mesh ground = named_mesh("ground", asphalt);
    const float extent = kPeriod * (kBlocks + 6);
    add_box(ground, {-extent, -1.0f, -extent}, {extent, 0.0f, extent});
    d_.meshes.push_back(std::move(ground));
  }

  void add_pavements() {
    renderer::Mesh pave = named_mesh("pavements", material({.base_color = {0.50f, 0.49f, 0.46f}}));
    for_each_block([&](int, int, const glm::vec3& c) {
      add_box(pave, c + glm::vec3(-kHalfBlock, 0.0f, -kHalfBlock), c + glm::vec3(kHalfBlock, kKerb, kHalfBlock));
    });
    d_.meshes.push_back(std::move(pave));
  }

  // Six facade colours, one mesh each; every block but the plaza has buildings.
  void add_buildings() {
    const std::array<glm::vec3, 6> facade = {glm::vec3{0.62f, 0.58f, 0.52f}, glm::vec3{0.74f, 0.64f, 0.49f},
                                             glm::vec3{0.55f, 0.31f, 0.23f}, glm::vec3{0.80f, 0.79f, 0.76f},
                                             glm::vec3{0.46f, 0.51f, 0.57f}, glm::vec3{0.71f, 0.46f, 0.33f}};
    std::array<renderer::Mesh, 6> buildings;
    for (std::size_t i = 0; i < buildings.size(); ++i) {
      buildings[i].name = "buildings_" + std::to_string(i);
      buildings[i].material = material({.base_color = facade[i],
                                        .pattern = renderer::Pattern::kWindows,
                                        .secondary_color = {0.10f, 0.13f, 0.18f},
                                        .scale = 2.6f,
                                        .scale_y = 3.4f,
                                        .line_width = 0.55f});
    }
    for_each_block([&](int bx, int bz, const glm::vec3& c) {
      if (bx == 0 && bz == 0) return;  // the plaza
      add_block_buildings(buildings, bx, bz, c);
    });
    for (auto& b : buildings) d_.meshes.push_back(std::move(b));
  }

  // Four lots per block; each building has up to three setback tiers. Buildings grow
  // taller towards the centre (a downtown) with hashed variation.
  static void add_block_buildings(std::array<renderer::Mesh, 6>& buildings, int bx, int bz, const glm::vec3& c) {
    const float dist = std::sqrt(static_cast<float>(bx * bx + bz * bz));
    for (int lot = 0; lot < 4; ++lot) {
      const float sx = (lot & 1) ? 1.0f : -1.0f, sz = (lot & 2) ? 1.0f : -1.0f;
      const glm::vec3 lc = c + glm::vec3(sx * kLotHalf / 2, kKerb, sz * kLotHalf / 2);
      const float r1 = unit_hash(bx, bz, lot), r2 = unit_hash(bz, bx, lot + 11);
      float height = (10.0f + 42.0f * r1 * r1) * (1.25f - 0.12f * dist) + 6.0f;
      float half = kLotHalf / 2 - 0.4f - 0.8f * r2;
      const auto style = static_cast<std::size_t>(unit_hash(bx + 5, bz - 3, lot) * 6.0f) % 6;
      float y = kKerb;
      const int tiers = 1 + static_cast<int>(r2 * 2.99f);
      for (int t = 0; t < tiers; ++t) {
        const float top = y + height * (t == 0 ? (tiers == 1 ? 1.0f : 0.6f) : 0.4f / static_cast<float>(tiers - 1));
        add_box(buildings[style], glm::vec3(lc.x - half, y, lc.z - half), glm::vec3(lc.x + half, top, lc.z + half));
        y = top;
        half *= 0.72f;
      }
    }
  }

  // Street trees along the block edges (two per side, skipping the corners).
  void add_street_trees() {
    renderer::Mesh canopy = named_mesh("tree_canopies", material({.base_color = {0.16f, 0.33f, 0.10f}}));
    renderer::Mesh trunks = named_mesh("tree_trunks", material({.base_color = {0.30f, 0.22f, 0.15f}}));
    for_each_block([&](int bx, int bz, const glm::vec3& c) {
      for (int side = 0; side < 4; ++side) {
        for (int k = 0; k < 2; ++k) {
          const float along = (k == 0 ? -4.5f : 4.5f);
          const float edge = kHalfBlock - 1.3f;
          const glm::vec3 off = side == 0 ? glm::vec3(along, 0, edge)
                                : side == 1 ? glm::vec3(along, 0, -edge)
                                : side == 2 ? glm::vec3(edge, 0, along)
                                            : glm::vec3(-edge, 0, along);
          const float h = 3.2f + 1.6f * unit_hash(bx * 8 + side, bz * 8 + k, 7);
          const glm::vec3 base = c + off + glm::vec3(0, kKerb, 0);
          add_cylinder(trunks, base, 0.18f, h, 8);
          add_icosphere(canopy, base + glm::vec3(0, h + 0.6f, 0), 1.5f + 0.5f * unit_hash(bx, bz, side * 2 + k), 2);
        }
      }
    });
    d_.meshes.push_back(std::move(trunks));
    d_.meshes.push_back(std::move(canopy));
  }

  // The plaza: a dome on a plinth in a ring of columns, four spheres on pedestals.
  void add_plaza() {
    const auto marble = material({.base_color = {0.86f, 0.85f, 0.81f}});
    const auto gold = material({.base_color = {0.83f, 0.62f, 0.26f}});
    const auto stone = material({.base_color = {0.66f, 0.63f, 0.58f}});
    renderer::Mesh dome = named_mesh("dome", marble);
    add_cylinder(dome, {0.0f, kKerb, 0.0f}, 6.2f, 1.6f, 96);
    add_sphere(dome, {0.0f, kCityDomeY, 0.0f}, 7.0f, 192, 96);
    renderer::Mesh columns = named_mesh("columns", stone);
    for (int i = 0; i < 16; ++i) {
      const float phi = 2.0f * kPi * static_cast<float>(i) / 16.0f;
      const glm::vec3 base(10.0f * portable::cos(phi), kKerb, 10.0f * portable::sin(phi));
      add_cylinder(columns, base, 0.45f, 9.0f, 48);
      add_box(columns, base + glm::vec3(-0.7f, 9.0f, -0.7f), base + glm::vec3(0.7f, 9.5f, 0.7f));
    }
    renderer::Mesh spheres = named_mesh("spheres", gold);
    for (int i = 0; i < 4; ++i) {
      const float x = (i & 1) ? 10.6f : -10.6f, z = (i & 2) ? 10.6f : -10.6f;
      add_box(columns, {x - 0.8f, kKerb, z - 0.8f}, {x + 0.8f, kKerb + 1.2f, z + 0.8f});
      add_sphere(spheres, {x, kKerb + 1.2f + 1.1f, z}, 1.1f, 128, 64);
    }
    for (renderer::Mesh* m : {&dome, &columns, &spheres}) d_.meshes.push_back(std::move(*m));
  }

  renderer::SceneDesc d_;
};

// The side walls of a square prism from y0 to y1 around the y axis, half width h, as a grid of
// `across` x `up` quads per side with per-face normals (so deformers have vertices to bend).
void add_tower_band(renderer::Mesh& m, float h, float y0, float y1, int across, int up) {
  const glm::vec3 corners[4] = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};
  for (int side = 0; side < 4; ++side) {
    const glm::vec3 a = corners[side], b = corners[(side + 1) % 4];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, glm::vec3(0, 1, 0)));
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int j = 0; j <= up; ++j)
      for (int i = 0; i <= across; ++i) {
        const float u = static_cast<float>(i) / static_cast<float>(across), v = static_cast<float>(j) / static_cast<float>(up);
        m.positions.push_back(a + u * (b - a) + glm::vec3(0, y0 + v * (y1 - y0), 0));
        m.normals.push_back(n);
      }
    const auto row = static_cast<std::uint32_t>(across + 1);
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(up); ++j)
      for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(across); ++i) {
        const std::uint32_t q = base + j * row + i;
        m.triangles.push_back({q, q + 1, q + row + 1});
        m.triangles.push_back({q, q + row + 1, q + row});
      }
  }
}

// "tower": a 4 m square, 24.6 m tall tower of alternating concrete and glass storeys on a paved
// square, finely subdivided so that deformers (twist, taper, bend) curve it smoothly.
renderer::SceneDesc tower_scene() {
  renderer::SceneDesc d;
  d.materials.push_back({.base_color = {0.55f, 0.55f, 0.52f}, .pattern = renderer::Pattern::kGrid, .secondary_color = {0.35f, 0.35f, 0.33f},
                         .scale = 2.0f, .line_width = 0.05f});
  d.materials.push_back({.base_color = {0.85f, 0.83f, 0.78f}});                                           // concrete
  d.materials.push_back({.base_color = {0.20f, 0.32f, 0.45f}, .metallic = 0.0f, .roughness = 0.15f, .specular = 1.0f});  // glass
  renderer::Mesh ground = named_mesh("ground", 0);
  add_box(ground, {-40.0f, -1.0f, -40.0f}, {40.0f, 0.0f, 40.0f});
  d.meshes.push_back(std::move(ground));
  renderer::Mesh concrete = named_mesh("tower/concrete", 1), glass = named_mesh("tower/glass", 2);
  constexpr int kStoreys = 8;
  constexpr float kStorey = 3.0f;
  for (int k = 0; k < kStoreys; ++k) {
    const float y = static_cast<float>(k) * kStorey;
    add_tower_band(concrete, 2.0f, y, y + 0.9f, 24, 6);
    add_tower_band(glass, 1.95f, y + 0.9f, y + kStorey, 24, 18);
  }
  add_box(concrete, {-2.1f, kStoreys * kStorey, -2.1f}, {2.1f, kStoreys * kStorey + 0.6f, 2.1f});  // roof
  d.meshes.push_back(std::move(concrete));
  d.meshes.push_back(std::move(glass));
  return d;
}

}  // namespace

std::vector<std::string> builtin_scene_names() { return {"city", "tower"}; }

renderer::SceneDesc builtin_scene(const std::string& name) {
  if (name == "city") return CityBuilder().build();
  if (name == "tower") return tower_scene();
  std::string list;
  for (const auto& n : builtin_scene_names()) list += (list.empty() ? "\"" : ", \"") + n + "\"";
  throw InputError("<builtin>", "", "unknown built-in scene \"" + name + "\"; expected one of " + list);
}

}  // namespace scenes
