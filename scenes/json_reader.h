// scenes/json_reader.h (internal to scenes/): typed, located access to a JSON object.
//
//   JsonObject obj(doc, "/camera", file);
//   double fov = obj.number("fov_y", 50.0);        // optional with default
//   JsonObject path = obj.object("path");          // required
//   obj.finish();                                  // unknown keys -> InputError
//
// Each accessor marks its key as known; finish() rejects any other key, naming its JSON
// pointer. Type and range errors name the pointer of the offending value and what was expected.
// The JsonObject refers to the json value it was made from, which must outlive it.
#pragma once

#include "animation/spec_problem.h"
#include "scenes/error.h"

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace scenes {

// JSON pointer of `key` under `parent` (escaping '~' and '/').
std::string json_pointer(const std::string& parent, const std::string& key);
std::string json_pointer(const std::string& parent, std::size_t index);

class JsonObject {
 public:
  // Throws InputError if `value` is not an object.
  JsonObject(const nlohmann::json& value, std::string pointer, std::string file);

  bool has(const std::string& key) const;
  const std::string& pointer() const { return pointer_; }
  const std::string& file() const { return file_; }
  std::string at(const std::string& key) const { return json_pointer(pointer_, key); }
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

  // Required accessors throw when the key is missing; optional ones return the default.
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback) const;
  glm::dvec3 vec3(const std::string& key) const;
  glm::dvec3 vec3(const std::string& key, const glm::dvec3& fallback) const;
  std::vector<glm::dvec3> vec3_list(const std::string& key, std::size_t min_count) const;
  // [a, b] of integers.
  std::optional<std::pair<int, int>> int_pair(const std::string& key) const;
  JsonObject object(const std::string& key) const;
  std::optional<JsonObject> optional_object(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key) const;  // marks known; key must exist

  // Throws InputError naming the first key not read by any accessor.
  void finish() const;
  // Throws the first of a spec's validate() problems as an InputError at this object's pointer
  // followed by the problem's (nothing when there are none).
  void raise_first(const animation::SpecProblems& problems) const;

 private:
  const nlohmann::json* value_;
  std::string pointer_, file_;
  mutable std::set<std::string> known_;
};

// The longest key or string value a shot file may hold (a path is at most PATH_MAX, 4096).
inline constexpr std::size_t kMaxJsonString = 4096;

// A parser callback for nlohmann::json::parse that throws InputError (naming `file` and the
// JSON pointer) on a key repeated within one object (JSON parsers differ on which one wins,
// so a repeated key is an error, not "the last wins") and on a key or string longer than
// kMaxJsonString bytes. Each call gives a fresh callback; use it for one parse.
nlohmann::json::parser_callback_t strict_json_callback(const std::string& file);

// "a number", "a string", ... for messages.
std::string json_type_name(const nlohmann::json& v);

}  // namespace scenes
