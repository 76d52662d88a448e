#include "scenes/shot.h"

#include "animation/camera_rig.h"
#include "animation/rotation.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include <gtest/gtest.h>

#include <cmath>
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
  EXPECT_EQ(error_of(with("\"spp\": 4", "\"spp\": 4, \"aovs\": [\"depth\", \"motion\"]")).where(), "/output/aovs");
  EXPECT_EQ(error_of(with("\"spp\": 4", "\"spp\": 4, \"aovs\": [\"id\", \"id\"]")).where(), "/output/aovs");
  EXPECT_EQ(parse_shot(with("\"spp\": 4", "\"spp\": 4, \"aovs\": [\"normal\", \"depth\"]"), "s.json", "/").output.aovs.size(), 2u);
  EXPECT_EQ(error_of(with("\"spp\": 4", "\"spp\": 2.5")).where(), "/output/spp");
  EXPECT_EQ(error_of(with("frame.####.exr", "frame.exr")).where(), "/output/name");
  EXPECT_EQ(error_of(with("frame.####.exr", "frame.####.png")).where(), "/output/name");
  EXPECT_EQ(error_of(with("frame.####.exr", "frame\\u0000.####.exr")).where(), "/output/name");  // a NUL would cut the name
  EXPECT_EQ(error_of(with("frame.####.exr", ".frame.####.exr")).where(), "/output/name");         // hidden: `checksum DIR` skips it
  EXPECT_EQ(error_of(with("\"dir\": \"out/city\"", "\"dir\": \"out\\u0000/city\"")).where(), "/output/dir");
  EXPECT_EQ(error_of(with("\"builtin\": \"city\"", "\"builtin\": \"town\"")).where(), "/scene/builtin");
}

TEST(Shot, FeaturesOfLaterVersionsAreRejectedExplicitly) {
  const InputError e = error_of(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"animation\": \"all\" }"));
  EXPECT_EQ(e.where(), "/scene/animation");
  EXPECT_NE(std::string(e.what()).find("needs a glTF scene"), std::string::npos);
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"gltf\": \"a.glb\" }")).where(), "/scene/gltf");  // missing file
  EXPECT_EQ(error_of(with("\"direct\"", "\"photon\"")).where(), "/output/integrator");
  EXPECT_EQ(error_of(with("\"direct\"", "\"path\", \"max_bounces\": -1")).where(), "/output/max_bounces");
  EXPECT_EQ(parse_shot(with("\"direct\"", "\"path\", \"max_bounces\": 3"), "s.json", "/").output.max_bounces, 3);
}

