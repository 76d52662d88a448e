#include "scenes/morph_lattice.h"

#include "scenes/json_reader.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace scenes {
namespace {

std::string list_or_type(const nlohmann::json& v) {
  return v.is_array() ? "an array of " + std::to_string(v.size()) : json_type_name(v);
}

double number_at(const nlohmann::json& v, const std::string& file, const std::string& where) {
  if (!v.is_number()) throw InputError(file, where, "expected a number, got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, where, "expected a finite number");
  return d;
}

glm::dvec2 vec2_at(const nlohmann::json& v, const std::string& file, const std::string& where, const char* what) {
  if (!v.is_array() || v.size() != 2) throw InputError(file, where, std::string("expected ") + what + ", got " + list_or_type(v));
  return {number_at(v[0], file, json_pointer(where, 0)), number_at(v[1], file, json_pointer(where, 1))};
}

int index_at(const nlohmann::json& v, int max, const std::string& file, const std::string& where) {
  if (!v.is_number_integer() && !(v.is_number() && std::floor(v.get<double>()) == v.get<double>())) {
    throw InputError(file, where, "expected an integer, got " + (v.is_number() ? std::string("a fractional number") : json_type_name(v)));
  }
  const double d = v.get<double>();
  if (d < 0 || d > max) {  // d printed as a double: a huge one does not fit any integer type
    char got[40];
    std::snprintf(got, sizeof got, "%.17g", d);
    throw InputError(file, where, "expected an integer in [0, " + std::to_string(max) + "], got " + got);
  }
  return static_cast<int>(d);
}

animation::Ffd2d parse_lattice(const JsonObject& root, const std::string& key, int m, int n, int width, int height) {
  const animation::Ffd2d id = animation::Ffd2d::identity(m, n, {0.0, 0.0}, {static_cast<double>(width), static_cast<double>(height)});
  const std::optional<JsonObject> o = root.optional_object(key);
  if (!o) return id;
  if (o->has("offsets") && o->has("points")) o->fail("points", "expected either \"offsets\" or \"points\", not both");
  std::vector<glm::dvec2> c = id.points();
  const std::string& file = root.file();
  if (o->has("offsets")) {
    const nlohmann::json& list = o->raw("offsets");
    const std::string where = o->at("offsets");
    if (!list.is_array()) throw InputError(file, where, "expected an array of {\"index\": [i, j], \"delta\": [dx, dy]}, got " + json_type_name(list));
    std::set<std::pair<int, int>> seen;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const JsonObject e(list[k], json_pointer(where, k), file);
      const nlohmann::json& idx = e.raw("index");
      if (!idx.is_array() || idx.size() != 2) throw InputError(file, e.at("index"), "expected [i, j], got " + list_or_type(idx));
      const int i = index_at(idx[0], m, file, json_pointer(e.at("index"), 0));
      const int j = index_at(idx[1], n, file, json_pointer(e.at("index"), 1));
      if (!seen.insert({i, j}).second) {
        throw InputError(file, e.at("index"), "control point [" + std::to_string(i) + ", " + std::to_string(j) + "] is already moved by an earlier offset");
      }
      c[id.index(i, j)] += vec2_at(e.raw("delta"), file, e.at("delta"), "[dx, dy] in pixels");
      e.finish();
    }
  } else if (o->has("points")) {
    const nlohmann::json& list = o->raw("points");
    const std::string where = o->at("points");
    const std::size_t count = c.size();
    if (!list.is_array() || list.size() != count) {
      throw InputError(file, where, "expected an array of " + std::to_string(count) + " points [x, y] ((m + 1) (n + 1) for degree [" +
                                        std::to_string(m) + ", " + std::to_string(n) + "]), got " + list_or_type(list));
    }
    for (std::size_t k = 0; k < count; ++k) c[k] = vec2_at(list[k], file, json_pointer(where, k), "a point [x, y] in pixels");
  }
  o->finish();
  return *animation::Ffd2d::create(m, n, std::move(c));
}

}  // namespace

MorphLattices parse_morph_lattices(const std::string& text, const std::string& file, int width, int height) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    const std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw InputError(file, "", "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  }
  const JsonObject root(doc, "", file);
  int m = 3, n = 3;
  if (root.has("degree")) {
    const nlohmann::json& d = root.raw("degree");
    if (!d.is_array() || d.size() != 2) throw InputError(file, root.at("degree"), "expected [m, n], got " + list_or_type(d));
    m = index_at(d[0], animation::Ffd2d::kMaxDegree, file, json_pointer(root.at("degree"), 0));
    n = index_at(d[1], animation::Ffd2d::kMaxDegree, file, json_pointer(root.at("degree"), 1));
    if (m < 1) throw InputError(file, json_pointer(root.at("degree"), 0), "expected a degree >= 1");
    if (n < 1) throw InputError(file, json_pointer(root.at("degree"), 1), "expected a degree >= 1");
  }
  MorphLattices out;
  out.start = parse_lattice(root, "start", m, n, width, height);
  out.end = parse_lattice(root, "end", m, n, width, height);
  root.finish();
  return out;
}

MorphLattices load_morph_lattices(const std::filesystem::path& file, int width, int height) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open lattice file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), "", "cannot read lattice file");
  return parse_morph_lattices(ss.str(), file.string(), width, height);
}

}  // namespace scenes
