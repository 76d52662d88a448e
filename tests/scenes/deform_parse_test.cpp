#include "scenes/shot.h"

#include "scenes/error.h"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace scenes {
namespace {

constexpr double kPi = std::numbers::pi;

std::string shot_with_deform(const std::string& deform) {
  return R"({
  "scene":  { "builtin": "city" },
  "camera": { "path": { "points": [[0, 2, 30], [10, 3, 10]] }, "timing": { "duration": 2.0 } },
  "deform": )" + deform + "\n}";
}

std::vector<DeformEntry> parse(const std::string& deform) {
  return parse_shot(shot_with_deform(deform), "shot.json", "/shots").deform;
}

InputError error_of(const std::string& deform) {
  try {
    parse(deform);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for " << deform;
  return InputError("", "", "");
}

TEST(DeformParse, NoBlockMeansNoDeformers) {
  const Shot s = parse_shot(R"({"scene": {"builtin": "city"}, "camera": {"path": {"points": [[0, 0, 0], [1, 0, 0]]},
                               "timing": {"duration": 1}}})", "s.json", "/");
  EXPECT_TRUE(s.deform.empty());
}

TEST(DeformParse, DocumentedEntriesParseInOrder) {
  const auto d = parse(R"([
    {"type": "twist", "target": "tower", "axis": "y", "angle_deg": 90},
    {"type": "taper", "target": "*", "axis": "x", "profile": "quadratic"},
    {"type": "taper", "target": "*", "profile": "linear", "end_scale": 0.5,
     "box": [[-1, 0, -1], [1, 10, 1]]},
    {"type": "bend", "target": "tower", "axis": "y", "toward": "z", "angle_deg": -45},
    {"type": "ffd", "target": "blob", "degree": [2, 3, 1],
     "offsets": [{"index": [1, 3, 0], "delta": [0, 1.5, 0]}]},
    {"type": "blend", "target": "face", "shapes": [0, 2], "weights": [[0, [0, 0]], [1, [1, 0]], [2, [0.5, 0.5]]]}
  ])");
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d[0].target, "tower");
  EXPECT_EQ(d[0].where, "/deform/0");
  EXPECT_EQ(d[0].spec.type, animation::DeformType::kTwist);
  EXPECT_EQ(d[0].spec.axis, animation::Axis::kY);
  EXPECT_DOUBLE_EQ(d[0].spec.angle.value(0.0), kPi / 2);
  EXPECT_FALSE(d[0].spec.box.has_value());
  EXPECT_EQ(d[1].spec.type, animation::DeformType::kTaper);
  EXPECT_EQ(d[1].spec.axis, animation::Axis::kX);
  EXPECT_EQ(d[1].spec.profile, animation::TaperProfile::kQuadratic);
  EXPECT_DOUBLE_EQ(d[1].spec.amount.value(0.0), 1.0);
  EXPECT_EQ(d[2].spec.profile, animation::TaperProfile::kLinear);
  EXPECT_DOUBLE_EQ(d[2].spec.end_scale.value(0.0), 0.5);
  ASSERT_TRUE(d[2].spec.box.has_value());
  EXPECT_EQ(d[2].spec.box->min, glm::dvec3(-1, 0, -1));
  EXPECT_EQ(d[2].spec.box->max, glm::dvec3(1, 10, 1));
  EXPECT_EQ(d[3].spec.type, animation::DeformType::kBend);
  EXPECT_EQ(d[3].spec.toward, animation::Axis::kZ);
  EXPECT_DOUBLE_EQ(d[3].spec.angle.value(0.0), -kPi / 4);
  EXPECT_DOUBLE_EQ(d[3].spec.angle_min.value(0.0), 0.0);
  EXPECT_EQ(d[4].spec.type, animation::DeformType::kFfd);
  EXPECT_EQ(d[4].spec.degree, (std::array<int, 3>{2, 3, 1}));
  ASSERT_EQ(d[4].spec.offsets.size(), 1u);
  EXPECT_EQ(d[4].spec.offsets[0].index, (std::array<int, 3>{1, 3, 0}));
  EXPECT_DOUBLE_EQ(d[4].spec.offsets[0].delta[1].value(0.0), 1.5);
  EXPECT_TRUE(d[5].is_blend);
  EXPECT_EQ(d[5].shapes, (std::vector<int>{0, 2}));
  EXPECT_EQ(d[5].weights.count(), 2u);
  EXPECT_EQ(d[5].weights.value(1.0), (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(d[5].weights.value(5.0), (std::vector<double>{0.5, 0.5}));
  // Defaults: twist axis y; ffd degree 3 x 3 x 3; bend toward x (y for an x axis).
  const auto e = parse(R"([{"type": "twist", "target": "*", "angle_deg": 10}, {"type": "ffd", "target": "*"},
                           {"type": "bend", "target": "*", "axis": "x", "angle_deg": 10}])");
  EXPECT_EQ(e[0].spec.axis, animation::Axis::kY);
  EXPECT_EQ(e[1].spec.degree, (std::array<int, 3>{3, 3, 3}));
  EXPECT_EQ(e[2].spec.toward, animation::Axis::kY);
}