TEST(Shot, FramingBlocksParseAndValidate) {
  const Shot secant = parse_shot(with("{ \"mode\": \"focus\", \"target\": [0, 1, 0] }", "{\"mode\": \"secant\", \"ahead\": 2.5}"),
                                 "shot.json", "/");
  EXPECT_EQ(secant.camera.look.mode, animation::LookSpec::Mode::kSecant);
  EXPECT_EQ(secant.camera.look.ahead, 2.5);
  EXPECT_EQ(error_of(with("{ \"mode\": \"focus\", \"target\": [0, 1, 0] }", "{\"mode\": \"secant\", \"ahead\": 0}")).where(),
            "/camera/look/ahead");
  EXPECT_EQ(error_of(with("\"vector\": [0, 1, 0]", "\"vector\": [0, 0, 0]")).where(), "/camera/up/vector");
  for (const char* mode : {"frenet", "rmf"}) {
    const Shot s = parse_shot(with("\"mode\": \"world\", \"vector\": [0, 1, 0]", std::string("\"mode\": \"") + mode + "\""),
                              "shot.json", "/");
    EXPECT_NE(s.camera.up.mode, animation::UpSpec::Mode::kWorld);
  }
  const Shot curve = parse_shot(with("\"mode\": \"world\", \"vector\": [0, 1, 0]",
                                     "\"mode\": \"curve\", \"path\": {\"type\": \"linear\", \"points\": [[0, 9, 0], [1, 9, 0]]}"),
                                "shot.json", "/");
  ASSERT_TRUE(curve.camera.up.path.has_value());
  EXPECT_EQ(curve.camera.up.path->points.size(), 2u);
  const Shot moving = parse_shot(with("\"target\": [0, 1, 0]", "\"target_path\": {\"type\": \"linear\", \"points\": [[0, 1, 0], [5, 1, 0]]}"),
                                 "shot.json", "/");
  EXPECT_TRUE(moving.camera.look.target_path.has_value());
  EXPECT_EQ(error_of(with("\"target\": [0, 1, 0]", "\"target\": [0, 1, 0], \"target_path\": {}")).where(), "/camera/look/target");
  // Roll and fov keys are degrees over time.
  const Shot keyed = parse_shot(with("\"fov_y\":  50", "\"fov_y\": [[0, 40], [6, 60]], \"roll_deg\": [[0, 0], [3, 90]]"), "shot.json", "/");
  ASSERT_EQ(keyed.camera.roll_keys.size(), 2u);
  EXPECT_NEAR(keyed.camera.roll_keys[1].y, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(keyed.camera.fov_keys[1].y, std::numbers::pi / 3, 1e-15);
  EXPECT_EQ(error_of(with("\"fov_y\":  50", "\"fov_y\": [[0, 40], [6, 190]]")).where(), "/camera/fov_y/1/1");
  EXPECT_EQ(error_of(with("\"fov_y\":  50", "\"roll_deg\": [[1, 0], [0, 5]]")).where(), "/camera/roll_deg/1/0");
}

TEST(Shot, OrientationKeysParseAndRejectZeroQuaternions) {
  const std::string look = "{ \"mode\": \"focus\", \"target\": [0, 1, 0] }";
  const Shot q = parse_shot(with(look, R"({"mode": "keys", "key_times": [0, 2, 4], "interpolation": "squad",
      "quaternions": [[1, 0, 0, 0], [0, 0, 2, 0], [0.5, 0.5, 0.5, 0.5]]})"), "shot.json", "/");
  ASSERT_EQ(q.camera.look.quaternions.size(), 3u);
  EXPECT_NEAR(q.camera.look.quaternions[1].y, 1.0, 1e-15);  // non-unit keys are normalised
  EXPECT_EQ(q.camera.look.interpolation, animation::Interpolation::kSquad);
  const Shot e = parse_shot(with(look, R"({"mode": "keys", "key_times": [0, 2], "order": "zyx", "interpolation": "euler",
      "euler_deg": [[0, 0, 0], [90, 10, 0]]})"), "shot.json", "/");
  EXPECT_EQ(e.camera.look.order, animation::EulerOrder::kZYX);
  EXPECT_NEAR(e.camera.look.euler[1].x, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(error_of(with(look, R"({"mode": "keys", "key_times": [0, 2], "quaternions": [[1, 0, 0, 0], [0, 0, 0, 0]]})")).where(),
            "/camera/look/quaternions/1");
  EXPECT_EQ(error_of(with(look, R"({"mode": "keys", "key_times": [0, 2], "quaternions": [[1, 0, 0, 0]]})")).where(),
            "/camera/look/quaternions");
  EXPECT_EQ(error_of(with(look, R"({"mode": "keys", "key_times": [0, 2], "order": "xyx", "euler_deg": [[0, 0, 0], [1, 1, 1]]})")).where(),
            "/camera/look/order");
  EXPECT_EQ(error_of(with(look, R"({"mode": "keys", "key_times": [2, 0], "euler_deg": [[0, 0, 0], [1, 1, 1]]})")).where(),
            "/camera/look/key_times/1");
}

// A shot whose camera.path and camera.timing are replaced.
std::string with_path_timing(const std::string& path, const std::string& timing) {
  return R"({"scene": {"builtin": "city"}, "camera": {"path": )" + path + R"(, "timing": )" + timing + "}}";
}

TEST(Shot, EveryPathTypeAndTimingModeParses) {
  const char* five = R"([[0,0,0],[1,0,0],[2,1,0],[3,1,1],[4,0,1]])";
  const char* seven = R"([[0,0,0],[1,0,0],[2,1,0],[3,1,1],[4,0,1],[5,0,2],[6,1,2]])";
  const std::string paths[] = {
      std::string(R"({"type": "linear", "points": )") + five + "}",
      std::string(R"({"type": "catmull-rom", "alpha": 1, "closed": true, "points": )") + five + "}",
      std::string(R"({"type": "kochanek-bartels", "tcb": [[0,0,0],[0.5,0,0],[0,-1,0],[0,0,1],[0,0,0]], "points": )") + five + "}",
      std::string(R"({"type": "bspline", "points": )") + five + "}",
      std::string(R"({"type": "bspline", "interpolate": false, "points": )") + five + "}",
      std::string(R"({"type": "bezier", "points": )") + seven + R"(, "arc_length": {"method": "table-s", "table_size": 16}})"};
  for (const auto& p : paths) {
    EXPECT_NO_THROW(parse_shot(with_path_timing(p, R"({"duration": 3, "ease": "parabolic"})"), "s.json", "/")) << p;
    EXPECT_NO_THROW(parse_shot(with_path_timing(p, R"({"speed": [[0, 1], [2, 3]]})"), "s.json", "/")) << p;
  }
  const Shot keys = parse_shot(with_path_timing(paths[0], R"({"key_times": [0, 1, 2, 4, 5]})"), "s.json", "/");
  EXPECT_EQ(keys.camera.timing.mode, animation::TimingSpec::Mode::kKeyTimes);
  EXPECT_EQ(keys.duration, 5.0);
  EXPECT_EQ(keys.frame_count(), 120);
  const Shot closed = parse_shot(with_path_timing(paths[1], R"({"key_times": [0, 1, 2, 3, 4, 6]})"), "s.json", "/");
  EXPECT_EQ(closed.duration, 6.0);
  const Shot bez = parse_shot(with_path_timing(paths[5], R"({"key_times": [0, 1, 3]})"), "s.json", "/");
  EXPECT_EQ(bez.camera.path.arc_length.method, animation::ArcLengthMethod::kTableS);
  // speed without duration lasts until the path's end.
  const Shot sp = parse_shot(with_path_timing(paths[0], R"({"speed": [[0, 2]]})"), "s.json", "/");
  EXPECT_NEAR(sp.duration, animation::CameraRig(sp.camera).path_length() / 2.0, 1e-9);
}

TEST(Shot, PathAndTimingRulesNameTheOffendingValue) {
  const char* five = R"([[0,0,0],[1,0,0],[2,1,0],[3,1,1],[4,0,1]])";
  const std::string lin = std::string(R"({"type": "linear", "points": )") + five + "}";
  const std::string dur = R"({"duration": 2})";
  auto where = [](const std::string& text) { return error_of(text).where(); };
  EXPECT_EQ(where(with_path_timing(R"({"type": "linear", "points": [[0,0,0]]})", dur)), "/camera/path/points");
  EXPECT_EQ(where(with_path_timing(R"({"type": "bezier", "points": )" + std::string(five) + "}", dur)), "/camera/path/points");
  EXPECT_EQ(where(with_path_timing(R"({"type": "bspline", "interpolate": false, "points": [[0,0,0],[1,0,0],[2,0,0]]})", dur)),
            "/camera/path/points");
  EXPECT_EQ(where(with_path_timing(R"({"type": "kochanek-bartels", "tcb": [[0,0,0]], "points": )" + std::string(five) + "}", dur)),
            "/camera/path/tcb");
  EXPECT_EQ(where(with_path_timing(R"({"type": "kochanek-bartels", "tcb": [[0,0,0],[0,0,0],[0,2,0],[0,0,0],[0,0,0]], "points": )" +
                                   std::string(five) + "}", dur)),
            "/camera/path/tcb/2/1");
  EXPECT_EQ(where(with_path_timing(lin, R"({"key_times": [0, 1, 2, 3]})")), "/camera/timing/key_times");
  EXPECT_EQ(where(with_path_timing(lin, R"({"key_times": [0, 1, 1, 3, 4]})")), "/camera/timing/key_times/2");
  // Keys closer than a microsecond made the timing divide into NaN (and a NaN curve parameter
  // indexed outside the curve's segments).
  EXPECT_EQ(where(with_path_timing(lin, R"({"key_times": [0, 5e-324, 2, 3, 4]})")), "/camera/timing/key_times/1");
  EXPECT_EQ(where(with_path_timing(lin, R"({"key_times": [0, 1, 1.0000001, 3, 4]})")), "/camera/timing/key_times/2");
  EXPECT_NO_THROW(parse_shot(with_path_timing(lin, R"({"key_times": [0, 1e-6, 2, 3, 4]})"), "s.json", "/"));
  EXPECT_EQ(where(with_path_timing(lin, R"({"key_times": [0, 1, 2, 3, 4], "duration": 4})")), "/camera/timing/duration");
  EXPECT_EQ(where(with_path_timing(R"({"type": "bspline", "interpolate": false, "points": )" + std::string(five) + "}",
                                   R"({"key_times": [0, 1, 2, 3, 4]})")),
            "/camera/timing/key_times");
  EXPECT_EQ(where(with_path_timing(lin, R"({"speed": [[0, 1], [1, -1]]})")), "/camera/timing/speed/1/1");
  EXPECT_EQ(where(with_path_timing(lin, R"({"speed": [[1, 1], [1, 2]]})")), "/camera/timing/speed/1/0");
  EXPECT_EQ(where(with_path_timing(lin, R"({"speed": [[0, 1]], "ease": "sine"})")), "/camera/timing/ease");
  EXPECT_EQ(where(with_path_timing(lin, R"({"speed": [[0, 1]], "key_times": [0, 1, 2, 3, 4]})")), "/camera/timing/speed");
  EXPECT_EQ(where(with_path_timing(lin, R"({"duration": 0})")), "/camera/timing/duration");
  EXPECT_EQ(where(with_path_timing(lin, R"({"duration": 2, "ease_in": 3})")), "/camera/timing/ease_in");
  const InputError overflow = error_of(with_path_timing(lin, "{\n\"duration\": 1e999}"));
  EXPECT_EQ(overflow.where(), "line 2, column 13") << overflow.what();
  EXPECT_NE(std::string(overflow.what()).find("number overflow"), std::string::npos);
  EXPECT_EQ(where(with_path_timing(R"({"type": "linear", "points": )" + std::string(five) + R"(, "arc_length": {"method": "exact"}})", dur)),
            "/camera/path/arc_length/method");
}

TEST(Shot, GltfScenesAndComposedFilesLoad) {
  const std::filesystem::path box = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "Box" / "Box.glb";
  const std::string one = with("{ \"builtin\": \"city\" }", "{ \"gltf\": \"" + box.string() + "\" }");
  const Shot s = parse_shot(one, "shot.json", "/");
  ASSERT_EQ(s.scene.files.size(), 1u);
  EXPECT_EQ(load_scene(s.scene).triangle_count(), 12u);
  const std::string two = with("{ \"builtin\": \"city\" }", "{ \"files\": [{\"gltf\": \"" + box.string() +
                                                                "\"}, {\"gltf\": \"" + box.string() +
                                                                "\", \"translate\": [5, 0, 0], \"rotate_deg\": [0, 45, 0], \"scale\": 2}] }");
  const renderer::SceneDesc d = load_scene(parse_shot(two, "shot.json", "/").scene);
  EXPECT_EQ(d.triangle_count(), 24u);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& p : d.meshes.back().positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  EXPECT_NEAR(hi.y - lo.y, 2.0, 1e-5);                 // scaled by 2
  EXPECT_NEAR(0.5 * (hi.x + lo.x), 5.0, 1e-5);         // moved to x = 5
  EXPECT_NEAR(hi.x - lo.x, 2.0 * std::sqrt(2.0), 1e-5);  // turned 45 degrees about y
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"gltf\": \"missing.glb\" }")).where(), "/scene/gltf");
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"gltf\": \"x.obj\" }")).where(), "/scene/gltf");
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"gltf_scene\": 1 }")).where(), "/scene/gltf_scene");
}

