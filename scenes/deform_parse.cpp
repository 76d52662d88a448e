#include "scenes/deform_parse.h"

#include "scenes/json_reader.h"
#include "portable/constants.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace scenes {
namespace {

using constants::kDegToRad;

double finite_number(const nlohmann::json& v, const std::string& file, const std::string& at, const std::string& what) {
  if (!v.is_number()) throw InputError(file, at, "expected " + what + ", got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, at, "expected a finite number");
  return d;
}

// Key times of [[t, ...], ...]: finite, >= 0, strictly increasing.
double key_time(const nlohmann::json& key, double previous, bool first, const std::string& file, const std::string& at) {
  const std::string t_at = json_pointer(at, 0);
  const double t = finite_number(key[0], file, t_at, "a time in seconds");
  if (t < 0.0) throw InputError(file, t_at, "expected a time >= 0");
  if (!first && !(t > previous)) throw InputError(file, t_at, "expected key times to increase strictly");
  return t;
}

// A number, or keys [[t, number], ...]; the value is scaled by `scale` (degrees -> radians).
animation::ScalarTrack keyed_number(const nlohmann::json& v, const std::string& file, const std::string& at, const std::string& unit,
                                    double scale = 1.0) {
  if (v.is_number()) return animation::ScalarTrack(finite_number(v, file, at, unit) * scale);
  if (!v.is_array() || v.empty()) {
    throw InputError(file, at, "expected " + unit + " or keys [[t, " + unit + "], ...], got " + json_type_name(v));
  }
  std::vector<glm::dvec2> keys;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string k_at = json_pointer(at, i);
    if (!v[i].is_array() || v[i].size() != 2) throw InputError(file, k_at, "expected a key [t, " + unit + "]");
    const double t = key_time(v[i], keys.empty() ? 0.0 : keys.back().x, keys.empty(), file, k_at);
    keys.push_back({t, finite_number(v[i][1], file, json_pointer(k_at, 1), unit) * scale});
  }
  return animation::ScalarTrack(std::span<const glm::dvec2>(keys));
}

animation::ScalarTrack keyed(const JsonObject& o, const std::string& key, const std::string& unit, double scale = 1.0) {
  return keyed_number(o.raw(key), o.file(), o.at(key), unit, scale);
}

animation::Axis axis(const JsonObject& o, const std::string& key, const std::string& fallback) {
  const std::string a = o.choice(key, {"x", "y", "z"}, fallback);
  return a == "x" ? animation::Axis::kX : a == "y" ? animation::Axis::kY : animation::Axis::kZ;
}

void only_with(const JsonObject& o, std::initializer_list<const char*> keys, const std::string& condition) {
  for (const char* k : keys) {
    if (o.has(k)) o.fail(k, std::string("'") + k + "' is only used with " + condition);
  }
}

std::optional<animation::Box> parse_box(const JsonObject& o, bool& per_node) {
  const nlohmann::json& v = o.raw("box");
  const std::string at = o.at("box");
  if (v.is_string()) {
    if (v.get<std::string>() != "per-node") o.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]] or \"per-node\"");
    per_node = true;
    return std::nullopt;
  }
  if (!v.is_array() || v.size() != 2) o.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]] or \"per-node\"");
  animation::Box b;
  for (std::size_t c = 0; c < 2; ++c) {
    const std::string c_at = json_pointer(at, c);
    if (!v[c].is_array() || v[c].size() != 3) throw InputError(o.file(), c_at, "expected a corner [x, y, z]");
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string k_at = json_pointer(c_at, k);
      if (v[c][k].is_array()) throw InputError(o.file(), k_at, "box corners cannot be keyed; expected a number");
      (c == 0 ? b.min : b.max)[static_cast<int>(k)] = finite_number(v[c][k], o.file(), k_at, "a number");
    }
  }
  return b;  // max >= min is DeformSpec's rule
}

void parse_taper(const JsonObject& o, animation::DeformSpec& s) {
  s.axis = axis(o, "axis", "y");
  const std::string profile = o.choice("profile", {"quadratic", "linear", "keyed"}, "quadratic");
  if (profile == "quadratic") {
    s.profile = animation::TaperProfile::kQuadratic;
    only_with(o, {"end_scale"}, "\"profile\": \"linear\"");
    only_with(o, {"points"}, "\"profile\": \"keyed\"");
    if (o.has("amount")) s.amount = keyed(o, "amount", "a number");
  } else if (profile == "linear") {
    s.profile = animation::TaperProfile::kLinear;
    only_with(o, {"amount"}, "\"profile\": \"quadratic\"");
    only_with(o, {"points"}, "\"profile\": \"keyed\"");
    s.end_scale = keyed(o, "end_scale", "a scale");
  } else {
    s.profile = animation::TaperProfile::kKeyed;
    only_with(o, {"amount"}, "\"profile\": \"quadratic\"");
    only_with(o, {"end_scale"}, "\"profile\": \"linear\"");
    const nlohmann::json& v = o.raw("points");
    if (!v.is_array() || v.size() < 2) o.fail("points", "expected at least 2 profile points [[u, r], ...] (u: -1 at the box min, +1 at its max)");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = json_pointer(o.at("points"), i);
      if (!v[i].is_array() || v[i].size() != 2) throw InputError(o.file(), at, "expected a profile point [u, r]");
      const double u = finite_number(v[i][0], o.file(), json_pointer(at, 0), "a normalised coordinate u");
      const double r = finite_number(v[i][1], o.file(), json_pointer(at, 1), "a scale r");
      s.profile_points.push_back({u, r});
    }
  }
}

