// Unit tests of app/shot_input.h: the one loading path of every command, integrator names and
// the thread limit.
#include "app/shot_input.h"

#include "scenes/error.h"
#include "tests/scratch.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <fstream>
#include <thread>

namespace app {
namespace {

namespace fs = std::filesystem;

const fs::path kShared = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf";

class ShotInputTest : public test_support::ScratchDirTest {
 protected:
  ShotInputTest() : ScratchDirTest("shot_input") {}
  fs::path write_shot(const std::string& text) {
    const fs::path p = dir_ / "shot.json";
    std::ofstream(p) << text;
    return p;
  }
};

TEST_F(ShotInputTest, TheDefaultShotLoadsItsSceneOnDemandAndOnce) {
  ShotInput in = read_shot_input(std::nullopt);
  EXPECT_FALSE(in.model);
  EXPECT_FALSE(in.source);
  EXPECT_FALSE(in.desc) << "a shot file's scene waits for load_scene";
  EXPECT_EQ(in.shot.source, scenes::default_shot().source);
  load_scene(in);
  ASSERT_TRUE(in.desc);
  const std::size_t triangles = in.desc->triangle_count();
  EXPECT_GT(triangles, 0u);
  in.desc->meshes.clear();  // a second call must not load again
  load_scene(in);
  EXPECT_TRUE(in.desc->meshes.empty());
}

TEST_F(ShotInputTest, AModelIsLoadedWholeAndFlownAround) {
  ShotInput in = read_shot_input(kShared / "Box" / "Box.glb");
  EXPECT_TRUE(in.model);
  ASSERT_TRUE(in.desc);
  EXPECT_EQ(in.desc->triangle_count(), 12u);
  EXPECT_GT(in.shot.frame_count(), 1);
  apply_scene_camera(in);  // nothing for models
  EXPECT_EQ(in.desc->triangle_count(), 12u);
}

TEST_F(ShotInputTest, UseCameraLoadsTheSceneAndTakesItsCamera) {
  const fs::path duck = kShared / "Duck" / "Duck.glb";
  ShotInput in = read_shot_input(write_shot(R"({"scene": {"gltf": ")" + duck.string() +
                                            R"(", "use_camera": "nodes[1]"}, "camera": {"timing": {"duration": 0.5}}})"));
  EXPECT_FALSE(in.desc);
  apply_scene_camera(in);
  ASSERT_TRUE(in.desc);
  ASSERT_EQ(in.cameras.size(), 1u);
  ASSERT_EQ(in.shot.camera.path.points.size(), 1u);
  EXPECT_LT(glm::length(in.shot.camera.path.points[0] - in.cameras[0].position), 1e-12);
}

TEST_F(ShotInputTest, WithoutUseCameraTheSceneStaysUnloaded) {
  ShotInput in = read_shot_input(write_shot(R"({"scene": {"builtin": "city"}, "camera": {"path": {"type": "linear", "points": [[0, 2, 0], [10, 2, 0]]}, "timing": {"duration": 1}}})"));
  apply_scene_camera(in);
  EXPECT_FALSE(in.desc);
}

TEST(IntegratorNamed, MapsTheThreeNamesAndNamesTheSourceOfAnyOther) {
  EXPECT_EQ(integrator_named("preview", "--integrator"), renderer::Integrator::kPreview);
  EXPECT_EQ(integrator_named("direct", "--integrator"), renderer::Integrator::kDirect);
  EXPECT_EQ(integrator_named("path", "--integrator"), renderer::Integrator::kPath);
  try {
    integrator_named("paths", "shot.json", "/output/integrator");
    FAIL() << "no error";
  } catch (const scenes::InputError& e) {
    EXPECT_EQ(e.where(), "/output/integrator");
    EXPECT_NE(std::string(e.what()).find("unknown integrator \"paths\""), std::string::npos) << e.what();
  }
}

TEST(ThreadLimit, CapsTbbForItsLifetime) {
  const std::size_t before = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  {
    const ThreadLimit limit(1);
    EXPECT_EQ(limit.threads(), 1);
    EXPECT_EQ(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), 1u);
  }
  EXPECT_EQ(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), before);
  const ThreadLimit all(0);
  EXPECT_EQ(all.threads(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), before);
}

}  // namespace
}  // namespace app