TEST(Shot, SkyBlockReplacesTheSkyAndCanSwitchTheSunOff) {
  const Shot c = parse_shot(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"sky\": {\"type\": \"constant\", \"color\": [1, 1, 1]} }"),
                            "s.json", "/");
  ASSERT_TRUE(c.scene.sky.has_value());
  const renderer::SceneDesc d = load_scene(c.scene);
  EXPECT_EQ(d.sky.type, renderer::Sky::Type::kConstant);
  EXPECT_EQ(d.sun.irradiance, glm::vec3(0.0f));  // constant skies default to no sun
  const Shot a = parse_shot(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"sky\": {\"zenith\": [0, 0, 1]} }"), "s.json", "/");
  const renderer::SceneDesc e = load_scene(a.scene);
  EXPECT_EQ(e.sky.zenith, glm::vec3(0, 0, 1));
  EXPECT_GT(e.sun.irradiance.x, 0.0f);
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"sky\": {\"type\": \"environment\", \"file\": \"none.exr\"} }")).where(),
            "/scene/sky/file");
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"sky\": {\"type\": \"constant\", \"color\": [1, -1, 1]} }")).where(),
            "/scene/sky/color");
}

TEST(Shot, UseCameraMakesAGltfCameraTheShotCamera) {
  const std::filesystem::path duck = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "Duck" / "Duck.glb";
  const std::string text = R"({"scene": {"gltf": ")" + duck.string() + R"(", "use_camera": "nodes[1]"},
                               "camera": {"timing": {"duration": 0.5}}})";
  Shot s = parse_shot(text, "s.json", "/");
  std::vector<GltfCamera> cams;
  load_scene(s.scene, &cams);
  ASSERT_EQ(cams.size(), 1u);
  use_scene_camera(s, cams);
  EXPECT_EQ(s.frame_count(), 12);
  const animation::CameraRig rig(s.camera);
  const animation::Pose p = rig.pose(0.25);
  EXPECT_LT(glm::length(p.position - cams[0].position), 1e-9);
  EXPECT_LT(animation::rotation_distance(p.orientation, cams[0].orientation), 1e-9);
  EXPECT_NEAR(p.fov_y_rad, cams[0].yfov_rad, 1e-12);
  Shot bad = parse_shot(text, "s.json", "/");
  bad.scene.use_camera = "nope";
  EXPECT_THROW(use_scene_camera(bad, cams), InputError);
  EXPECT_EQ(error_of(with("{ \"builtin\": \"city\" }", "{ \"builtin\": \"city\", \"use_camera\": \"x\" }")).where(), "/scene/use_camera");
}

