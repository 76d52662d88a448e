#include "scenes/shot.h"

#include "scenes/error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <string>

namespace scenes {
namespace {

const char* kValid = R"({
  "scene":  { "builtin": "city" },
  "camera": {
    "path":   { "type": "catmull-rom", "alpha": 0.5,
                "points": [[0, 2, 30], [10, 3, 10], [0, 4, -10], [-12, 3, -25]] },
    "timing": { "duration": 6.0, "ease": "sine", "ease_in": 1.5, "ease_out": 1.5 },
    "look":   { "mode": "focus", "target": [0, 1, 0] },
    "up":     { "mode": "world", "vector": [0, 1, 0] },
    "fov_y":  50
  },
  "output": { "dir": "out/city", "name": "frame.####.exr", "fps": 24,
              "resolution": [640, 360], "spp": 4, "integrator": "direct" }
})";

// Replaces the first occurrence of `from` in kValid.
std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// Parses and returns the error; fails the test if parsing succeeds.
InputError error_of(const std::string& text) {
  try {
    parse_shot(text, "shot.json", "/shots");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", "", "");
}

TEST(Shot, ParsesTheDocumentedExample) {
  const Shot s = parse_shot(kValid, "shot.json", "/shots");
  EXPECT_EQ(s.scene.builtin, "city");
  EXPECT_EQ(s.camera.path.type, animation::PathType::kCatmullRom);
  ASSERT_EQ(s.camera.path.points.size(), 4u);
  EXPECT_EQ(s.camera.path.points[1], glm::dvec3(10, 3, 10));
  EXPECT_EQ(s.camera.timing.duration, 6.0);
  EXPECT_EQ(s.camera.timing.ease, animation::Ease::kSine);
  EXPECT_EQ(s.camera.timing.ease_in, 1.5);
  EXPECT_EQ(s.camera.look.mode, animation::LookSpec::Mode::kFocus);
  EXPECT_EQ(s.camera.look.target, glm::dvec3(0, 1, 0));
  EXPECT_NEAR(s.camera.fov_y_rad, 50.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(s.output.dir, std::filesystem::path("/shots/out/city"));  // relative to the shot
  EXPECT_EQ(s.output.width, 640);
  EXPECT_EQ(s.output.height, 360);
  EXPECT_EQ(s.frame_count(), 144);
  EXPECT_EQ(s.first_frame(), 0);
  EXPECT_EQ(s.last_frame(), 143);
}

TEST(Shot, UnknownKeysNameTheirJsonPathAndSuggestTheFix) {
  const InputError e = error_of(with("\"duration\"", "\"duraton\""));
  EXPECT_EQ(e.file(), "shot.json");
  EXPECT_EQ(e.where(), "/camera/timing/duraton");
  EXPECT_NE(std::string(e.what()).find("did you mean 'duration'"), std::string::npos) << e.what();
  EXPECT_EQ(error_of(with("\"fov_y\"", "\"fovy\"")).where(), "/camera/fovy");
  EXPECT_EQ(error_of(with("\"scene\":  {", "\"scene\":  { \"colour\": 1,")).where(), "/scene/colour");
  EXPECT_EQ(error_of(with("{\n  \"scene\"", "{\"extra\": true, \"scene\"")).where(), "/extra");
}

TEST(Shot, WrongTypesAndRangesNameTheValue) {
  EXPECT_EQ(error_of(with("\"duration\": 6.0", "\"duration\": \"6\"")).where(), "/camera/timing/duration");
  EXPECT_EQ(error_of(with("[10, 3, 10]", "[10, 3]")).where(), "/camera/path/points/1");
  EXPECT_EQ(error_of(with("[10, 3, 10]", "[10, \"x\", 10]")).where(), "/camera/path/points/1/1");
  EXPECT_EQ(error_of(with("\"duration\": 6.0", "\"duration\": -1")).where(), "/camera/timing/duration");
  EXPECT_EQ(error_of(with("\"ease_out\": 1.5", "\"ease_out\": 5.5")).where(), "/camera/timing/ease_out");
  EXPECT_EQ(error_of(with("\"fov_y\":  50", "\"fov_y\": 180")).where(), "/camera/fov_y");
  EXPECT_EQ(error_of(with("\"alpha\": 0.5", "\"alpha\": 2")).where(), "/camera/path/alpha");
  EXPECT_EQ(error_of(with("\"ease\": \"sine\"", "\"ease\": \"cubic\"")).where(), "/camera/timing/ease");
  EXPECT_EQ(error_of(with("[640, 360]", "[640]")).where(), "/output/resolution");
  EXPECT_EQ(error_of(with("\"spp\": 4", "\"spp\": 0")).where(), "/output/spp");
  EXPECT_EQ(error_of(with("\"spp\": 4", "\"spp\": 2.5")).where(), "/output/spp");
  EXPECT_EQ(error_of(with("frame.####.exr", "frame.exr")).where(), "/output/name");
  EXPECT_EQ(error_of(with("frame.####.exr", "frame.####.png")).where(), "/output/name");
  EXPECT_EQ(error_of(with("\"builtin\": \"city\"", "\"builtin\": \"town\"")).where(), "/scene/builtin");
}

TEST(Shot, FeaturesOfLaterVersionsAreRejectedExplicitly) {
  const InputError e = error_of(with("\"mode\": \"focus\"", "\"mode\": \"secant\""));
  EXPECT_EQ(e.where(), "/camera/look/mode");
  EXPECT_NE(std::string(e.what()).find("not supported by this version"), std::string::npos);
  EXPECT_EQ(error_of(with("\"direct\"", "\"path\"")).where(), "/output/integrator");
  EXPECT_EQ(error_of(with("\"fov_y\":  50", "\"fov_y\": 50, \"roll_deg\": [[0, 1]]")).where(), "/camera/roll_deg");
}

TEST(Shot, MalformedJsonReportsLineAndColumn) {
  const InputError e = error_of("{\n  \"scene\": {\"builtin\": \"city\"},\n  \"camera\": [1,,2]\n}");
  EXPECT_EQ(e.where().rfind("line 3", 0), 0u) << e.where();
}

TEST(Shot, MissingFileIsAnInputError) {
  EXPECT_THROW(load_shot("/nonexistent/shot.json"), InputError);
}

TEST(Shot, FrameFileNamesArePadded) {
  EXPECT_EQ(frame_file_name("frame.####.exr", 7), "frame.0007.exr");
  EXPECT_EQ(frame_file_name("f_##.exr", 123), "f_123.exr");
  EXPECT_EQ(frame_file_name("#.exr", 0), "0.exr");
}

TEST(Shot, DefaultShotIsAboutFourSecondsAt24FpsIn640x360) {
  const Shot s = default_shot();
  EXPECT_EQ(s.frame_count(), 96);
  EXPECT_EQ(s.output.width, 640);
  EXPECT_EQ(s.output.height, 360);
  EXPECT_GT(s.camera.timing.ease_in, 0.0);
  EXPECT_GT(s.camera.timing.ease_out, 0.0);
  EXPECT_EQ(s.camera.look.mode, animation::LookSpec::Mode::kFocus);
}

TEST(Shot, ShippedExamplesParse) {
  const std::filesystem::path dir = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / "scenes" / "examples";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW(load_shot(entry.path())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace scenes
