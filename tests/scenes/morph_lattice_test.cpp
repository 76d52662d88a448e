#include "scenes/morph_lattice.h"

#include "scenes/error.h"

#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include <filesystem>

#include <string>

namespace scenes {
namespace {

// The JSON pointer of the error `text` gives, or "(no error)".
std::string error_at(const std::string& text) {
  try {
    parse_morph_lattices(text, "lattice.json", 64, 36);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "lattice.json");
    return e.where();
  }
  return "(no error)";
}

TEST(MorphLattice, DefaultsToCubicIdentityLatticesOverTheImage) {
  const MorphLattices l = parse_morph_lattices("{}", "l.json", 64, 36);
  EXPECT_EQ(l.start.degree_s(), 3);
  EXPECT_EQ(l.start.degree_t(), 3);
  EXPECT_EQ(l.start.points(), l.end.points());
  EXPECT_EQ(l.start.points().front(), glm::dvec2(0, 0));
  EXPECT_EQ(l.start.points().back(), glm::dvec2(64, 36));
}

TEST(MorphLattice, OffsetsMoveControlPointsFromTheIdentityAndPointsReplaceThem) {
  const MorphLattices l = parse_morph_lattices(R"({"degree": [2, 1],
      "start": {"offsets": [{"index": [1, 0], "delta": [5, -2]}, {"index": [2, 1], "delta": [0.5, 0.25]}]},
      "end": {"points": [[0, 0], [30, 0], [64, 0], [0, 36], [40, 30], [64, 36]]}})",
                                                "l.json", 64, 36);
  ASSERT_EQ(l.start.degree_s(), 2);
  ASSERT_EQ(l.start.degree_t(), 1);
  EXPECT_EQ(l.start.points()[l.start.index(1, 0)], glm::dvec2(37, -2));
  EXPECT_EQ(l.start.points()[l.start.index(2, 1)], glm::dvec2(64.5, 36.25));
  EXPECT_EQ(l.start.points()[l.start.index(0, 1)], glm::dvec2(0, 36));
  EXPECT_EQ(l.end.points()[l.end.index(1, 1)], glm::dvec2(40, 30));
}

TEST(MorphLattice, EveryErrorNamesItsJsonPointer) {
  EXPECT_EQ(error_at("{"), "");
  EXPECT_EQ(error_at("[]"), "/");
  EXPECT_EQ(error_at(R"({"degre": [3, 3]})"), "/degre");
  EXPECT_EQ(error_at(R"({"degree": [3]})"), "/degree");
  EXPECT_EQ(error_at(R"({"degree": [3, 0]})"), "/degree/1");
  EXPECT_EQ(error_at(R"({"degree": [17, 2]})"), "/degree/0");
  EXPECT_EQ(error_at(R"({"degree": [2.5, 2]})"), "/degree/0");
  EXPECT_EQ(error_at(R"({"start": 3})"), "/start");
  EXPECT_EQ(error_at(R"({"start": {"offset": []}})"), "/start/offset");
  EXPECT_EQ(error_at(R"({"start": {"offsets": {}}})"), "/start/offsets");
  EXPECT_EQ(error_at(R"({"end": {"offsets": [{"index": [1, 1], "delta": [1, 1]}, {"index": [4, 1], "delta": [0, 0]}]}})"),
            "/end/offsets/1/index/0");
  EXPECT_EQ(error_at(R"({"end": {"offsets": [{"index": [1, 1], "delta": [1, 1]}, {"index": [1, 1], "delta": [0, 0]}]}})"),
            "/end/offsets/1/index");
  EXPECT_EQ(error_at(R"({"end": {"offsets": [{"index": [1, 1], "delta": [1, "x"]}]}})"), "/end/offsets/0/delta/1");
  EXPECT_EQ(error_at(R"({"end": {"offsets": [{"index": [1, 1]}]}})"), "/end/offsets/0/delta");
  EXPECT_EQ(error_at(R"({"end": {"offsets": [{"index": [1, 1], "delta": [1, 1], "weight": 2}]}})"), "/end/offsets/0/weight");
  EXPECT_EQ(error_at(R"({"degree": [1, 1], "end": {"points": [[0, 0], [1, 0], [0, 1]]}})"), "/end/points");
  EXPECT_EQ(error_at(R"({"degree": [1, 1], "end": {"points": [[0, 0], [1, 0], [0, 1], [1]]}})"), "/end/points/3");
  EXPECT_EQ(error_at(R"({"end": {"points": [], "offsets": []}})"), "/end/points");
  EXPECT_EQ(error_at(R"({"degree": [1, 1], "end": {"points": [[0, 0], [1, 0], [0, 1], [1, 1]]}})"), "(no error)");
}

TEST(MorphLattice, ShippedExampleParsesAndDoesNotFold) {
  const MorphLattices l = load_morph_lattices(std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / "scenes" / "examples" / "morph" / "boxes_lattice.json",
                                              192, 108);
  for (const animation::Ffd2d* f : {&l.start, &l.end}) {
    for (double s = 0.0; s <= 1.0; s += 0.05) {
      for (double t = 0.0; t <= 1.0; t += 0.05) EXPECT_GT(glm::determinant(f->jacobian({s, t})), 0.0) << s << " " << t;
    }
  }
}

TEST(MorphLattice, MissingFileIsAnInputError) {
  EXPECT_THROW(load_morph_lattices("/nonexistent/lattice.json", 4, 4), InputError);
}

}  // namespace
}  // namespace scenes