TEST(DeformParse, AnyNumberMayBeKeys) {
  const auto d = parse(R"([
    {"type": "twist", "target": "*", "angle_deg": [[0, 0], [2, 180]]},
    {"type": "ffd", "target": "*", "degree": [1, 1, 1], "offsets": [
      {"index": [1, 1, 1], "delta": [[[0, 0], [1, 2]], 0, [[0, 1]]]},
      {"index": [0, 0, 0], "delta": [[0, [0, 0, 0]], [2, [2, 4, 6]]]}]},
    {"type": "blend", "target": "m", "shapes": [1], "weights": [0.25]},
    {"type": "bend", "target": "*", "angle_range_deg": [[[0, -10], [1, -20]], 30], "neutral": [[0, 0], [1, 0.5]]}
  ])");
  EXPECT_TRUE(d[0].spec.animated());
  EXPECT_NEAR(d[0].spec.angle.value(1.0), kPi / 2, 1e-15);
  EXPECT_NEAR(d[0].spec.angle.value(9.0), kPi, 1e-15);  // clamped after the last key
  const auto& o = d[1].spec.offsets;
  EXPECT_DOUBLE_EQ(o[0].delta[0].value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(o[0].delta[1].value(0.5), 0.0);
  EXPECT_DOUBLE_EQ(o[0].delta[2].value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(o[1].delta[2].value(1.0), 3.0);
  EXPECT_DOUBLE_EQ(o[1].delta[1].value(3.0), 4.0);
  EXPECT_FALSE(d[2].weights.animated());
  EXPECT_EQ(d[2].weights.value(3.0), std::vector<double>{0.25});
  EXPECT_NEAR(d[3].spec.angle_min.value(1.0), -kPi / 9, 1e-15);
  EXPECT_NEAR(d[3].spec.angle.value(1.0), kPi / 6, 1e-15);
  EXPECT_DOUBLE_EQ(d[3].spec.neutral.value(1.0), 0.5);
}

TEST(DeformParse, ExtensionsParse) {
  const auto d = parse(R"([
    {"type": "taper", "target": "*", "profile": "keyed", "points": [[-1, 1], [0, 0.5], [1, 1]], "box": "per-node"},
    {"type": "taper", "target": "*", "amount": [[0, 0], [1, 1]], "box": [[0, 0, 0], [1, 0, 1]]}
  ])");
  EXPECT_EQ(d[0].spec.profile, animation::TaperProfile::kKeyed);
  EXPECT_EQ(d[0].spec.profile_points.size(), 3u);
  EXPECT_TRUE(d[0].spec.per_node_box);
  EXPECT_FALSE(d[0].spec.box.has_value());
  EXPECT_TRUE(d[1].spec.animated());
  EXPECT_TRUE(animation::is_flat(*d[1].spec.box, 1));  // a flat box is allowed
}

TEST(DeformParse, ParsedSpecsDriveTheDeformers) {
  const auto d = parse(R"([{"type": "twist", "target": "*", "axis": "y", "angle_deg": 90, "box": [[-1, -1, -1], [1, 1, 1]]}])");
  const animation::Deformation def(d[0].spec, *d[0].spec.box, 0.0);
  const glm::dvec3 p = def.apply({1, 1, 0});
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.z, -1.0, 1e-12);
}

