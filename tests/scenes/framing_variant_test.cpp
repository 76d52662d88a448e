#include "scenes/framing_variant.h"

#include "scenes/error.h"

#include <gtest/gtest.h>

#include <string>

namespace scenes {
namespace {

using Look = animation::LookSpec::Mode;
using Up = animation::UpSpec::Mode;

Shot shot_with(const std::string& look, const std::string& up) {
  return parse_shot(R"({
  "scene": {"builtin": "city"},
  "camera": {
    "path": {"type": "catmull-rom", "points": [[0, 2, 30], [10, 3, 10], [0, 4, -10]]},
    "timing": {"duration": 4},
    "look": )" + look + R"(,
    "up": )" + up + R"(
  }
})",
                    "test.json", ".");
}

std::string error_of(const std::string& list, const Shot& shot) {
  try {
    parse_framing_list(list, shot);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--framing");
    return e.what();
  }
  ADD_FAILURE() << "no error for " << list;
  return "";
}

TEST(FramingVariant, ParsesViewParamAndUp) {
  const Shot shot = shot_with(R"({"mode": "focus", "target": [1, 2, 3]})", R"({"mode": "world", "vector": [0, 0, 1]})");
  const auto v = parse_framing_list("focus,secant:2.5,tangent+rmf,tangent+frenet,secant:1+world,shot", shot);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].name, "focus");
  EXPECT_EQ(v[0].look.mode, Look::kFocus);
  EXPECT_EQ(v[0].look.target, glm::dvec3(1, 2, 3));  // the shot's focus target
  EXPECT_FALSE(v[0].needs_scene_centre);
  EXPECT_EQ(v[0].up.mode, Up::kWorld);                // no +UP: the shot's up
  EXPECT_EQ(v[0].up.vector, glm::dvec3(0, 0, 1));
  EXPECT_EQ(v[1].look.mode, Look::kSecant);
  EXPECT_DOUBLE_EQ(v[1].look.ahead, 2.5);
  EXPECT_EQ(v[2].look.mode, Look::kTangent);
  EXPECT_EQ(v[2].up.mode, Up::kRmf);
  EXPECT_EQ(v[2].up.vector, glm::dvec3(0, 0, 1));    // rmf starts from the shot's up vector
  EXPECT_EQ(v[3].up.mode, Up::kFrenet);
  EXPECT_DOUBLE_EQ(v[4].look.ahead, 1.0);
  EXPECT_EQ(v[4].up.mode, Up::kWorld);
  EXPECT_EQ(v[5].look.mode, Look::kFocus);            // the shot's own framing
  animation::RigSpec rig = shot.camera;
  v[2].apply(rig);
  EXPECT_EQ(rig.look.mode, Look::kTangent);
  EXPECT_EQ(rig.up.mode, Up::kRmf);
  EXPECT_EQ(rig.path.points, shot.camera.path.points);  // path and timing are shared
}

TEST(FramingVariant, DefaultsComeFromTheShot) {
  const Shot tangent = shot_with(R"({"mode": "tangent"})", R"({"mode": "world"})");
  const auto v = parse_framing_list("focus,secant", tangent);
  EXPECT_TRUE(v[0].needs_scene_centre);  // no focus target in the shot
  const double length = animation::CameraRig(tangent.camera).path_length();
  EXPECT_NEAR(v[1].look.ahead, 0.05 * length, 1e-12);
  const Shot secant = shot_with(R"({"mode": "secant", "ahead": 7})", R"({"mode": "world"})");
  EXPECT_DOUBLE_EQ(parse_framing_variant("secant", secant).look.ahead, 7.0);
}

TEST(FramingVariant, UpCurveNeedsTheShotsCurve) {
  const Shot with_curve = shot_with(R"({"mode": "tangent"})",
                                    R"({"mode": "curve", "path": {"type": "linear", "points": [[0, 50, 30], [0, 50, -10]]}})");
  const FramingVariant v = parse_framing_variant("secant:3+curve", with_curve);
  EXPECT_EQ(v.up.mode, Up::kCurve);
  ASSERT_TRUE(v.up.path.has_value());
  EXPECT_EQ(parse_framing_variant("tangent+up-curve", with_curve).up.mode, Up::kCurve);
  const Shot plain = shot_with(R"({"mode": "tangent"})", R"({"mode": "world"})");
  EXPECT_NE(error_of("tangent+curve", plain).find("needs the shot's up curve"), std::string::npos);
}

