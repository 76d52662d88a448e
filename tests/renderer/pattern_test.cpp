// Unit tests of renderer/pattern.h: the procedural patterns' base colour at known points.
#include "renderer/pattern.h"

#include <gtest/gtest.h>

namespace renderer {
namespace {

const glm::vec3 kUp(0, 1, 0), kFacingX(1, 0, 0);

TEST(Pattern, SolidIsTheBaseColourEverywhere) {
  const Material m{.base_color = {0.2f, 0.4f, 0.6f}};
  EXPECT_EQ(surface_albedo(m, {3.7f, -2.0f, 11.1f}, kUp), m.base_color);
}

TEST(Pattern, GridLinesSitAtOffsetPlusMultiplesOfTheScale) {
  Material m{.base_color = {1, 1, 1}};
  m.pattern = Pattern::kGrid;
  m.secondary_color = {0, 0, 0};
  m.scale = 2.0f;
  m.line_width = 0.2f;
  m.offset = 0.5f;
  EXPECT_EQ(surface_albedo(m, {0.5f, 0, 1.5f}, kUp), m.secondary_color);   // on the line x = 0.5
  EXPECT_EQ(surface_albedo(m, {2.55f, 0, 1.5f}, kUp), m.secondary_color);  // within half a width of x = 2.5
  EXPECT_EQ(surface_albedo(m, {1.5f, 0, 1.5f}, kUp), m.base_color);        // between lines
  EXPECT_EQ(surface_albedo(m, {1.5f, 0, 4.5f}, kUp), m.secondary_color);   // on the line z = 4.5
}

TEST(Pattern, WindowsAreOnWallsAboveTheFirstStoreyAndVaryPerCell) {
  Material m{.base_color = {0.5f, 0.5f, 0.5f}};
  m.pattern = Pattern::kWindows;
  m.secondary_color = {0.3f, 0.5f, 0.7f};
  m.scale = 3.0f;
  m.scale_y = 3.5f;
  m.line_width = 0.6f;
  EXPECT_EQ(surface_albedo(m, {1.5f, 5.0f, 1.5f}, kUp), m.base_color) << "roofs have no windows";
  EXPECT_EQ(surface_albedo(m, {0.0f, 2.0f, 1.5f}, kFacingX), m.base_color) << "no windows in the first storey";
  EXPECT_EQ(surface_albedo(m, {0.0f, 4.0f, 0.1f}, kFacingX), m.base_color) << "the wall between windows";
  const glm::vec3 a = surface_albedo(m, {0.0f, 3.5f * 1.5f, 1.5f}, kFacingX);  // middle of a window cell
  EXPECT_NE(a, m.base_color);
  bool varies = false;
  for (int cell = 1; cell < 8 && !varies; ++cell) varies = surface_albedo(m, {0.0f, 3.5f * 1.5f, 1.5f + 3.0f * cell}, kFacingX) != a;
  EXPECT_TRUE(varies) << "the glass colour varies from window to window";
}

}  // namespace
}  // namespace renderer