TEST(DeformParse, EveryRuleNamesItsJsonPointer) {
  struct Case {
    const char* deform;
    const char* where;
    const char* says;
  };
  const Case cases[] = {
      {R"({"type": "twist"})", "/deform", "array"},
      {R"([3])", "/deform/0", "object"},
      {R"([{"target": "*", "angle_deg": 3}])", "/deform/0/type", "missing"},
      {R"([{"type": "wobble", "target": "*"}])", "/deform/0/type", "expected one of"},
      {R"([{"type": "twist", "angle_deg": 3}])", "/deform/0/target", "missing"},
      {R"([{"type": "twist", "target": "", "angle_deg": 3}])", "/deform/0/target", "node or mesh"},
      {R"([{"type": "twist", "target": "*"}])", "/deform/0/angle_deg", "missing"},
      {R"([{"type": "twist", "target": "*", "angel_deg": 3}])", "/deform/0/angel_deg", "did you mean"},
      {R"([{"type": "twist", "target": "*", "angle_deg": "90"}])", "/deform/0/angle_deg", "degrees"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 9, "axis": "w"}])", "/deform/0/axis", "expected one of"},
      {R"([{"type": "twist", "target": "*", "angle_deg": [[0, 1], [0, 2]]}])", "/deform/0/angle_deg/1/0", "increase"},
      {R"([{"type": "twist", "target": "*", "angle_deg": [[-1, 1]]}])", "/deform/0/angle_deg/0/0", ">= 0"},
      {R"([{"type": "twist", "target": "*", "angle_deg": [[0, "a"]]}])", "/deform/0/angle_deg/0/1", "degrees"},
      {R"([{"type": "twist", "target": "*", "angle_deg": [[0]]}])", "/deform/0/angle_deg/0", "key"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 1, "box": [[0, 0, 0], [1, -1, 1]]}])", "/deform/0/box/1/1", "max >= min"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 1, "box": [[0, 0, 0]]}])", "/deform/0/box", "xmin"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 1, "box": [[0, 0, [[0, 1]]], [1, 1, 1]]}])", "/deform/0/box/0/2", "cannot be keyed"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 1, "box": "mine"}])", "/deform/0/box", "per-node"},
      {R"([{"type": "taper", "target": "*", "end_scale": 2}])", "/deform/0/end_scale", "linear"},
      {R"([{"type": "taper", "target": "*", "profile": "linear"}])", "/deform/0/end_scale", "missing"},
      {R"([{"type": "taper", "target": "*", "profile": "linear", "end_scale": 2, "amount": 1}])", "/deform/0/amount", "quadratic"},
      {R"([{"type": "taper", "target": "*", "profile": "keyed", "points": [[0, 1]]}])", "/deform/0/points", "at least 2"},
      {R"([{"type": "taper", "target": "*", "profile": "keyed", "points": [[0, 1], [0, 2]]}])", "/deform/0/points/1/0", "increase"},
      {R"([{"type": "bend", "target": "*", "axis": "y", "toward": "y", "angle_deg": 9}])", "/deform/0/toward", "other than"},
      {R"([{"type": "bend", "target": "*"}])", "/deform/0/angle_deg", "exactly one"},
      {R"([{"type": "bend", "target": "*", "angle_deg": 1, "angle_range_deg": [0, 1]}])", "/deform/0/angle_deg", "exactly one"},
      {R"([{"type": "bend", "target": "*", "angle_range_deg": [0]}])", "/deform/0/angle_range_deg", "phi_min"},
      {R"([{"type": "bend", "target": "*", "angle_range_deg": [0, true]}])", "/deform/0/angle_range_deg/1", "degrees"},
      {R"([{"type": "ffd", "target": "*", "degree": [3, 0, 3]}])", "/deform/0/degree/1", "[1, 16]"},
      {R"([{"type": "ffd", "target": "*", "degree": [3, 3]}])", "/deform/0/degree", "[l, m, n]"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [4, 0, 0], "delta": [0, 0, 0]}]}])", "/deform/0/offsets/0/index/0", "[0, 3]"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [1, 0, 0], "delta": [0, 0]}]}])", "/deform/0/offsets/0/delta", "dx, dy, dz"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [1, 0, 0], "delta": [0, 0, 0]}, {"index": [1, 0, 0], "delta": [1, 0, 0]}]}])",
       "/deform/0/offsets/1/index", "already moved"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [1, 0, 0], "delta": [[0, [1, 2]]]}]}])", "/deform/0/offsets/0/delta/0/1", "dx, dy, dz"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [1, 0, 0], "delta": [0, 0, [[1, 0], [0.5, 1]]]}]}])",
       "/deform/0/offsets/0/delta/2/1/0", "increase"},
      {R"([{"type": "ffd", "target": "*", "offsets": [{"index": [1, 0, 0], "delta": [0, 0, 0], "weight": 1}]}])", "/deform/0/offsets/0/weight", "unknown key"},
      {R"([{"type": "blend", "target": "*", "shapes": [0], "weights": [1]}])", "/deform/0/target", "one node"},
      {R"([{"type": "blend", "target": "m", "shapes": [], "weights": [1]}])", "/deform/0/shapes", "non-empty"},
      {R"([{"type": "blend", "target": "m", "shapes": [0, -1], "weights": [1, 1]}])", "/deform/0/shapes/1", "index"},
      {R"([{"type": "blend", "target": "m", "shapes": [1, 1], "weights": [1, 1]}])", "/deform/0/shapes/1", "twice"},
      {R"([{"type": "blend", "target": "m", "shapes": [0, 1], "weights": [1]}])", "/deform/0/weights", "2 weights"},
      {R"([{"type": "blend", "target": "m", "shapes": [0], "weights": [[0, [1]], [1, [1, 2]]]}])", "/deform/0/weights/1/1", "1 weights"},
      {R"([{"type": "blend", "target": "m", "shapes": [0], "weights": [[1, [1]], [1, [0]]]}])", "/deform/0/weights/1/0", "increase"},
      {R"([{"type": "blend", "target": "m", "shapes": [0], "weights": [1], "box": [[0, 0, 0], [1, 1, 1]]}])", "/deform/0/box", "no box"},
      {R"([{"type": "twist", "target": "*", "angle_deg": 1}, {"type": "twist", "target": "*", "angle_deg": 1, "toward": "x"}])",
       "/deform/1/toward", "unknown key"},
  };
  for (const Case& c : cases) {
    const InputError e = error_of(c.deform);
    EXPECT_EQ(e.where(), c.where) << c.deform << "\n  -> " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << c.deform << "\n  -> " << e.what();
    EXPECT_EQ(e.file(), "shot.json");
  }
}

}  // namespace
}  // namespace scenes