void parse_bend(const JsonObject& o, animation::DeformSpec& s) {
  s.axis = axis(o, "axis", "y");
  s.toward = axis(o, "toward", s.axis == animation::Axis::kX ? "y" : "x");
  if (o.has("angle_deg") == o.has("angle_range_deg")) {
    o.fail("angle_deg", "expected exactly one of 'angle_deg' (total bend) or 'angle_range_deg' [phi_min, phi_max]");
  }
  if (o.has("angle_deg")) {
    s.angle = keyed(o, "angle_deg", "degrees", kDegToRad);
  } else {
    const nlohmann::json& v = o.raw("angle_range_deg");
    if (!v.is_array() || v.size() != 2) o.fail("angle_range_deg", "expected [phi_min, phi_max] in degrees (each may be keys)");
    s.angle_min = keyed_number(v[0], o.file(), json_pointer(o.at("angle_range_deg"), 0), "degrees", kDegToRad);
    s.angle = keyed_number(v[1], o.file(), json_pointer(o.at("angle_range_deg"), 1), "degrees", kDegToRad);
  }
  if (o.has("neutral")) s.neutral = keyed(o, "neutral", "a normalised coordinate");
}

void parse_ffd(const JsonObject& o, animation::DeformSpec& s) {
  if (o.has("degree")) {
    const nlohmann::json& v = o.raw("degree");
    if (!v.is_array() || v.size() != 3) o.fail("degree", "expected [l, m, n], integers in [1, 16]");
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string at = json_pointer(o.at("degree"), k);
      if (!v[k].is_number_integer() || v[k].get<long long>() < 1 || v[k].get<long long>() > animation::kMaxFfdDegree) {
        throw InputError(o.file(), at, "expected an integer degree in [1, 16]");
      }
      s.degree[k] = static_cast<int>(v[k].get<long long>());
    }
  }
  if (!o.has("offsets")) return;
  const nlohmann::json& list = o.raw("offsets");
  if (!list.is_array()) o.fail("offsets", "expected an array of {\"index\": [i, j, k], \"delta\": [dx, dy, dz]}");
  for (std::size_t n = 0; n < list.size(); ++n) {
    const JsonObject e(list[n], json_pointer(o.at("offsets"), n), o.file());
    animation::FfdOffset off;
    const nlohmann::json& ix = e.raw("index");
    if (!ix.is_array() || ix.size() != 3) e.fail("index", "expected a control point index [i, j, k]");
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string at = json_pointer(e.at("index"), k);
      if (!ix[k].is_number_integer() || ix[k].get<long long>() < 0 || ix[k].get<long long>() > s.degree[k]) {
        throw InputError(e.file(), at, "expected an integer in [0, " + std::to_string(s.degree[k]) + "] (the degree along " +
                                           std::string(1, "xyz"[k]) + ")");
      }
      off.index[k] = static_cast<int>(ix[k].get<long long>());
    }
    const nlohmann::json& d = e.raw("delta");
    const std::string d_at = e.at("delta");
    // Either [dx, dy, dz] (each a number or keys) or keys of vectors [[t, [dx, dy, dz]], ...].
    const bool vector_keys = d.is_array() && !d.empty() && std::all_of(d.begin(), d.end(), [](const nlohmann::json& k) {
                               return k.is_array() && k.size() == 2 && k[0].is_number() && k[1].is_array();
                             });
    if (vector_keys) {
      std::array<std::vector<glm::dvec2>, 3> comp;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const std::string k_at = json_pointer(d_at, i);
        const double t = key_time(d[i], comp[0].empty() ? 0.0 : comp[0].back().x, comp[0].empty(), e.file(), k_at);
        const nlohmann::json& vec = d[i][1];
        if (vec.size() != 3) throw InputError(e.file(), json_pointer(k_at, 1), "expected a delta [dx, dy, dz]");
        for (std::size_t c = 0; c < 3; ++c) {
          comp[c].push_back({t, finite_number(vec[c], e.file(), json_pointer(json_pointer(k_at, 1), c), "a number (world units)")});
        }
      }
      for (int c = 0; c < 3; ++c) off.delta[c] = animation::ScalarTrack(std::span<const glm::dvec2>(comp[c]));
    } else {
      if (!d.is_array() || d.size() != 3) e.fail("delta", "expected [dx, dy, dz] (world units; each may be keys) or [[t, [dx, dy, dz]], ...]");
      for (std::size_t c = 0; c < 3; ++c) off.delta[c] = keyed_number(d[c], e.file(), json_pointer(d_at, c), "a number (world units)");
    }
    e.finish();
    s.offsets.push_back(std::move(off));
  }
}