TEST(Shot, OrthographicCamerasFromTheShotOrAGltfNode) {
  // camera.projection: orthographic with ortho_height (metres, > 0, default 10).
  const auto camera_with = [](const std::string& extra) {
    return R"({"scene": {"builtin": "city"}, "camera": {"path": {"type": "linear", "points": [[0, 1, 0], [1, 1, 0]]},
               "timing": {"duration": 1})" + extra + "}}";
  };
  EXPECT_EQ(parse_shot(camera_with(""), "s.json", "/").camera.ortho_height, 0.0);
  EXPECT_EQ(parse_shot(camera_with(R"(, "projection": "orthographic")"), "s.json", "/").camera.ortho_height, 10.0);
  const Shot o = parse_shot(camera_with(R"(, "projection": "orthographic", "ortho_height": 3.5)"), "s.json", "/");
  EXPECT_EQ(o.camera.ortho_height, 3.5);
  const animation::Pose pose = animation::CameraRig(o.camera).pose(0.5);
  EXPECT_EQ(pose.ortho_height, 3.5);
  const renderer::Camera cam = shot_camera(o, pose);
  EXPECT_TRUE(cam.is_orthographic());
  EXPECT_FLOAT_EQ(cam.pixel_size(), 3.5f / static_cast<float>(o.output.height));
  const Shot persp = parse_shot(camera_with(""), "s.json", "/");
  EXPECT_FALSE(shot_camera(persp, animation::CameraRig(persp.camera).pose(0.5)).is_orthographic());
  EXPECT_EQ(error_of(camera_with(R"(, "projection": "orthographic", "ortho_height": 0)")).where(), "/camera/ortho_height");
  EXPECT_EQ(error_of(camera_with(R"(, "ortho_height": 2)")).where(), "/camera/ortho_height");
  EXPECT_EQ(error_of(camera_with(R"(, "projection": "fisheye")")).where(), "/camera/projection");
  // A glTF orthographic camera (Cameras.gltf: ymag 1 on node 2) becomes a 2 m tall view.
  const std::filesystem::path file = std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "Cameras" / "Cameras.gltf";
  Shot s = parse_shot(R"({"scene": {"gltf": ")" + file.string() + R"(", "use_camera": "nodes[2]"},
                          "camera": {"timing": {"duration": 0.5}}})", "s.json", "/");
  std::vector<GltfCamera> cams;
  load_scene(s.scene, &cams);
  use_scene_camera(s, cams);
  EXPECT_EQ(s.camera.ortho_height, 2.0);
  Shot p = parse_shot(R"({"scene": {"gltf": ")" + file.string() + R"(", "use_camera": "nodes[1]"},
                          "camera": {"timing": {"duration": 0.5}}})", "s.json", "/");
  use_scene_camera(p, cams);
  EXPECT_EQ(p.camera.ortho_height, 0.0);
  EXPECT_NEAR(p.camera.fov_y_rad, 0.7, 1e-12);
}

