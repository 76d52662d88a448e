// Unit tests of scenes/json_reader.h: located, typed access to JSON objects and the strict
// parser callback.
#include "scenes/json_reader.h"

#include "scenes/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace scenes {
namespace {

using nlohmann::json;

// The InputError `f` throws (fails the test when it throws nothing).
// Parses `text` with the strict callback; the document's size (so the result is used).
std::size_t parse_strict(const std::string& text) { return json::parse(text, strict_json_callback("s.json")).size(); }

template <class F>
InputError error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "");
}

TEST(JsonPointer, EscapesTildeAndSlashAndCountsArrays) {
  EXPECT_EQ(json_pointer("/camera", "path"), "/camera/path");
  EXPECT_EQ(json_pointer("", "a/b~c"), "/a~1b~0c");
  EXPECT_EQ(json_pointer("/deform", 3), "/deform/3");
}

TEST(JsonObject, ReadsTypedValuesWithDefaults) {
  const json v = json::parse(R"({"n": 2.5, "i": 7, "b": true, "s": "x", "v": [1, 2, 3], "p": [4, 9], "o": {}})");
  const JsonObject o(v, "/out", "shot.json");
  EXPECT_EQ(o.number("n"), 2.5);
  EXPECT_EQ(o.number("missing", 1.5), 1.5);
  EXPECT_EQ(o.integer("i", 0), 7);
  EXPECT_TRUE(o.boolean("b", false));
  EXPECT_EQ(o.string("s"), "x");
  EXPECT_EQ(o.choice("s", {"x", "y"}, "y"), "x");
  EXPECT_EQ(o.vec3("v"), glm::dvec3(1, 2, 3));
  EXPECT_EQ(o.int_pair("p"), std::make_optional(std::make_pair(4, 9)));
  EXPECT_TRUE(o.optional_object("o"));
  EXPECT_FALSE(o.optional_object("none"));
  o.finish();  // every key read: no error
}

TEST(JsonObject, ErrorsNameTheFileThePointerAndWhatWasExpected) {
  const json v = json::parse(R"({"n": "2", "s": "z", "i": 2.5, "v": [1, 2], "extra": 1, "nested": {"deep": []}})");
  const JsonObject o(v, "/camera", "shot.json");
  const InputError n = error_of([&] { o.number("n"); });
  EXPECT_EQ(n.file(), "shot.json");
  EXPECT_EQ(n.where(), "/camera/n");
  EXPECT_EQ(error_of([&] { o.number("absent"); }).where(), "/camera/absent");
  EXPECT_EQ(error_of([&] { o.choice("s", {"x", "y"}, "x"); }).where(), "/camera/s");
  EXPECT_EQ(error_of([&] { o.integer("i", 0); }).where(), "/camera/i");
  EXPECT_EQ(error_of([&] { o.vec3("v"); }).where(), "/camera/v");
  EXPECT_EQ(error_of([&] { JsonObject(v["nested"]["deep"], "/camera/nested/deep", "shot.json"); }).where(), "/camera/nested/deep");
  const InputError unknown = error_of([&] { o.finish(); });
  EXPECT_NE(unknown.where().find("/camera/"), std::string::npos) << unknown.where();
}

TEST(JsonObject, UnknownKeysSuggestTheNearestKnownOne) {
  const json v = json::parse(R"({"durtion": 2})");
  const JsonObject o(v, "/camera/timing", "shot.json");
  o.number("duration", 1.0);
  const InputError e = error_of([&] { o.finish(); });
  EXPECT_EQ(e.where(), "/camera/timing/durtion");
  EXPECT_NE(std::string(e.what()).find("duration"), std::string::npos) << e.what();
}

TEST(StrictJsonCallback, RepeatedKeysAndOverlongStringsAreLocatedErrors) {
  const InputError twice = error_of([] { parse_strict(R"({"a": {"b": 1, "b": 2}})"); });
  EXPECT_EQ(twice.file(), "s.json");
  EXPECT_EQ(twice.where(), "/a/b");
  const InputError in_array = error_of([] { parse_strict(R"({"l": [{}, {"k": 1, "k": 1}]})"); });
  EXPECT_EQ(in_array.where(), "/l/1/k");
  const std::string long_string = "{\"s\": \"" + std::string(kMaxJsonString + 1, 'x') + "\"}";
  EXPECT_NO_THROW(parse_strict("{\"s\": \"" + std::string(kMaxJsonString, 'x') + "\"}"));
  EXPECT_EQ(error_of([&] { parse_strict(long_string); }).file(), "s.json");
  // The same key in two objects is fine.
  EXPECT_NO_THROW(parse_strict(R"({"a": {"k": 1}, "b": {"k": 2}})"));
}

TEST(JsonTypeName, NamesEachType) {
  EXPECT_EQ(json_type_name(json(1.5)), "a number");
  EXPECT_EQ(json_type_name(json("s")), "a string");
}

}  // namespace
}  // namespace scenes
