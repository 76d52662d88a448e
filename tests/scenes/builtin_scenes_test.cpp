#include "scenes/builtin_scenes.h"

#include "scenes/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace scenes {
namespace {

TEST(BuiltinScenes, CityIsLargeWellFormedAndDeterministic) {
  const renderer::SceneDesc a = builtin_scene("city");
  EXPECT_GE(a.triangle_count(), 200000u);
  for (const auto& m : a.meshes) {
    ASSERT_LT(m.material, a.materials.size()) << m.name;
    EXPECT_TRUE(m.normals.empty() || m.normals.size() == m.positions.size()) << m.name;
    for (const auto& t : m.triangles) {
      ASSERT_LT(std::max({t.x, t.y, t.z}), m.positions.size()) << m.name;
    }
    for (const auto& p : m.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z)) << m.name;
  }
  const renderer::SceneDesc b = builtin_scene("city");
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) EXPECT_EQ(a.meshes[i].positions, b.meshes[i].positions);
}

TEST(BuiltinScenes, UnknownNameIsAnInputError) {
  EXPECT_THROW(builtin_scene("atlantis"), InputError);
}

}  // namespace
}  // namespace scenes
