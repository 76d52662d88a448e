// Unit tests of app/shot_hash.h: what the hash of a shot depends on.
#include "app/shot_hash.h"

#include "scenes/shot.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace app {
namespace {

namespace fs = std::filesystem;

using test_support::fresh_dir;

TEST(ShotHash, ChangesWithWhatChangesPixelsOnly) {
  const fs::path d = fresh_dir("hash");
  auto write = [&](const std::string& name, const std::string& output, double target_y) {
    std::ofstream(d / name) << R"({"scene": {"builtin": "city"},
      "camera": {"path": {"points": [[0, 5, 40], [0, 5, 10]]}, "timing": {"duration": 1},
                 "look": {"mode": "focus", "target": [0, )" << target_y << R"(, 0]}},
      "output": )" << output << "}";
    return d / name;
  };
  auto hash = [&](const fs::path& p) { return shot_hash(p, scenes::load_shot(p)); };
  const std::string base = hash(write("a.json", R"({"dir": "x", "spp": 2})", 8));
  EXPECT_EQ(base.size(), 64u);
  EXPECT_EQ(hash(write("b.json", R"({"dir": "elsewhere", "spp": 2, "frames": [3, 5], "name": "o.##.exr"})", 8)), base);
  EXPECT_NE(hash(write("c.json", R"({"dir": "x", "spp": 3})", 8)), base);
  EXPECT_NE(hash(write("d.json", R"({"dir": "x", "spp": 2})", 8.5)), base);
  // Command-line overrides act through the effective output values.
  scenes::Shot s = scenes::load_shot(d / "a.json");
  s.output.spp = 3;
  EXPECT_EQ(shot_hash(d / "a.json", s), hash(d / "c.json"));
  // Scene input files count by content.
  const fs::path box = fs::path(FLYTHROUGH_SOURCE_DIR) / "../shared/gltf/Box/Box.glb";
  fs::copy_file(box, d / "m.glb");
  const scenes::Shot ms = scenes::default_shot();
  const std::string model = shot_hash(d / "m.glb", ms);
  std::ofstream(d / "m.glb", std::ios::app) << '\0';
  EXPECT_NE(shot_hash(d / "m.glb", ms), model);
  EXPECT_NE(shot_hash(std::nullopt, ms), model);
  fs::remove_all(d);
}

}  // namespace
}  // namespace app