TEST(Shot, ModelShotFramesAnyScale) {
  for (double size : {0.01, 1.0, 50.0}) {
    const Shot s = model_shot("m.glb", glm::dvec3(-size), glm::dvec3(size));
    const animation::CameraRig rig(s.camera);
    for (double t = 0.0; t <= s.duration; t += 0.5) {
      const animation::Pose p = rig.pose(t);
      // The bounding sphere (radius size * sqrt 3) fits the vertical field of view.
      const double distance = glm::length(p.position);
      EXPECT_GT(std::asin(size * std::sqrt(3.0) / distance), 0.0);
      EXPECT_LT(std::asin(size * std::sqrt(3.0) / distance), 0.5 * p.fov_y_rad);
      EXPECT_LT(glm::length(p.forward() + p.position / distance), 1e-9);  // looks at the centre
    }
  }
}

TEST(Shot, OutOfRangeNumbersAreRefused) {
  const std::string path_with = R"({"scene": {"builtin": "city"}, "camera": {"path": {"type": "linear", "points": [[0, 1, 0], [1e308, 1e308, 8]]},
                                     "timing": {"duration": 1}}})";
  EXPECT_EQ(error_of(path_with).where(), "/camera/path/points/1");
  const std::string frames_with = R"({"scene": {"builtin": "city"}, "camera": {"path": {"type": "linear", "points": [[0, 1, 0], [1, 1, 0]]},
                                       "timing": {"duration": 1}}, "output": {"frames": [0, 99999999]}})";
  EXPECT_EQ(error_of(frames_with).where(), "/output/frames");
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
    Shot shot;
    ASSERT_NO_THROW(shot = load_shot(entry.path())) << entry.path();
    const animation::CameraRig rig(shot.camera);
    for (int f = shot.first_frame(); f <= shot.last_frame(); ++f) {
      const animation::Pose p = rig.pose(shot.frame_time(f));
      ASSERT_TRUE(std::isfinite(p.position.x + p.position.y + p.position.z)) << entry.path() << " frame " << f;
      ASSERT_NEAR(glm::length(p.orientation), 1.0, 1e-12) << entry.path() << " frame " << f;
    }
    ++n;
  }
  EXPECT_GE(n, 6);  // one per path type and timing mode
}

}  // namespace
}  // namespace scenes

