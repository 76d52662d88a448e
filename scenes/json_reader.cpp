#include "scenes/json_reader.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace scenes {


std::string json_pointer(const std::string& parent, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return parent + "/" + escaped;
}

std::string json_pointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

namespace {

// Where the parser is (strict_json_callback): one level per open object or array.
class JsonPosition {
 public:
  explicit JsonPosition(std::string file) : file_(std::move(file)) {}

  bool on_event(nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        enter_value();
        levels_.push_back({event == Event::object_start, {}, 0, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        levels_.pop_back();
        break;
      case Event::key: {
        Level& l = levels_.back();
        const std::string& key = parsed.get_ref<const std::string&>();
        l.token = key;
        check_length(key, "key");
        if (!l.keys.insert(key).second) {
          throw InputError(file_, pointer(), "key '" + key + "' appears twice in one object; give it once");
        }
        break;
      }
      case Event::value:
        enter_value();
        if (parsed.is_string()) check_length(parsed.get_ref<const std::string&>(), "string");
        break;
    }
    return true;
  }

 private:
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::size_t next_index;
    std::string token;  // the key or index of the value being read
  };
  // A value starts: inside an array it takes the next index.
  void enter_value() {
    if (!levels_.empty() && !levels_.back().object) levels_.back().token = std::to_string(levels_.back().next_index++);
  }
  std::string pointer() const {
    std::string p;
    for (const Level& l : levels_) p = l.object ? json_pointer(p, l.token) : p + "/" + l.token;
    return p;
  }
  void check_length(const std::string& text, const char* what) const {
    if (text.size() <= kMaxJsonString) return;
    throw InputError(file_, pointer(), std::string("a ") + what + " of " + std::to_string(text.size()) + " bytes; the limit is " +
                                           std::to_string(kMaxJsonString));
  }

  std::string file_;
  std::vector<Level> levels_;
};

}  // namespace

nlohmann::json::parser_callback_t strict_json_callback(const std::string& file) {
  auto position = std::make_shared<JsonPosition>(file);
  return [position](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) { return position->on_event(event, parsed); };
}

std::string json_type_name(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    default: return "a number";
  }
}

JsonObject::JsonObject(const nlohmann::json& value, std::string pointer, std::string file)
    : value_(&value), pointer_(std::move(pointer)), file_(std::move(file)) {
  if (!value.is_object()) {
    throw InputError(file_, pointer_.empty() ? "/" : pointer_, "expected an object, got " + json_type_name(value));
  }
}

bool JsonObject::has(const std::string& key) const { return value_->contains(key); }

void JsonObject::raise_first(const animation::SpecProblems& problems) const {
  if (!problems.empty()) throw InputError(file_, pointer_ + problems.front().where, problems.front().what);
}

void JsonObject::fail(const std::string& key, const std::string& expected) const {
  throw InputError(file_, at(key), expected);
}

const nlohmann::json& JsonObject::raw(const std::string& key) const {
  known_.insert(key);
  if (!has(key)) {
    // A typo of a required key is reported as the typo, not as the missing key.
    for (auto it = value_->begin(); it != value_->end(); ++it) {
      if (!known_.count(it.key()) && edit_distance(it.key(), key) < 3) {
        throw InputError(file_, at(it.key()), "unknown key '" + it.key() + "' (did you mean '" + key + "'?)");
      }
    }
    throw InputError(file_, at(key), "missing required key '" + key + "'");
  }
  return value_->at(key);
}