void parse_blend(const JsonObject& o, DeformEntry& entry) {
  if (entry.target == "*") o.fail("target", "blend needs the name of one node or mesh with morph targets, not \"*\"");
  const nlohmann::json& sh = o.raw("shapes");
  if (!sh.is_array() || sh.empty()) o.fail("shapes", "expected a non-empty array of morph target indices");
  for (std::size_t i = 0; i < sh.size(); ++i) {
    const std::string at = json_pointer(o.at("shapes"), i);
    if (!sh[i].is_number_integer() || sh[i].get<long long>() < 0 || sh[i].get<long long>() > 1000000) {
      throw InputError(o.file(), at, "expected a morph target index (an integer >= 0)");
    }
    const int v = static_cast<int>(sh[i].get<long long>());
    if (std::find(entry.shapes.begin(), entry.shapes.end(), v) != entry.shapes.end()) throw InputError(o.file(), at, "morph target listed twice");
    entry.shapes.push_back(v);
  }
  const std::size_t n = entry.shapes.size();
  const nlohmann::json& w = o.raw("weights");
  const std::string w_at = o.at("weights");
  const std::string expect = "expected [[t, [w, ...]], ...] keys with one weight per shape (" + std::to_string(n) + "), or a constant [w, ...]";
  if (!w.is_array() || w.empty()) o.fail("weights", expect);
  auto weights = [&](const nlohmann::json& v, const std::string& at) {
    if (!v.is_array() || v.size() != n) {
      throw InputError(o.file(), at, "expected " + std::to_string(n) + " weights, one per shape, got " +
                                         (v.is_array() ? std::to_string(v.size()) : json_type_name(v)));
    }
    std::vector<double> out;
    for (std::size_t j = 0; j < n; ++j) out.push_back(finite_number(v[j], o.file(), json_pointer(at, j), "a weight"));
    return out;
  };
  std::vector<animation::WeightKey> keys;
  if (w[0].is_number()) {
    keys.push_back({0.0, weights(w, w_at)});
  } else {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string k_at = json_pointer(w_at, i);
      if (!w[i].is_array() || w[i].size() != 2) throw InputError(o.file(), k_at, "expected a key [t, [w, ...]]");
      const double t = key_time(w[i], keys.empty() ? 0.0 : keys.back().t, keys.empty(), o.file(), k_at);
      keys.push_back({t, weights(w[i][1], json_pointer(k_at, 1))});
    }
  }
  entry.weights = animation::WeightTrack(std::move(keys));
}

DeformEntry parse_entry(const JsonObject& o) {
  DeformEntry e;
  e.where = o.pointer();
  (void)o.string("type");  // required
  const std::string type = o.choice("type", {"twist", "taper", "bend", "ffd", "blend"}, "");
  e.target = o.string("target");
  if (e.target.empty()) o.fail("target", "expected a node or mesh name, or \"*\" for all geometry");
  if (type == "blend") {
    e.is_blend = true;
    if (o.has("box")) o.fail("box", "blend has no box (it combines the mesh's morph targets)");
    parse_blend(o, e);
    o.finish();
    return e;
  }
  animation::DeformSpec& s = e.spec;
  if (o.has("box")) s.box = parse_box(o, s.per_node_box);
  if (type == "twist") {
    s.type = animation::DeformType::kTwist;
    s.axis = axis(o, "axis", "y");
    s.angle = keyed(o, "angle_deg", "degrees", kDegToRad);
  } else if (type == "taper") {
    s.type = animation::DeformType::kTaper;
    parse_taper(o, s);
  } else if (type == "bend") {
    s.type = animation::DeformType::kBend;
    parse_bend(o, s);
  } else {
    s.type = animation::DeformType::kFfd;
    parse_ffd(o, s);
  }
  o.raise_first(s.validate());  // the rules are DeformSpec's (animation/deform.h)
  o.finish();
  return e;
}

}  // namespace

std::vector<DeformEntry> parse_deform(const JsonObject& root, const std::string& key) {
  std::vector<DeformEntry> out;
  if (!root.has(key)) return out;
  const nlohmann::json& list = root.raw(key);
  if (!list.is_array()) root.fail(key, "expected an array of deformers ({\"type\": ..., \"target\": ...}), applied in order");
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(parse_entry(JsonObject(list[i], json_pointer(root.at(key), i), root.file())));
  return out;
}

}  // namespace scenes