namespace scenes {
namespace {

std::string with_lens(const std::string& lens, const std::string& fov = "\"fov_y\":  50") { return with(fov, fov + ", \"lens\": " + lens); }

TEST(Shot, LensBlockGivesApertureAndFocusAtEveryTime) {
  // f/2 on a 50 mm lens (24 mm sensor): radius 12.5 mm; focus keyed from 5 m to 20 m.
  const Shot s = parse_shot(with(R"("fov_y":  50)", R"("lens": {"focal_length_mm": 50, "aperture_f_stop": 2, "focus_distance": [[0, 5], [6, 20]]})"),
                            "shot.json", "/");
  const animation::CameraRig rig(s.camera);
  const animation::Pose p0 = rig.pose(0.0), p6 = rig.pose(6.0);
  EXPECT_NEAR(p0.fov_y_rad, 2.0 * std::atan(12.0 / 50.0), 1e-12);
  EXPECT_NEAR(p0.aperture_radius, 0.0125, 1e-12);
  EXPECT_NEAR(p0.focus_distance, 5.0, 1e-12);
  EXPECT_NEAR(p6.focus_distance, 20.0, 1e-12);
  EXPECT_EQ(shot_camera(s, p0).aperture_radius(), 0.0125);
  // "target": the distance to the focus point along the view axis, every frame.
  const Shot t = parse_shot(with_lens(R"({"aperture_radius": 0.02, "focus_distance": "target"})"), "shot.json", "/");
  const animation::CameraRig trig(t.camera);
  for (double time : {0.0, 2.5, 6.0}) {
    const animation::Pose p = trig.pose(time);
    EXPECT_NEAR(p.focus_distance, glm::distance(p.position, glm::dvec3(0, 1, 0)), 1e-9) << time;
    EXPECT_EQ(p.aperture_radius, 0.02);
  }
  // Without a lens block: a pinhole.
  EXPECT_EQ(animation::CameraRig(parse_shot(kValid, "shot.json", "/").camera).pose(1.0).aperture_radius, 0.0);
}

TEST(Shot, LensRulesNameTheOffendingKey) {
  EXPECT_EQ(error_of(with_lens(R"({"aperture_radius": -1, "focus_distance": 3})")).where(), "/camera/lens/aperture_radius");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_f_stop": 0, "focus_distance": 3})")).where(), "/camera/lens/aperture_f_stop");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_f_stop": 2, "aperture_radius": 0.1})")).where(), "/camera/lens/aperture_f_stop");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_radius": 0.1, "focus_distance": 0})")).where(), "/camera/lens/focus_distance");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_radius": 0.1, "focus_distance": "near"})")).where(), "/camera/lens/focus_distance");
  EXPECT_EQ(error_of(with_lens(R"({"focal_length_mm": 35})")).where(), "/camera/lens/focal_length_mm");  // and fov_y
  EXPECT_EQ(error_of(with_lens(R"({"aperture_radius": 0.1, "focus": 3})")).where(), "/camera/lens/focus");
  // Extremes that would overflow a ray: a 1e6 m aperture, f/0.001, a 1e12 m focus distance.
  EXPECT_EQ(error_of(with_lens(R"({"aperture_radius": 1e6, "focus_distance": 3})")).where(), "/camera/lens/aperture_radius");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_f_stop": 0.001, "focus_distance": 3})")).where(), "/camera/lens/aperture_f_stop");
  EXPECT_EQ(error_of(with_lens(R"({"aperture_f_stop": 2, "focus_distance": [[0, 3], [1, 1e12]]})")).where(), "/camera/lens/focus_distance/1/1");
  const std::string tangent = with(R"({ "mode": "focus", "target": [0, 1, 0] })", R"({ "mode": "tangent" })");
  auto in_tangent = [&](const std::string& lens) {
    std::string s = tangent;
    return s.replace(s.find("\"fov_y\":  50"), 12, "\"fov_y\": 50, \"lens\": " + lens);
  };
  EXPECT_EQ(error_of(in_tangent(R"({"aperture_radius": 0.1, "focus_distance": "target"})")).where(), "/camera/lens/focus_distance");
  EXPECT_EQ(error_of(in_tangent(R"({"aperture_radius": 0.1})")).where(), "/camera/lens/focus_distance");
  EXPECT_NO_THROW(parse_shot(in_tangent(R"({"aperture_radius": 0.1, "focus_distance": 8})"), "shot.json", "/"));
  const std::string ortho = with(R"("fov_y":  50)", R"("fov_y":  50, "projection": "orthographic", "lens": {"aperture_radius": 0.1})");
  EXPECT_EQ(error_of(ortho).where(), "/camera/lens/aperture_radius");
}