namespace {

double as_number(const nlohmann::json& v, const std::string& file, const std::string& where) {
  if (!v.is_number()) throw InputError(file, where, "expected a number, got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, where, "expected a finite number");
  return d;
}

glm::dvec3 as_vec3(const nlohmann::json& v, const std::string& file, const std::string& where) {
  if (!v.is_array() || v.size() != 3) {
    throw InputError(file, where, "expected an array of 3 numbers [x, y, z], got " +
                                      (v.is_array() ? "an array of " + std::to_string(v.size()) : json_type_name(v)));
  }
  return {as_number(v[0], file, json_pointer(where, 0)), as_number(v[1], file, json_pointer(where, 1)),
          as_number(v[2], file, json_pointer(where, 2))};
}

}  // namespace

double JsonObject::number(const std::string& key) const { return as_number(raw(key), file_, at(key)); }
double JsonObject::number(const std::string& key, double fallback) const {
  known_.insert(key);
  return has(key) ? number(key) : fallback;
}

int JsonObject::integer(const std::string& key, int fallback) const {
  known_.insert(key);
  if (!has(key)) return fallback;
  const nlohmann::json& v = value_->at(key);
  if (!v.is_number_integer() && !(v.is_number() && std::floor(v.get<double>()) == v.get<double>())) {
    fail(key, "expected an integer, got " + (v.is_number() ? std::string("a fractional number") : json_type_name(v)));
  }
  const double d = v.get<double>();
  if (d < -2147483648.0 || d > 2147483647.0) fail(key, "expected an integer in 32-bit range");
  return static_cast<int>(d);
}

bool JsonObject::boolean(const std::string& key, bool fallback) const {
  known_.insert(key);
  if (!has(key)) return fallback;
  const nlohmann::json& v = value_->at(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + json_type_name(v));
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) const {
  const nlohmann::json& v = raw(key);
  if (!v.is_string()) fail(key, "expected a string, got " + json_type_name(v));
  return v.get<std::string>();
}
std::string JsonObject::string(const std::string& key, const std::string& fallback) const {
  known_.insert(key);
  return has(key) ? string(key) : fallback;
}

std::string JsonObject::choice(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  const std::string s = string(key, fallback);
  for (const auto& c : choices) {
    if (c == s) return s;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail(key, "expected one of " + list + ", got \"" + s + "\"");
}

glm::dvec3 JsonObject::vec3(const std::string& key) const { return as_vec3(raw(key), file_, at(key)); }
glm::dvec3 JsonObject::vec3(const std::string& key, const glm::dvec3& fallback) const {
  known_.insert(key);
  return has(key) ? vec3(key) : fallback;
}

std::vector<glm::dvec3> JsonObject::vec3_list(const std::string& key, std::size_t min_count) const {
  const nlohmann::json& v = raw(key);
  if (!v.is_array()) fail(key, "expected an array of [x, y, z] points, got " + json_type_name(v));
  if (v.size() < min_count) {
    fail(key, "expected at least " + std::to_string(min_count) + " points, got " + std::to_string(v.size()));
  }
  std::vector<glm::dvec3> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(as_vec3(v[i], file_, json_pointer(at(key), i)));
  return out;
}

std::optional<std::pair<int, int>> JsonObject::int_pair(const std::string& key) const {
  known_.insert(key);
  if (!has(key)) return std::nullopt;
  const nlohmann::json& v = value_->at(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer()) {
    fail(key, "expected an array of 2 integers");
  }
  const auto a = v[0].get<long long>(), b = v[1].get<long long>();
  if (a < 0 || b < 0 || a > 100000000 || b > 100000000) fail(key, "expected integers in [0, 100000000]");
  return std::make_pair(static_cast<int>(a), static_cast<int>(b));
}

JsonObject JsonObject::object(const std::string& key) const { return JsonObject(raw(key), at(key), file_); }

std::optional<JsonObject> JsonObject::optional_object(const std::string& key) const {
  known_.insert(key);
  if (!has(key)) return std::nullopt;
  return object(key);
}

void JsonObject::finish() const {
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    if (known_.count(it.key())) continue;
    std::string message = "unknown key '" + it.key() + "'";
    std::string best;
    std::size_t best_d = 3;  // suggest only close matches
    for (const auto& k : known_) {
      const std::size_t d = edit_distance(it.key(), k);
      if (d < best_d && !has(k)) best_d = d, best = k;
    }
    if (!best.empty()) message += " (did you mean '" + best + "'?)";
    else if (!known_.empty()) {
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      message += "; expected one of: " + list;
    }
    throw InputError(file_, at(it.key()), message);
  }
}

}  // namespace scenes