TEST(FramingVariant, BadVariantsGetOneClearMessage) {
  const Shot shot = shot_with(R"({"mode": "tangent"})", R"({"mode": "world"})");
  EXPECT_EQ(error_of("secant:x", shot),
            "--framing: secant:x: expected secant:METRES with METRES > 0 (metres of arc length to look ahead), got \"x\"");
  EXPECT_NE(error_of("secant:-1", shot).find("METRES > 0"), std::string::npos);
  EXPECT_NE(error_of("secant:", shot).find("METRES > 0"), std::string::npos);
  EXPECT_NE(error_of("secant:1e999", shot).find("METRES > 0"), std::string::npos);
  EXPECT_NE(error_of("focus:3", shot).find("takes no parameter"), std::string::npos);
  EXPECT_NE(error_of("orbit", shot).find("unknown view 'orbit'"), std::string::npos);
  EXPECT_NE(error_of("tangent+sideways", shot).find("unknown up 'sideways'"), std::string::npos);
  EXPECT_NE(error_of("tangent+", shot).find("unknown up ''"), std::string::npos);
  EXPECT_NE(error_of("frenet", shot).find("e.g. tangent+frenet"), std::string::npos);
  EXPECT_NE(error_of("focus,,tangent", shot).find("empty entry"), std::string::npos);
  EXPECT_NE(error_of("focus,focus", shot).find("listed twice"), std::string::npos);
  EXPECT_NE(error_of("", shot).find("empty entry"), std::string::npos);
  const Shot keys = shot_with(R"({"mode": "keys", "key_times": [0], "quaternions": [[1, 0, 0, 0]]})", R"({"mode": "world"})");
  EXPECT_NE(error_of("shot+rmf", keys).find("ignore the up"), std::string::npos);
  EXPECT_EQ(parse_framing_variant("shot", keys).look.mode, Look::kKeys);
}

TEST(FramingVariant, ComposeAndFocusUseTheShotsSubjects) {
  const Shot two = shot_with(R"({"mode": "compose", "fov_range": [10, 80],
                                 "subjects": [{"point": [1, 2, 3], "screen": [-0.4, 0]}, {"point": [5, 2, 3], "screen": [0.4, 0]}]})",
                             R"({"mode": "world"})");
  const auto v = parse_framing_list("compose,compose:0.5/-0.25,focus", two);
  EXPECT_EQ(v[0].look.subjects.size(), 2u) << "compose: the shot's own composition";
  ASSERT_EQ(v[1].look.subjects.size(), 1u) << "compose:X/Y: the first subject alone at X/Y";
  EXPECT_EQ(v[1].look.subjects[0].point, glm::dvec3(1, 2, 3));
  EXPECT_EQ(v[1].look.subjects[0].screen_keys, (std::vector<glm::dvec3>{{0, 0.5, -0.25}}));
  EXPECT_EQ(v[1].look.fov_range, two.camera.look.fov_range);
  EXPECT_EQ(v[2].look.mode, Look::kFocus);
  EXPECT_EQ(v[2].look.target, glm::dvec3(1, 2, 3)) << "focus: the first subject, centred";
  EXPECT_FALSE(v[2].needs_scene_centre);
  const Shot focus = shot_with(R"({"mode": "focus", "target": [7, 8, 9]})", R"({"mode": "world"})");
  const FramingVariant c = parse_framing_variant("compose", focus);
  ASSERT_EQ(c.look.subjects.size(), 1u);
  EXPECT_EQ(c.look.subjects[0].point, glm::dvec3(7, 8, 9));
  EXPECT_EQ(c.look.subjects[0].screen_keys, (std::vector<glm::dvec3>{{0, -1.0 / 3.0, 1.0 / 3.0}}));
}

TEST(FramingVariant, ToricPathsRefuseWhatNeedsACurve) {
  const Shot toric = parse_shot(R"({"scene": {"builtin": "tower"},
    "camera": {"path": {"type": "toric", "subjects": [{"point": [0, 20, 0]}, {"point": [8, 1, 6]}], "keys": [[0, 40, 60, 0], [4, 40, 120, 90]]},
               "look": {"mode": "focus", "target": [0, 10, 0]}}})",
                                "test.json", ".");
  EXPECT_NE(error_of("secant", toric).find("this shot's path is toric"), std::string::npos);
  EXPECT_NE(error_of("tangent+rmf", toric).find("this shot's path is toric"), std::string::npos);
  EXPECT_NE(error_of("focus+frenet", toric).find("this shot's path is toric"), std::string::npos);
  EXPECT_EQ(parse_framing_list("focus,tangent+world,compose", toric).size(), 3u);
}

TEST(FramingVariant, FileStemsAreSafe) {
  EXPECT_EQ(variant_file_stem("tangent+rmf"), "tangent_rmf");
  EXPECT_EQ(variant_file_stem("secant:2.5+world"), "secant_2.5_world");
  EXPECT_EQ(variant_file_stem("up-curve"), "up-curve");
}

TEST(FramingVariant, SceneCentreIsTheCentreOfTheBounds) {
  renderer::SceneDesc d;
  renderer::Mesh m;
  m.positions = {{-2, 0, 0}, {4, 1, 0}, {0, 3, 8}};
  d.meshes.push_back(m);
  EXPECT_EQ(scene_centre(d), glm::dvec3(1.0, 1.5, 4.0));
  // An instance of a prototype counts where it is placed; the prototype itself does not.
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.prototype = true;
  d.meshes.push_back(m);
  d.instances.push_back({.mesh = 1, .transform = glm::mat4(1.0f)});
  d.instances.back().transform[3] = glm::vec4(100.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_EQ(scene_centre(d), glm::dvec3(49.5, 1.5, 4.0));
  EXPECT_EQ(scene_centre(renderer::SceneDesc{}), glm::dvec3(0.0));
}

}  // namespace
}  // namespace scenes