// #17: sizes that multiply are bounded by name, before anything big is built.
TEST(ShotLimits, FramesPlannedBeyondTheLimitAreRefusedUnlessRaised) {
  const InputError e = error_of(with("\"duration\": 6.0", "\"duration\": 1e9"));
  EXPECT_NE(std::string(e.what()).find("plans 24000000000 frames"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("output.max_frames"), std::string::npos) << e.what();
  const InputError range = error_of(with("\"fps\": 24,", "\"fps\": 24, \"frames\": [0, 9999999],"));
  EXPECT_NE(std::string(range.what()).find("holds 10000000 frames"), std::string::npos) << range.what();
  // Raised on purpose: accepted, and the count is what was asked.
  const std::string big = with("\"fps\": 24,", "\"fps\": 24, \"max_frames\": 2000000,");
  const std::size_t at = big.find("\"duration\": 6.0");
  const Shot ok = parse_shot(std::string(big).replace(at, 15, "\"duration\": 50000.0"), "shot.json", "/shots");
  EXPECT_EQ(ok.frame_count(), 1200000);
  EXPECT_EQ(error_of(with("\"fps\": 24,", "\"fps\": 24, \"max_frames\": 0,")).where(), "/output/max_frames");
}

TEST(ShotLimits, ArcLengthTablesAndPolylinesStayWithinTheirEntryLimit) {
  std::string points = "[[0, 2, 30]";
  for (int i = 1; i < 300; ++i) points += ", [" + std::to_string(i) + ", " + std::to_string(2 + i % 3) + ", " + std::to_string(30 - i) + "]";
  points += "]";
  const std::string path = with("\"points\": [[0, 2, 30], [10, 3, 10], [0, 4, -10], [-12, 3, -25]]", "\"points\": " + points);
  auto with_arc = [&](const std::string& arc) {
    std::string s = path;
    return s.replace(s.find("\"alpha\": 0.5,"), 13, "\"alpha\": 0.5, \"arc_length\": " + arc + ",");
  };
  const InputError table = error_of(with_arc(R"({"method": "table-s", "table_size": 65536})"));
  EXPECT_EQ(table.where(), "/camera/path/arc_length/table_size");
  EXPECT_NE(table.message().find("at most 14027 for this path"), std::string::npos) << table.what();  // 2^22 / 299 segments
  EXPECT_NO_THROW(parse_shot(with_arc(R"({"method": "table-s", "table_size": 14027})"), "shot.json", "/shots"));
  const InputError poly = error_of(with_arc(R"({"method": "polyline", "tolerance": 1e-15})"));
  EXPECT_EQ(poly.where(), "/camera/path/arc_length/tolerance");
  EXPECT_NO_THROW(parse_shot(with_arc(R"({"method": "polyline", "tolerance": 1e-6})"), "shot.json", "/shots"));
}

TEST(ShotLimits, RepeatedKeysAndOverlongStringsAreLocatedErrors) {
  const InputError dup = error_of(with("\"fps\": 24,", "\"fps\": 24, \"fps\": 30,"));
  EXPECT_EQ(dup.where(), "/output/fps");
  EXPECT_NE(dup.message().find("appears twice"), std::string::npos);
  // Inside arrays too: the pointer counts the elements.
  EXPECT_EQ(error_of(with("\"spp\": 4,", "\"spp\": 4, \"aovs\": [\"depth\"], \"x\": [1, {\"a\": 1, \"a\": 2}],")).where(), "/output/x/1/a");
  // The same key in two objects is fine.
  EXPECT_NO_THROW(parse_shot(kValid, "shot.json", "/shots"));
  const std::string huge(5'000'000, 'k');
  const InputError key = error_of(with("\"fov_y\":  50", "\"fov_y\":  50, \"" + huge + "\": 1"));
  EXPECT_NE(key.message().find("a key of 5000000 bytes; the limit is 4096"), std::string::npos);
  EXPECT_LT(std::string(key.what()).size(), 1200u) << "the key is not echoed whole";
  EXPECT_NE(std::string(key.what()).find("bytes left out"), std::string::npos);
  const InputError value = error_of(with("\"dir\": \"out/city\"", "\"dir\": \"" + huge + "\""));
  EXPECT_EQ(value.where(), "/output/dir");
}

TEST(ShotLimits, HugeDirectionsAndQuaternionsNormaliseToWhatTheyMean) {
  const Shot plain = parse_shot(with("\"vector\": [0, 1, 0]", "\"vector\": [1, 1, 0]"), "shot.json", "/shots");
  const Shot huge = parse_shot(with("\"vector\": [0, 1, 0]", "\"vector\": [1e200, 1e200, 0]"), "shot.json", "/shots");
  EXPECT_EQ(huge.camera.up.vector, plain.camera.up.vector);
  const Shot tiny = parse_shot(with("\"vector\": [0, 1, 0]", "\"vector\": [1e-200, 1e-200, 0]"), "shot.json", "/shots");
  EXPECT_EQ(tiny.camera.up.vector, plain.camera.up.vector);
  EXPECT_EQ(error_of(with("\"vector\": [0, 1, 0]", "\"vector\": [0, 0, 0]")).where(), "/camera/up/vector");
  // A far target: the camera looks towards it (not along its travel, as the overflowing length made it).
  const Shot far = parse_shot(with("\"target\": [0, 1, 0]", "\"target\": [1e308, 0, 0]"), "shot.json", "/shots");
  const glm::dvec3 f = animation::CameraRig(far.camera).pose(0.0).forward();
  EXPECT_GT(f.x, 0.999999) << f.x << " " << f.y << " " << f.z;
  auto keyed = [&](const std::string& q) {
    return with("\"look\":   { \"mode\": \"focus\", \"target\": [0, 1, 0] }",
                "\"look\": {\"mode\": \"keys\", \"key_times\": [0, 6], \"quaternions\": [" + q + ", [1, 0, 0, 0]]}");
  };
  const Shot qh = parse_shot(keyed("[1e300, 1e300, 0, 0]"), "shot.json", "/shots");
  const Shot q1 = parse_shot(keyed("[1, 1, 0, 0]"), "shot.json", "/shots");
  EXPECT_LT(animation::rotation_distance(animation::CameraRig(qh.camera).pose(0.0).orientation,
                                         animation::CameraRig(q1.camera).pose(0.0).orientation), 1e-12);
}

TEST(ShotLimits, SceneFilePlacementBeyondFloatRangeIsRefused) {
  auto placed = [&](const std::string& entry) {
    return with("\"scene\":  { \"builtin\": \"city\" }", "\"scene\": {\"files\": [" + entry + "]}");
  };
  EXPECT_EQ(error_of(placed(R"({"builtin": "city", "scale": 1e300})")).where(), "/scene/files/0/scale");
  EXPECT_EQ(error_of(placed(R"({"builtin": "city", "scale": 1e-300})")).where(), "/scene/files/0/scale");
  EXPECT_EQ(error_of(placed(R"({"builtin": "city", "translate": [0, 1e300, 0]})")).where(), "/scene/files/0/translate");
  EXPECT_NO_THROW(parse_shot(placed(R"({"builtin": "city", "scale": 0.001, "translate": [1e6, 0, 0]})"), "shot.json", "/shots"));
}

}  // namespace
}  // namespace scenes

