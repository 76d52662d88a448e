// Unit tests of renderer/pattern.h: the procedural patterns' base colour at known points.
#include "renderer/pattern.h"

#include <gtest/gtest.h>

#include <bit>
#include <random>

namespace renderer {
namespace {

const glm::vec3 kUp(0, 1, 0), kFacingX(1, 0, 0);

// Grid lines 0.2 m wide every 2 m from 0.5; windows 0.6 of a 3 x 3.5 m cell.
Material grid_material() {
  Material m{.base_color = {1, 1, 1}};
  m.pattern = Pattern::kGrid;
  m.secondary_color = {0, 0, 0};
  m.scale = 2.0f;
  m.line_width = 0.2f;
  m.offset = 0.5f;
  return m;
}
Material windows_material() {
  Material m{.base_color = {0.5f, 0.5f, 0.5f}};
  m.pattern = Pattern::kWindows;
  m.secondary_color = {0.3f, 0.5f, 0.7f};
  m.scale = 3.0f;
  m.scale_y = 3.5f;
  m.line_width = 0.6f;
  return m;
}

TEST(Pattern, SolidIsTheBaseColourEverywhere) {
  const Material m{.base_color = {0.2f, 0.4f, 0.6f}};
  EXPECT_EQ(surface_albedo(m, {3.7f, -2.0f, 11.1f}, kUp), m.base_color);
}

TEST(Pattern, GridLinesSitAtOffsetPlusMultiplesOfTheScale) {
  const Material m = grid_material();
  EXPECT_EQ(surface_albedo(m, {0.5f, 0, 1.5f}, kUp), m.secondary_color);   // on the line x = 0.5
  EXPECT_EQ(surface_albedo(m, {2.55f, 0, 1.5f}, kUp), m.secondary_color);  // within half a width of x = 2.5
  EXPECT_EQ(surface_albedo(m, {1.5f, 0, 1.5f}, kUp), m.base_color);        // between lines
  EXPECT_EQ(surface_albedo(m, {1.5f, 0, 4.5f}, kUp), m.secondary_color);   // on the line z = 4.5
}

TEST(Pattern, WindowsAreOnWallsAboveTheFirstStoreyAndVaryPerCell) {
  const Material m = windows_material();
  EXPECT_EQ(surface_albedo(m, {1.5f, 5.0f, 1.5f}, kUp), m.base_color) << "roofs have no windows";
  EXPECT_EQ(surface_albedo(m, {0.0f, 2.0f, 1.5f}, kFacingX), m.base_color) << "no windows in the first storey";
  EXPECT_EQ(surface_albedo(m, {0.0f, 4.0f, 0.1f}, kFacingX), m.base_color) << "the wall between windows";
  const glm::vec3 a = surface_albedo(m, {0.0f, 3.5f * 1.5f, 1.5f}, kFacingX);  // middle of a window cell
  EXPECT_NE(a, m.base_color);
  bool varies = false;
  for (int cell = 1; cell < 8 && !varies; ++cell) varies = surface_albedo(m, {0.0f, 3.5f * 1.5f, 1.5f + 3.0f * cell}, kFacingX) != a;
  EXPECT_TRUE(varies) << "the glass colour varies from window to window";
}

// pattern_uniform may skip the shading's 3 x 3 filter only where all nine points have the
// colour it returns (the centre's), bit for bit: footprints of every size (from far inside a
// cell to across many), at random places, many of them put just beside a window or line edge
// (a few float steps off), on both patterns; and it must skip most small footprints (else it is
// no use).
TEST(Pattern, UniformFootprintsHaveTheCentreColourAtAllNinePoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const Material windows = windows_material(), grid = grid_material();
  auto bits = [](const glm::vec3& c) { return glm::uvec3(std::bit_cast<std::uint32_t>(c.x), std::bit_cast<std::uint32_t>(c.y), std::bit_cast<std::uint32_t>(c.z)); };
  int uniform_small = 0, small = 0;
  for (int i = 0; i < 400000; ++i) {
    const Material& m = i % 2 == 0 ? windows : grid;
    const float size = std::pow(10.0f, -6.0f + 7.0f * unit(rng));  // 1 um to 10 m
    glm::vec3 p(200.0f * unit(rng) - 100.0f, 40.0f * unit(rng), 200.0f * unit(rng) - 100.0f);
    if (i % 4 < 2) {  // beside an edge: a window's side, sill or lintel, or a grid line's edge
      const float edge = std::floor(p.x / 3.0f) * 3.0f + (i % 8 < 4 ? 0.6f : 2.4f);
      p.x = std::nextafter(edge, edge + (unit(rng) < 0.5f ? 1.0f : -1.0f)) + size * (unit(rng) - 0.5f) * 0.7f;
      if (i % 8 == 1) p.y = std::floor(p.y / 3.5f) * 3.5f + 3.5f * 0.3f + size * (unit(rng) - 0.5f);
      if (i % 8 == 3) p.z = std::floor(p.z / 2.0f) * 2.0f + 0.5f + 0.1f + size * (unit(rng) - 0.5f);
    }
    const glm::vec3 n = glm::normalize(glm::vec3(unit(rng) - 0.5f, 0.6f * (unit(rng) - 0.5f), (unit(rng) - 0.5f) * 0.01f));
    const glm::vec3 u = size * glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f);
    const glm::vec3 v = size * glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f);
    const std::optional<glm::vec3> uniform = pattern_uniform(m, p, u, v, i % 3 == 0 ? kUp : n);
    if (size < 1e-2f) ++small, uniform_small += uniform ? 1 : 0;
    if (!uniform) continue;
    const glm::vec3 centre = surface_albedo(m, p, i % 3 == 0 ? kUp : n);
    ASSERT_EQ(bits(*uniform), bits(centre)) << "case " << i;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const glm::vec3 q = p + (static_cast<float>(a) / 3.0f) * u + (static_cast<float>(b) / 3.0f) * v;
        ASSERT_EQ(bits(surface_albedo(m, q, i % 3 == 0 ? kUp : n)), bits(centre)) << "case " << i << " point " << a << "," << b;
      }
  }
  EXPECT_GT(uniform_small, small / 2) << "small footprints should mostly be uniform";
  // Not finite: never uniform.
  const float nan = std::nanf("");
  EXPECT_FALSE(pattern_uniform(windows, {nan, 5.0f, 1.0f}, {0.01f, 0, 0}, {0, 0.01f, 0}, kFacingX));
  EXPECT_FALSE(pattern_uniform(grid, {1.5f, 0.0f, 1.5f}, {nan, 0, 0}, {0, 0, 0.01f}, kUp));
}

}  // namespace
}  // namespace renderer