namespace scenes {
namespace {

TEST(ShotCompose, SubjectsScreenKeysFovRangeAndTheImageAspectAreRead) {
  const Shot s = parse_shot(R"({"scene": {"builtin": "city"},
    "camera": {"path": {"type": "linear", "points": [[0, 5, 40], [0, 5, 0]]}, "timing": {"duration": 2},
               "look": {"mode": "compose", "fov_range": [20, 90],
                        "subjects": [{"point": [0, 8.5, 0], "screen": [-0.333, 0.333]},
                                     {"path": {"type": "linear", "points": [[5, 0, 0], [6, 0, 0]]}, "screen": [[0, 0.3, 0.1], [2, 0.2, 0]]}]}},
    "output": {"resolution": [400, 300]}})",
                            "shot.json", "/");
  const animation::LookSpec& l = s.camera.look;
  ASSERT_EQ(l.mode, animation::LookSpec::Mode::kCompose);
  ASSERT_EQ(l.subjects.size(), 2u);
  EXPECT_EQ(l.subjects[0].point, glm::dvec3(0, 8.5, 0));
  EXPECT_EQ(l.subjects[0].screen_keys, (std::vector<glm::dvec3>{{0, -0.333, 0.333}}));
  ASSERT_TRUE(l.subjects[1].path.has_value());
  EXPECT_EQ(l.subjects[1].screen_keys.size(), 2u);
  EXPECT_NEAR(l.fov_range.y, 90 * std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.aspect, 400.0 / 300.0);
}

TEST(ShotToric, SubjectsKeysInDegreesAlphaFromTheScreenAndTheKeysTiming) {
  const Shot s = parse_shot(R"({"scene": {"builtin": "tower"},
    "camera": {"path": {"type": "toric", "alpha": "screen",
                        "subjects": [{"point": [0, 20, 0]}, {"path": {"type": "linear", "points": [[8, 1, 6], [4, 1, 8]]}}],
                        "keys": [[0.5, 60, -10], [6, 120, 45]]},
               "look": {"mode": "compose", "subjects": [{"screen": [-0.4, 0.3]}, {"screen": [0.3, -0.3]}]}, "fov_y": 45}})",
                            "shot.json", "/");
  ASSERT_TRUE(s.camera.toric.has_value());
  const animation::ToricSpec& t = *s.camera.toric;
  EXPECT_TRUE(t.alpha_from_screen);
  EXPECT_EQ(t.points[0], glm::dvec3(0, 20, 0));
  ASSERT_TRUE(t.paths[1].has_value());
  ASSERT_EQ(t.keys.size(), 2u);
  EXPECT_EQ(t.keys[1].x, 6.0);
  EXPECT_NEAR(t.keys[1].z, 120 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(t.keys[1].w, 45 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(s.duration, 6.0) << "the last key time";
  // The compose subjects without a point or path are the toric path's.
  const animation::LookSpec& l = s.camera.look;
  ASSERT_EQ(l.subjects.size(), 2u);
  EXPECT_EQ(l.subjects[0].point, glm::dvec3(0, 20, 0));
  ASSERT_TRUE(l.subjects[1].path.has_value());
  EXPECT_EQ(l.subjects[1].path->points, t.paths[1]->points);
  const animation::CameraRig rig(s.camera);
  for (int f = 0; f < s.frame_count(); f += 7) {
    const animation::Pose p = rig.pose(f / s.output.fps);
    EXPECT_LT(p.composition_error, 1e-9) << f;
    EXPECT_NEAR(p.fov_y_rad, 45 * std::numbers::pi / 180, 1e-9) << f;
  }
}

}  // namespace
}  // namespace scenes
