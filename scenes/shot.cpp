#include "scenes/shot.h"

#include "scenes/builtin_scenes.h"
#include "scenes/deform_parse.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "animation/rotation.h"
#include "renderer/error.h"
#include "scenes/json_reader.h"
#include "portable/math.h"
#include "portable/constants.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <fstream>
#include <numbers>
#include <sstream>

namespace scenes {
namespace {

constexpr double kMaxScenePlacement = 1e9;  // |translate| components and the scale's bound

// Key times increase by at least a microsecond (a 1000 fps frame is 1 ms): closer keys make the
// timing's divisions overflow to infinities and NaN.
void check_key_gap(const JsonObject& o, const std::string& at, const std::vector<double>& before, double x) {
  if (before.empty() || x - before.back() >= animation::kMinKeyGap) return;
  throw InputError(o.file(), at, animation::key_gap_problem(x - before.back()));
}

using constants::kDegToRad;


GltfFile parse_gltf_file(const JsonObject& o, const std::string& key, const std::filesystem::path& base_dir) {
  GltfFile f;
  const std::filesystem::path p = o.string(key);
  f.path = p.is_absolute() ? p : base_dir / p;
  if (!is_gltf_file(f.path)) o.fail(key, "expected a .gltf or .glb file");
  if (!std::filesystem::exists(f.path)) o.fail(key, "no such file: " + f.path.string());
  if (o.has("gltf_scene")) {
    const nlohmann::json& v = o.raw("gltf_scene");
    if (v.is_string()) f.scene = v.get<std::string>();
    else if (v.is_number_unsigned()) f.scene = std::to_string(v.get<unsigned>());
    else o.fail("gltf_scene", "expected a scene name or index");
  }
  return f;
}

// o["animation"]: "all", "none", a name, or an index (returned as text).
std::string parse_animation_choice(const JsonObject& o) {
  const nlohmann::json& a = o.raw("animation");
  if (a.is_number_integer() && a.get<long long>() >= 0) return std::to_string(a.get<long long>());
  if (a.is_string() && !a.get<std::string>().empty()) return a.get<std::string>();
  o.fail("animation", "expected \"all\", \"none\", an animation name or an index >= 0");
}

SkySpec parse_sky(const JsonObject& o, const std::filesystem::path& base_dir) {
  SkySpec k;
  const std::string type = o.choice("type", {"analytic", "constant", "environment"}, "analytic");
  auto colour = [&](const std::string& key) {
    const glm::dvec3 c = o.vec3(key);
    if (c.x < 0.0 || c.y < 0.0 || c.z < 0.0) o.fail(key, "expected a non-negative linear RGB radiance");
    return c;
  };
  if (type == "analytic") {
    for (const char* key : {"zenith", "horizon", "ground"}) {
      if (!o.has(key)) continue;
      const glm::dvec3 c = colour(key);
      (std::string(key) == "zenith" ? k.zenith : std::string(key) == "horizon" ? k.horizon : k.ground) = c;
    }
  } else if (type == "constant") {
    k.type = renderer::Sky::Type::kConstant;
    k.color = colour("color");
  } else {
    k.type = renderer::Sky::Type::kEnvironment;
    const std::filesystem::path f = o.string("file");
    k.file = f.is_absolute() ? f : base_dir / f;
    if (!std::filesystem::exists(k.file)) o.fail("file", "no such file: " + k.file.string());
    k.intensity = o.number("intensity", 1.0);
    if (!(k.intensity > 0.0)) o.fail("intensity", "expected a scale > 0");
  }
  k.sun = o.boolean("sun", type == "analytic");
  o.finish();
  return k;
}

SceneRef parse_scene(const JsonObject& o, const std::filesystem::path& base_dir) {
  SceneRef s;
  if (o.has("animation")) {
    if (!o.has("gltf") && !o.has("files")) o.fail("animation", "animation needs a glTF scene ('gltf' or 'files')");
    s.animation = parse_animation_choice(o);
  }
  if (o.has("use_camera")) {
    if (!o.has("gltf") && !o.has("files")) o.fail("use_camera", "use_camera needs a glTF scene ('gltf' or 'files')");
    s.use_camera = o.string("use_camera");
  }
  if (auto sky = o.optional_object("sky")) s.sky = parse_sky(*sky, base_dir);
  for (const char* key : {"point_size_px", "line_width_px"}) {
    if (!o.has(key)) continue;
    const double px = o.number(key, 1.0);
    if (!(px > 0.0 && px <= 64.0)) o.fail(key, "expected a width in pixels in (0, 64]");
    (std::string(key) == "point_size_px" ? s.point_size_px : s.line_width_px) = px;
  }
  const int ways = o.has("builtin") + o.has("gltf") + o.has("files");
  if (ways != 1) o.fail(o.has("builtin") ? "builtin" : "gltf", "expected exactly one of 'builtin', 'gltf' or 'files'");
  if (o.has("gltf")) {
    s.files.push_back(parse_gltf_file(o, "gltf", base_dir));
  } else if (o.has("files")) {
    const nlohmann::json& list = o.raw("files");
    if (!list.is_array() || list.empty()) o.fail("files", "expected a non-empty array of {\"gltf\": PATH, ...}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const JsonObject f(list[i], json_pointer(o.at("files"), i), o.file());
      GltfFile g;
      if (f.has("builtin") && !f.has("gltf")) {
        g.builtin = f.string("builtin");
        const auto names = builtin_scene_names();
        if (std::find(names.begin(), names.end(), *g.builtin) == names.end()) f.fail("builtin", "unknown built-in scene \"" + *g.builtin + "\"");
      } else {
        if (f.has("builtin")) f.fail("builtin", "expected one of 'gltf' or 'builtin' per entry");
        g = parse_gltf_file(f, "gltf", base_dir);
        if (f.has("animation")) g.animation = parse_animation_choice(f);
      }
      // The renderer works in float: beyond 1e9 m (or scales beyond 1e9) geometry loses all
      // precision or overflows, which would render empty or broken frames without a word.
      g.translate = f.vec3("translate", g.translate);
      if (!(glm::all(glm::lessThanEqual(glm::abs(g.translate), glm::dvec3(kMaxScenePlacement))))) {
        f.fail("translate", "expected each component within +-1e9 metres");
      }
      g.rotate_deg = f.vec3("rotate_deg", g.rotate_deg);
      g.scale = f.number("scale", 1.0);
      if (!(g.scale >= 1.0 / kMaxScenePlacement && g.scale <= kMaxScenePlacement)) f.fail("scale", "expected a uniform scale in [1e-9, 1e9]");
      f.finish();
      s.files.push_back(std::move(g));
    }
  } else {
    s.builtin = o.string("builtin");
    const auto names = builtin_scene_names();
    if (std::find(names.begin(), names.end(), s.builtin) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
      o.fail("builtin", "unknown built-in scene \"" + s.builtin + "\"; expected one of " + list);
    }
  }
  o.finish();
  return s;
}

animation::ArcLengthSpec parse_arc_length(const JsonObject& o) {
  animation::ArcLengthSpec a;
  const std::string method = o.choice("method", {"newton", "table-u", "table-s", "polyline"}, "newton");
  a.method = method == "table-u"   ? animation::ArcLengthMethod::kTableU
             : method == "table-s" ? animation::ArcLengthMethod::kTableS
             : method == "polyline" ? animation::ArcLengthMethod::kPolyline
                                    : animation::ArcLengthMethod::kNewton;
  a.tolerance = o.number("tolerance", a.tolerance);
  a.table_size = o.integer("table_size", a.table_size);
  o.raise_first(a.validate());
  o.finish();
  return a;
}

// A path block; `camera` names "toric" among the types (parse_toric reads those blocks).
animation::PathSpec parse_path(const JsonObject& o, bool camera = false) {
  animation::PathSpec p;
  std::vector<std::string> types{"linear", "catmull-rom", "kochanek-bartels", "bspline", "bezier"};
  if (camera) types.push_back("toric");
  const std::string type = o.choice("type", types, "catmull-rom");
  p.closed = o.boolean("closed", false);
  p.points = o.vec3_list("points", 0);
  if (type == "linear") {
    p.type = animation::PathType::kLinear;
  } else if (type == "catmull-rom") {
    p.type = animation::PathType::kCatmullRom;
    p.alpha = o.number("alpha", 0.5);
  } else if (type == "kochanek-bartels") {
    p.type = animation::PathType::kKochanekBartels;
    if (o.has("tcb")) p.tcb = o.vec3_list("tcb", 0);
  } else if (type == "bspline") {
    p.type = animation::PathType::kBSpline;
    p.interpolate = o.boolean("interpolate", true);
  } else {
    p.type = animation::PathType::kBezier;
  }
  if (auto arc = o.optional_object("arc_length")) p.arc_length = parse_arc_length(*arc);
  o.raise_first(p.validate());  // the rules are PathSpec's (animation/path_motion.h)
  o.finish();
  return p;
}

// [[t, value], ...] keys: t finite, >= 0 and strictly increasing; values finite and accepted by
// `check` (which returns an expectation message, or "" when fine). Values are scaled by `scale`.
std::vector<glm::dvec2> parse_time_keys(const JsonObject& o, const std::string& key, const std::string& unit,
                                        const std::function<std::string(double)>& check, double scale = 1.0) {
  const nlohmann::json& v = o.raw(key);
  if (!v.is_array() || v.empty()) o.fail(key, "expected a non-empty array of [t, " + unit + "] keys");
  std::vector<glm::dvec2> keys;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = json_pointer(o.at(key), i);
    if (!v[i].is_array() || v[i].size() != 2 || !v[i][0].is_number() || !v[i][1].is_number()) {
      throw InputError(o.file(), at, "expected [t, " + unit + "]");
    }
    const double t = v[i][0].get<double>(), x = v[i][1].get<double>();
    if (!std::isfinite(t) || t < 0.0) throw InputError(o.file(), json_pointer(at, 0), "expected a finite time >= 0");
    if (!keys.empty() && !(t > keys.back().x)) throw InputError(o.file(), json_pointer(at, 0), "expected key times to increase strictly");
    if (!std::isfinite(x)) throw InputError(o.file(), json_pointer(at, 1), "expected a finite number");
    if (const std::string why = check(x); !why.empty()) throw InputError(o.file(), json_pointer(at, 1), why);
    keys.push_back({t, x * scale});
  }
  return keys;
}

animation::TimingSpec parse_timing(const JsonObject& o, const animation::PathSpec& path) {
  animation::TimingSpec t;
  const bool keys = o.has("key_times"), speed = o.has("speed");
  if (keys && speed) o.fail("speed", "give one of 'duration', 'key_times' or 'speed', not several");
  if (keys) {
    for (const char* k : {"duration", "ease", "ease_in", "ease_out"}) {
      if (o.has(k)) o.fail(k, "'key_times' sets the timing; remove '" + std::string(k) + "'");
    }
    t.mode = animation::TimingSpec::Mode::kKeyTimes;
    if (!animation::passes_through_points(path)) {
      o.fail("key_times", "key_times need a path through its points; an approximating bspline does not pass through them");
    }
    const nlohmann::json& v = o.raw("key_times");
    const std::size_t want = animation::key_count(path);
    if (!v.is_array() || v.size() != want) {
      o.fail("key_times", "expected " + std::to_string(want) + " times in seconds (" +
                              (path.type == animation::PathType::kBezier ? "one per on-curve point 0, 3, 6, ..." : "one per point") +
                              (path.closed ? ", plus one for the return to the start" : "") + ")");
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = json_pointer(o.at("key_times"), i);
      if (!v[i].is_number()) throw InputError(o.file(), at, "expected a finite number of seconds");
      t.key_times.push_back(v[i].get<double>());
    }
  } else if (speed) {
    for (const char* k : {"ease", "ease_in", "ease_out"}) {
      if (o.has(k)) o.fail(k, "'speed' sets the timing; remove '" + std::string(k) + "'");
    }
    t.mode = animation::TimingSpec::Mode::kSpeed;
    t.duration = o.number("duration", 0.0);
    if (o.has("duration") && !(t.duration > 0.0)) o.fail("duration", "expected a duration in seconds > 0");
    t.speed = parse_time_keys(o, "speed", "metres per second", [](double) { return std::string(); });
  } else {
    t.duration = o.number("duration");
    const std::string ease = o.choice("ease", {"linear", "sine", "parabolic"}, "linear");
    t.ease = ease == "sine" ? animation::Ease::kSine : ease == "parabolic" ? animation::Ease::kParabolic : animation::Ease::kLinear;
    t.ease_in = o.number("ease_in", 0.0);
    t.ease_out = o.number("ease_out", 0.0);
  }
  o.raise_first(t.validate(animation::key_count(path)));
  o.finish();
  return t;
}

// A second path (focus target or up curve) moves with the camera's timing; key_times need the
// same number of keys on it.
animation::PathSpec parse_companion_path(const JsonObject& o, const std::string& key, const animation::TimingSpec& timing,
                                         const animation::PathSpec& camera_path) {
  const JsonObject block = o.object(key);
  animation::PathSpec p = parse_path(block);
  block.raise_first(animation::validate_companion_path(p, timing, camera_path));  // the rules are animation's
  return p;
}

bool is_toric(const JsonObject& path) { return path.has("type") && path.raw("type").is_string() && path.raw("type").get<std::string>() == "toric"; }

// One toric key: [t, alpha, theta, phi] (degrees), or [t, theta, phi] with "alpha": "screen".
glm::dvec4 parse_toric_key(const JsonObject& o, const nlohmann::json& v, const std::string& at, bool alpha_from_screen) {
  const std::size_t n = alpha_from_screen ? 3 : 4;
  if (!v.is_array() || v.size() != n) {
    throw InputError(o.file(), at, alpha_from_screen ? "expected a key [t, theta_deg, phi_deg] (alpha comes from the screen)" : "expected a key [t, alpha_deg, theta_deg, phi_deg]");
  }
  double c[4] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < n; ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) throw InputError(o.file(), json_pointer(at, k), "expected a finite number");
    c[alpha_from_screen && k > 0 ? k + 1 : k] = v[k].get<double>();
  }
  return {c[0], c[1] * kDegToRad, c[2] * kDegToRad, c[3] * kDegToRad};
}

// camera.path of type "toric": two subjects (each a "point" or a "path") and keys in degrees.
animation::ToricSpec parse_toric(const JsonObject& o) {
  animation::ToricSpec t;
  o.string("type");
  const nlohmann::json& list = o.raw("subjects");
  if (!list.is_array() || list.size() != 2) o.fail("subjects", "a toric path needs two subjects A and B, each {\"point\": [x, y, z]} or {\"path\": {...}}");
  for (std::size_t i = 0; i < 2; ++i) {
    const JsonObject sub(list[i], json_pointer(o.at("subjects"), i), o.file());
    if (sub.has("point") == sub.has("path")) sub.fail("point", "a subject needs exactly one of 'point' [x, y, z] or 'path'");
    if (sub.has("point")) t.points[i] = sub.vec3("point");
    else t.paths[i] = parse_path(sub.object("path"));
    sub.finish();
  }
  if (o.has("alpha")) {
    if (o.string("alpha") != "screen") o.fail("alpha", "expected \"screen\" (alpha from the composed subjects' screen positions), or no 'alpha' (alpha in the keys)");
    t.alpha_from_screen = true;
  }
  const nlohmann::json& keys = o.raw("keys");
  if (!keys.is_array()) o.fail("keys", t.alpha_from_screen ? "expected keys [[t, theta_deg, phi_deg], ...]" : "expected keys [[t, alpha_deg, theta_deg, phi_deg], ...]");
  for (std::size_t i = 0; i < keys.size(); ++i) t.keys.push_back(parse_toric_key(o, keys[i], json_pointer(o.at("keys"), i), t.alpha_from_screen));
  o.finish();  // its rules (ToricSpec's) are checked with the rig's, once the look is read
  return t;
}

// A subject's "screen": [x, y], or keys [[t, x, y], ...], as (t, x, y) keys.
std::vector<glm::dvec3> parse_screen(const JsonObject& sub) {
  const nlohmann::json& v = sub.raw("screen");
  const std::string at = sub.at("screen");
  auto finite = [&](const nlohmann::json& x, const std::string& where) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) throw InputError(sub.file(), where, "expected a finite number");
    return x.get<double>();
  };
  if (v.is_array() && v.size() == 2 && !v[0].is_array()) return {glm::dvec3(0.0, finite(v[0], json_pointer(at, 0)), finite(v[1], json_pointer(at, 1)))};
  if (!v.is_array() || v.empty()) throw InputError(sub.file(), at, "expected [x, y] or keys [[t, x, y], ...]");
  std::vector<glm::dvec3> keys;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string ki = json_pointer(at, i);
    if (!v[i].is_array() || v[i].size() != 3) throw InputError(sub.file(), ki, "expected a key [t, x, y]");
    keys.emplace_back(finite(v[i][0], json_pointer(ki, 0)), finite(v[i][1], json_pointer(ki, 1)), finite(v[i][2], json_pointer(ki, 2)));
  }
  return keys;
}

// look.subjects (one or two: a "point" or a "path" moving with the camera's timing, and its
// "screen" position) and look.fov_range (degrees) of mode compose.
void parse_subjects(const JsonObject& o, const animation::RigSpec& r, animation::LookSpec& l) {
  const nlohmann::json& list = o.raw("subjects");
  if (!list.is_array() || list.empty() || list.size() > 2) o.fail("subjects", "compose needs an array of one or two subjects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const JsonObject sub(list[i], json_pointer(o.at("subjects"), i), o.file());
    animation::Subject subject;
    if (r.toric && r.toric->alpha_from_screen && (sub.has("point") || sub.has("path"))) {
      sub.fail(sub.has("point") ? "point" : "path", "with the toric path's \"alpha\": \"screen\" the composed subjects are its own; leave out 'point' and 'path'");
    }
    if (r.toric && !sub.has("point") && !sub.has("path")) {
      // With a toric path, a subject without its own point or path is that path's subject i.
      subject.point = r.toric->points[i];
      subject.path = r.toric->paths[i];
    } else {
      if (sub.has("point") == sub.has("path")) {
        sub.fail("point", std::string("a subject needs exactly one of 'point' [x, y, z] or 'path'") + (r.toric ? " (or neither: the toric path's subject)" : ""));
      }
      if (sub.has("point")) subject.point = sub.vec3("point");
      else subject.path = parse_companion_path(sub, "path", r.companion_timing(), r.path);
    }
    subject.screen_keys = parse_screen(sub);
    sub.finish();
    l.subjects.push_back(std::move(subject));
  }
  if (o.has("fov_range")) {
    const nlohmann::json& range = o.raw("fov_range");
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number()) o.fail("fov_range", "expected [min, max] degrees");
    l.fov_range = glm::dvec2(range[0].get<double>(), range[1].get<double>()) * kDegToRad;
  }
}

animation::LookSpec parse_look(const JsonObject& o, const animation::RigSpec& r) {
  animation::LookSpec l;
  const std::string mode = o.choice("mode", {"focus", "secant", "tangent", "keys", "compose"}, "tangent");
  if (mode == "compose") {
    l.mode = animation::LookSpec::Mode::kCompose;
    parse_subjects(o, r, l);
  } else if (mode == "focus") {
    l.mode = animation::LookSpec::Mode::kFocus;
    if (o.has("target") == o.has("target_path")) o.fail("target", "focus needs exactly one of 'target' [x, y, z] or 'target_path'");
    if (o.has("target")) l.target = o.vec3("target");
    else l.target_path = parse_companion_path(o, "target_path", r.companion_timing(), r.path);
  } else if (mode == "secant") {
    l.mode = animation::LookSpec::Mode::kSecant;
    l.ahead = o.number("ahead");
    if (!(l.ahead > 0.0)) o.fail("ahead", "expected metres of arc length > 0");
  } else if (mode == "tangent") {
    l.mode = animation::LookSpec::Mode::kTangent;
  } else {
    l.mode = animation::LookSpec::Mode::kKeys;
    const nlohmann::json& kt = o.raw("key_times");
    if (!kt.is_array() || kt.empty()) o.fail("key_times", "expected a non-empty array of times in seconds");
    for (std::size_t i = 0; i < kt.size(); ++i) {
      const std::string at = json_pointer(o.at("key_times"), i);
      if (!kt[i].is_number() || !std::isfinite(kt[i].get<double>())) throw InputError(o.file(), at, "expected a finite number of seconds");
      check_key_gap(o, at, l.key_times, kt[i].get<double>());
      l.key_times.push_back(kt[i].get<double>());
    }
    const std::string order = o.string("order", "xyz");
    if (!animation::parse_euler_order(order, l.order)) {
      o.fail("order", "expected one of \"xyz\", \"xzy\", \"yxz\", \"yzx\", \"zxy\", \"zyx\", got \"" + order + "\"");
    }
    const std::string interp = o.choice("interpolation", {"slerp", "squad", "spherical-catmull-rom", "euler"}, "slerp");
    l.interpolation = interp == "squad"                   ? animation::Interpolation::kSquad
                      : interp == "spherical-catmull-rom" ? animation::Interpolation::kSphericalCatmullRom
                      : interp == "euler"                 ? animation::Interpolation::kEuler
                                                          : animation::Interpolation::kSlerp;
    if (o.has("quaternions") == o.has("euler_deg")) o.fail("quaternions", "keys need exactly one of 'quaternions' or 'euler_deg'");
    const std::string key = o.has("quaternions") ? "quaternions" : "euler_deg";
    const nlohmann::json& v = o.raw(key);
    if (!v.is_array() || v.size() != l.key_times.size()) {
      o.fail(key, "expected one entry per key time (" + std::to_string(l.key_times.size()) + ")");
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = json_pointer(o.at(key), i);
      const std::size_t want = key == "quaternions" ? 4 : 3;
      if (!v[i].is_array() || v[i].size() != want) {
        throw InputError(o.file(), at, key == "quaternions" ? "expected [w, x, y, z]" : "expected [a, b, c] in degrees");
      }
      double c[4] = {0, 0, 0, 0};
      for (std::size_t k = 0; k < want; ++k) {
        if (!v[i][k].is_number() || !std::isfinite(v[i][k].get<double>())) {
          throw InputError(o.file(), json_pointer(at, k), "expected a finite number");
        }
        c[k] = v[i][k].get<double>();
      }
      if (key == "quaternions") {
        // The largest component decides "zero": the sum of squares of [1e300, 1e300, 0, 0] overflows.
        if (!(std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2]), std::abs(c[3])}) > 1e-12)) {
          throw InputError(o.file(), at, "a zero quaternion is no rotation; expected a unit quaternion [w, x, y, z]");
        }
        l.quaternions.push_back(animation::safe_normalize(glm::dquat(c[0], c[1], c[2], c[3])));
      } else {
        l.euler.push_back(glm::dvec3(c[0], c[1], c[2]) * kDegToRad);
      }
    }
  }
  o.finish();
  return l;
}

animation::UpSpec parse_up(const JsonObject& o, const animation::RigSpec& r) {
  animation::UpSpec u;
  const std::string mode = o.choice("mode", {"world", "curve", "frenet", "rmf"}, "world");
  u.mode = mode == "curve" ? animation::UpSpec::Mode::kCurve
           : mode == "frenet" ? animation::UpSpec::Mode::kFrenet
           : mode == "rmf"    ? animation::UpSpec::Mode::kRmf
                              : animation::UpSpec::Mode::kWorld;
  if (mode == "curve") u.path = parse_companion_path(o, "path", r.companion_timing(), r.path);
  u.vector = o.vec3("vector", {0.0, 1.0, 0.0});
  u.vector = animation::unit_vector(u.vector);  // without overflow for huge components
  if (u.vector == glm::dvec3(0.0)) o.fail("vector", "expected a non-zero vector");
  o.finish();
  return u;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A number or [[t, value], ...] keys, each passing `check`: keys (one key for a number).
std::vector<glm::dvec2> value_or_keys(const JsonObject& o, const std::string& key, const std::string& unit,
                                      const std::function<std::string(double)>& check) {
  if (o.raw(key).is_array()) return parse_time_keys(o, key, unit, check);
  const double v = o.number(key);
  if (const std::string why = check(v); !why.empty()) o.fail(key, why + ", or [[t, " + unit + "], ...] keys");
  return {{0.0, v}};
}

// camera.lens: aperture (radius or f-number), focus distance (metres, keys or "target"),
// sensor height and focal length (the latter sets the rig's fov, so fov_y must be absent).
void parse_lens(const JsonObject& o, animation::RigSpec& r, bool has_fov) {
  animation::LensSpec& l = r.lens;
  // Ranges wide enough for any real or exaggerated lens, narrow enough that no ray overflows.
  auto within = [](const char* what, double lo, double hi, bool lo_open) {
    return [=](double v) {
      const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
      return ok ? std::string() : std::string("expected ") + what + " in " + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]";
    };
  };
  l.sensor_height_m = o.number("sensor_height_mm", 24.0) * 1e-3;
  if (!(l.sensor_height_m > 0.0 && l.sensor_height_m <= 10.0)) o.fail("sensor_height_mm", "expected the sensor height in millimetres, in (0, 10000]");
  if (o.has("focal_length_mm")) {
    if (has_fov) o.fail("focal_length_mm", "give 'camera.fov_y' or 'camera.lens.focal_length_mm', not both");
    std::vector<glm::dvec2> keys = value_or_keys(o, "focal_length_mm", "millimetres", within("a focal length in millimetres", 0.1, 1e5, false));
    for (glm::dvec2& k : keys) k.y = 2.0 * portable::atan(0.5 * l.sensor_height_m / (k.y * 1e-3));
    if (keys.size() == 1) r.fov_y_rad = keys[0].y;
    else r.fov_keys = keys;
  }
  if (o.has("aperture_radius") && o.has("aperture_f_stop")) o.fail("aperture_f_stop", "give 'aperture_radius' or 'aperture_f_stop', not both");
  if (o.has("aperture_radius")) {
    l.aperture = animation::LensSpec::Aperture::kRadius;
    l.aperture_keys = value_or_keys(o, "aperture_radius", "metres", within("an aperture radius in metres", 0.0, 1000.0, false));
  } else if (o.has("aperture_f_stop")) {
    l.aperture = animation::LensSpec::Aperture::kFStop;
    l.aperture_keys = value_or_keys(o, "aperture_f_stop", "f-number", within("an f-number", 0.05, 1e4, false));
  }
  const bool focus_mode = r.look.mode == animation::LookSpec::Mode::kFocus;
  if (o.has("focus_distance") && o.raw("focus_distance").is_string()) {
    if (o.string("focus_distance") != "target") o.fail("focus_distance", "expected metres, [[t, metres], ...] keys or \"target\"");
    if (!focus_mode) o.fail("focus_distance", "\"target\" focuses on camera.look.target: it needs \"look\": {\"mode\": \"focus\"}");
    l.focus_on_target = true;
  } else if (o.has("focus_distance")) {
    l.focus_keys = value_or_keys(o, "focus_distance", "metres", within("a focus distance in metres", 0.0, 1e9, true));
  } else if (l.aperture != animation::LensSpec::Aperture::kNone) {
    if (!focus_mode) o.fail("focus_distance", "an aperture needs a focus distance: metres, [[t, metres], ...] keys, or \"target\" with look mode focus");
    l.focus_on_target = true;  // default with a focus target: autofocus on it
  }
  if (r.ortho_height > 0.0 && l.aperture != animation::LensSpec::Aperture::kNone) {
    o.fail(o.has("aperture_radius") ? "aperture_radius" : "aperture_f_stop", "depth of field needs \"projection\": \"perspective\"");
  }
  o.finish();
}

animation::RigSpec parse_camera(const JsonObject& o) {
  animation::RigSpec r;
  const JsonObject path = o.object("path");
  if (is_toric(path)) {
    r.toric = parse_toric(path);
    if (o.has("timing")) o.fail("timing", "a toric path is timed by its keys' times (arc-length timing does not apply); remove 'timing'");
  } else {
    r.path = parse_path(path, true);
    r.timing = parse_timing(o.object("timing"), r.path);
  }
  if (auto look = o.optional_object("look")) r.look = parse_look(*look, r);
  if (auto up = o.optional_object("up")) r.up = parse_up(*up, r);
  if (r.toric && r.toric->alpha_from_screen && r.look.mode == animation::LookSpec::Mode::kCompose && r.look.subjects.size() == 2) {
    for (int i = 0; i < 2; ++i) r.toric->screen_keys[i] = r.look.subjects[i].screen_keys;
  }
  const auto fov_ok = [](double deg) { return deg > 0.0 && deg < 180.0 ? std::string() : std::string("expected degrees in (0, 180)"); };
  if (o.has("fov_y") && o.raw("fov_y").is_array()) {
    r.fov_keys = parse_time_keys(o, "fov_y", "degrees", fov_ok, kDegToRad);
  } else {
    const double fov = o.number("fov_y", 50.0);
    if (!fov_ok(fov).empty()) o.fail("fov_y", "expected a vertical field of view in degrees in (0, 180), or [[t, degrees], ...] keys");
    r.fov_y_rad = fov * kDegToRad;
  }
  if (o.has("roll_deg")) r.roll_keys = parse_time_keys(o, "roll_deg", "degrees", [](double) { return std::string(); }, kDegToRad);
  if (o.choice("projection", {"perspective", "orthographic"}, "perspective") == "orthographic") {
    r.ortho_height = o.number("ortho_height", 10.0);
    if (!(r.ortho_height > 0.0)) o.fail("ortho_height", "expected the orthographic view height in metres, > 0");
  } else if (o.has("ortho_height")) {
    o.fail("ortho_height", "only used with \"projection\": \"orthographic\"");
  }
  if (auto lens = o.optional_object("lens")) parse_lens(*lens, r, o.has("fov_y"));
  o.finish();
  // Compose's and the toric path's rules across look and up are the rig's.
  if (r.look.mode == animation::LookSpec::Mode::kCompose || r.toric) o.raise_first(r.validate());
  return r;
}

// output.shutter (0 or [open, close] in frames) and output.motion_steps.
void parse_shutter(const JsonObject& o, OutputSpec& out) {
  if (o.has("shutter")) {
    const nlohmann::json& v = o.raw("shutter");
    const char* expected = "expected 0 (no motion blur) or [open, close] as fractions of a frame around its time, e.g. [-0.25, 0.25]";
    if (v.is_number() && v.get<double>() == 0.0) {
      out.shutter_open = out.shutter_close = 0.0;
    } else if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
      out.shutter_open = v[0].get<double>();
      out.shutter_close = v[1].get<double>();
      if (!(out.shutter_open >= -1.0 && out.shutter_close <= 1.0 && out.shutter_open <= out.shutter_close &&
            out.shutter_close - out.shutter_open <= 1.0)) {
        o.fail("shutter", "expected -1 <= open <= close <= 1 with close - open <= 1 (at most one frame open)");
      }
    } else {
      o.fail("shutter", expected);
    }
  }
  out.motion_steps = o.integer("motion_steps", out.motion_steps);
  if (out.motion_steps < 2 || out.motion_steps > 129) o.fail("motion_steps", "expected time steps across the shutter in [2, 129]");
}

OutputSpec parse_output(const JsonObject& o, const std::filesystem::path& base_dir) {
  OutputSpec out;
  const std::filesystem::path dir = o.string("dir", out.dir.string());
  out.dir = dir.is_absolute() ? dir : base_dir / dir;
  out.name = o.string("name", out.name);
  const auto hashes = out.name.find('#');
  if (hashes == std::string::npos || out.name.find_first_not_of('#', hashes) == std::string::npos ||
      out.name.find('#', out.name.find_first_not_of('#', hashes)) != std::string::npos) {
    o.fail("name", "expected a file name with one run of '#' for the frame number, e.g. \"frame.####.exr\"");
  }
  if (out.name.size() < 4 || out.name.substr(out.name.size() - 4) != ".exr" || out.name.find('/') != std::string::npos) {
    o.fail("name", "expected a plain file name ending in \".exr\"");
  }
  if (out.name.front() == '.' || std::any_of(out.name.begin(), out.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; })) {
    o.fail("name", "expected a visible file name: no leading '.', no control characters (a NUL would cut the name short)");
  }
  const std::string dir_text = dir.string();
  if (std::any_of(dir_text.begin(), dir_text.end(), [](char c) { return c == '\0'; })) o.fail("dir", "expected a directory path without NUL characters");
  out.fps = o.number("fps", out.fps);
  if (!(out.fps > 0.0 && out.fps <= 1000.0)) o.fail("fps", "expected frames per second in (0, 1000]");
  if (o.has("resolution")) {
    const auto res = o.int_pair("resolution");
    if (!res || res->first < 1 || res->second < 1 || res->first > 16384 || res->second > 16384) {
      o.fail("resolution", "expected [width, height] with each in [1, 16384]");
    }
    out.width = res->first;
    out.height = res->second;
  }
  out.spp = o.integer("spp", out.spp);
  if (out.spp < 1 || out.spp > 65536) o.fail("spp", "expected samples per pixel in [1, 65536]");
  out.integrator = o.string("integrator", out.integrator);
  if (out.integrator != "direct" && out.integrator != "preview" && out.integrator != "path") {
    o.fail("integrator", "expected one of \"preview\", \"direct\", \"path\", got \"" + out.integrator + "\"");
  }
  out.max_bounces = o.integer("max_bounces", out.max_bounces);
  if (out.max_bounces < 0 || out.max_bounces > 1024) o.fail("max_bounces", "expected bounces in [0, 1024]");
  out.frames = o.int_pair("frames");
  if (out.frames && (out.frames->first > out.frames->second || out.frames->first < 0 || out.frames->second > 9999999)) {
    o.fail("frames", "expected [first, last] with 0 <= first <= last <= 9999999");
  }
  parse_shutter(o, out);
  out.portable = o.boolean("portable", out.portable);
  out.max_frames = o.integer("max_frames", out.max_frames);
  if (out.max_frames < 1 || out.max_frames > 100'000'000) o.fail("max_frames", "expected a frame limit in [1, 100000000]");
  if (o.has("aovs")) {
    const nlohmann::json& a = o.raw("aovs");
    if (!a.is_array()) o.fail("aovs", "expected an array of AOV names (depth, normal, albedo, id)");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_string()) throw InputError(o.file(), json_pointer(o.at("aovs"), i), "expected an AOV name");
      names.push_back(a[i].get<std::string>());
    }
    out.aovs = parse_aov_names(names, o.file(), o.at("aovs"));
  }
  o.finish();
  return out;
}

// The arc-length tables and polylines stay within animation::kMaxTableEntries: a table_size
// the rig had to clamp, or a polyline that stopped doubling there, is an error.
void check_arc_length_budget(const animation::CameraRig& rig, const animation::ArcLengthSpec& asked, const std::string& file) {
  const animation::ArcLength& arc = rig.arc_length();
  const auto segments = std::to_string(arc.curve().segment_count());
  const std::string limit = std::to_string(animation::kMaxTableEntries);
  if (asked.method != animation::ArcLengthMethod::kNewton && asked.method != animation::ArcLengthMethod::kPolyline &&
      arc.spec().table_size != asked.table_size) {
    throw InputError(file, "/camera/path/arc_length/table_size",
                     "table_size " + std::to_string(asked.table_size) + " x " + segments + " segments exceeds the limit of " + limit +
                         " table entries; at most " + std::to_string(arc.spec().table_size) + " for this path");
  }
  if (!arc.converged()) {
    throw InputError(file, "/camera/path/arc_length/tolerance",
                     "the polyline did not reach this tolerance within " + limit + " samples (" + segments +
                         " segments); raise the tolerance or use the method \"newton\"");
  }
}

// Interpolation between toric keys leaving the arc: the first such span of sample times.
void check_toric_overshoot(const animation::ToricMotion& toric, const std::string& file) {
  const std::vector<double> times = toric.sample_times();
  int side = 0;
  double from = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    const int off = toric.off_arc(t);
    if (off != 0 && side == 0) side = off, from = t;
    if (side != 0 && (off != side || i + 1 == times.size())) {
      char span[96];
      std::snprintf(span, sizeof span, "from t = %.3f s to %.3f s", from, t);
      throw InputError(file, "/camera/path/keys",
                       std::string("theta interpolated between the keys leaves the arc (0, 2 (180 - alpha)) ") + span +
                           ": the camera would sit on subject " + (side > 0 ? "A" : "B") + "; add a key there or keep theta further inside");
    }
  }
}

// check_toric_arc with the shot's rig.
void check_toric_arc(const Shot& shot, const animation::CameraRig& rig) {
  if (!shot.camera.toric || !rig.toric()) return;
  const std::vector<glm::dvec4>& keys = shot.camera.toric->keys;
  for (std::size_t i = 0; i < keys.size() && shot.camera.toric->alpha_from_screen; ++i) {
    const double alpha = std::clamp(rig.toric()->alpha(keys[i].x), animation::kMinToricAlpha, constants::kPi - animation::kMinToricAlpha);
    const double limit = 2.0 * (constants::kPi - alpha);
    if (keys[i].z < limit) continue;
    throw InputError(shot.source, "/camera/path/keys/" + std::to_string(i) + "/1",
                     "theta " + fmt(keys[i].z / kDegToRad) + " degrees is past the arc: the screen positions give alpha " + fmt(alpha / kDegToRad) +
                         " degrees here (at the image's aspect, " + std::to_string(shot.output.width) + "x" + std::to_string(shot.output.height) +
                         "), so theta must be below 2 (180 - alpha) = " + fmt(limit / kDegToRad) + " degrees");
  }
  check_toric_overshoot(*rig.toric(), shot.source);
}

}  // namespace

void check_toric_arc(const Shot& shot) {
  if (shot.camera.toric) check_toric_arc(shot, animation::CameraRig(shot.camera));
}

void check_frame_budget(const Shot& shot) {
  const double planned = std::ceil(shot.duration * shot.output.fps - 1e-9);
  const int limit = shot.output.max_frames;
  auto fail = [&](const std::string& what) {
    throw InputError(shot.source, "", what + "; the limit is " + std::to_string(limit) + " frames (raise output.max_frames if that is meant)");
  };
  if (planned > limit) {
    char text[160];
    std::snprintf(text, sizeof text, "the shot plans %.17g frames (duration %.17g s at %.17g fps)", planned, shot.duration, shot.output.fps);
    fail(text);
  }
  if (shot.output.frames && shot.output.frames->second - shot.output.frames->first >= limit) {
    fail("the frame range " + std::to_string(shot.output.frames->first) + "-" + std::to_string(shot.output.frames->second) + " holds " +
         std::to_string(shot.output.frames->second - shot.output.frames->first + 1) + " frames");
  }
}

int Shot::frame_count() const {
  const double n = std::ceil(duration * output.fps - 1e-9);
  return std::max(1, static_cast<int>(std::min(n, 1e8)));
}
std::vector<double> Shot::step_times(int frame) const {
  std::vector<double> t;
  if (!motion_blur()) return t;
  const int n = geometry_steps();
  for (int k = 0; k < n; ++k) t.push_back(shutter_time(frame, static_cast<double>(k) / (n - 1)));
  return t;
}

int Shot::first_frame() const { return output.frames ? output.frames->first : 0; }
int Shot::last_frame() const { return output.frames ? output.frames->second : frame_count() - 1; }

Shot parse_shot(const std::string& text, const std::string& file, const std::filesystem::path& base_dir) {
  nlohmann::json doc;
  auto line_column = [&](std::size_t byte) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, col = 1;
      else ++col;
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(col);
  };
  try {
    doc = nlohmann::json::parse(text, strict_json_callback(file));
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is one past the offending character.
    const std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw InputError(file, line_column(e.byte > 0 ? e.byte - 1 : 0),
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    // E.g. "number overflow parsing '1e999'": locate the quoted token in the text.
    const std::string what = e.what();
    const auto q1 = what.find('\''), q2 = what.rfind('\'');
    std::string where;
    if (q1 != std::string::npos && q2 > q1) {
      const auto at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) where = line_column(at);
    }
    const auto bracket = what.find("] ");
    throw InputError(file, where, "invalid JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
  const JsonObject root(doc, "", file);
  Shot shot;
  shot.source = file;
  shot.scene = parse_scene(root.object("scene"), base_dir);
  if (shot.scene.use_camera) {
    // The camera comes from the glTF file (resolved by use_scene_camera once it is loaded);
    // the shot's camera block then holds only its timing.
    const JsonObject cam = root.object("camera");
    shot.camera.timing = parse_timing(cam.object("timing"), shot.camera.path);
    if (shot.camera.timing.mode != animation::TimingSpec::Mode::kEase) cam.fail("timing", "with use_camera, give the timing as a duration");
    cam.finish();
    shot.camera.path.points = {glm::dvec3(0.0)};
  } else {
    shot.camera = parse_camera(root.object("camera"));
  }
  if (auto out = root.optional_object("output")) shot.output = parse_output(*out, base_dir);
  else shot.output.dir = base_dir / shot.output.dir;
  shot.camera.aspect = static_cast<double>(shot.output.width) / shot.output.height;
  shot.deform = parse_deform(root);
  root.finish();
  const animation::CameraRig rig(shot.camera);
  check_arc_length_budget(rig, shot.camera.path.arc_length, file);
  shot.duration = rig.duration();
  check_frame_budget(shot);
  check_toric_arc(shot, rig);
  return shot;
}

Shot load_shot(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open shot file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "cannot read shot file");
  return parse_shot(ss.str(), path.string(), path.parent_path());
}

Shot default_shot() {
  Shot s;
  s.source = "<builtin:default>";
  s.scene.builtin = "city";
  animation::RigSpec& c = s.camera;
  c.path.type = animation::PathType::kCatmullRom;
  c.path.alpha = 0.5;
  c.path.points = {{62.0, 80.0, 112.0}, {18.0, 54.0, 52.0}, {18.0, 14.0, 20.0},
                   {-6.0, 10.0, 18.0},  {-18.0, 11.0, 4.0},  {-22.0, 26.0, -22.0}};
  c.timing = animation::TimingSpec::eased(4.0, animation::Ease::kSine, 1.0, 1.0);
  c.look.mode = animation::LookSpec::Mode::kFocus;
  c.look.target = {0.0, kCityDomeY, 0.0};
  c.up.vector = {0.0, 1.0, 0.0};
  c.fov_y_rad = 55.0 * kDegToRad;
  s.output = OutputSpec{};
  s.duration = animation::CameraRig(s.camera).duration();
  return s;
}

std::string frame_file_name(const std::string& pattern, int frame) {
  const auto first = pattern.find('#');
  if (first == std::string::npos) return pattern;
  auto last = pattern.find_first_not_of('#', first);
  if (last == std::string::npos) last = pattern.size();
  std::string num = std::to_string(frame);
  const std::size_t width = last - first;
  if (num.size() < width) num.insert(0, width - num.size(), '0');
  return pattern.substr(0, first) + num + pattern.substr(last);
}

namespace {

// A right-handed rotation by `angle` radians about the x (0), y (1) or z (2) axis, as
// glm::rotate gives for that axis, with portable sine and cosine.
glm::dmat4 axis_rotation(int axis, double angle) {
  const double c = portable::cos(angle), s = portable::sin(angle);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // the plane it turns: a towards b
  glm::dmat4 m(1.0);
  m[a][a] = c;
  m[a][b] = s;
  m[b][a] = -s;
  m[b][b] = c;
  return m;
}

void apply_sky(const SkySpec& k, renderer::SceneDesc& desc) {
  renderer::Sky& sky = desc.sky;
  sky.type = k.type;
  if (k.zenith) sky.zenith = glm::vec3(*k.zenith);
  if (k.horizon) sky.horizon = glm::vec3(*k.horizon);
  if (k.ground) sky.ground = glm::vec3(*k.ground);
  sky.constant = glm::vec3(k.color);
  sky.intensity = static_cast<float>(k.intensity);
  if (k.type == renderer::Sky::Type::kEnvironment) {
    try {
      sky.environment = std::make_shared<const renderer::Texture>(
          renderer::Texture::load(k.file.string(), renderer::Wrap::kRepeat, renderer::Wrap::kClamp));
    } catch (const renderer::Error& e) {
      throw InputError(k.file.string(), "", std::string("cannot use as environment map: ") + e.what());
    }
  }
  if (!k.sun) desc.sun.irradiance = glm::vec3(0.0f);
}

renderer::SceneDesc load_geometry(const SceneRef& ref, std::vector<GltfCamera>* cameras, std::vector<std::string>* warnings,
                                  SceneAnimator* animator) {
  if (ref.files.empty()) return builtin_scene(ref.builtin);
  renderer::SceneDesc desc;
  for (const GltfFile& f : ref.files) {
    GltfOptions opt;
    opt.scene = f.scene;
    opt.point_size_px = static_cast<float>(ref.point_size_px);
    opt.line_width_px = static_cast<float>(ref.line_width_px);
    opt.animation = f.animation.value_or(ref.animation);
    const glm::dvec3 r = glm::radians(f.rotate_deg);
    opt.transform = glm::translate(glm::dmat4(1.0), f.translate) * axis_rotation(2, r.z) * axis_rotation(1, r.y) * axis_rotation(0, r.x) *
                    glm::scale(glm::dmat4(1.0), glm::dvec3(f.scale));
    if (f.builtin) {
      // A built-in scene placed like a file: positions by the transform, normals by its inverse transpose.
      renderer::SceneDesc b = builtin_scene(*f.builtin);
      const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(opt.transform)));
      for (renderer::Mesh& m : b.meshes) {
        for (glm::vec3& p : m.positions) p = glm::vec3(opt.transform * glm::dvec4(glm::dvec3(p), 1.0));
        for (glm::vec3& n : m.normals) n = glm::vec3(glm::normalize(nm * glm::dvec3(n)));
      }
      append_scene(desc, std::move(b));
      continue;
    }
    GltfScene g = load_gltf(f.path, opt);
    if (animator) {
      animator->add_file(std::move(g.motion), g.cameras, static_cast<std::uint32_t>(desc.meshes.size()),
                         static_cast<std::uint32_t>(desc.instances.size()), static_cast<std::uint32_t>(desc.lights.size()));
    }
    append_scene(desc, std::move(g.desc));
    if (cameras) cameras->insert(cameras->end(), g.cameras.begin(), g.cameras.end());
    if (warnings) {
      for (const std::string& w : g.warnings) warnings->push_back(f.path.string() + ": " + w);
    }
  }
  // Files with their own lights replace the default sun (the sky stays as ambient light).
  if (!desc.lights.empty()) desc.sun.irradiance = glm::vec3(0.0f);
  return desc;
}

}  // namespace

renderer::SceneDesc load_scene(const SceneRef& ref, std::vector<GltfCamera>* cameras, std::vector<std::string>* warnings,
                               SceneAnimator* animator) {
  renderer::SceneDesc desc = load_geometry(ref, cameras, warnings, animator);
  if (ref.sky) apply_sky(*ref.sky, desc);
  if (animator) {
    animator->set_rest_lights(desc.lights);
    animator->mark_dynamic(desc);
  }
  return desc;
}

void use_scene_camera(Shot& shot, const std::vector<GltfCamera>& cameras, const SceneAnimator* animator) {
  if (!shot.scene.use_camera) return;
  const std::string& name = *shot.scene.use_camera;
  std::string names;
  for (const GltfCamera& c : cameras) {
    names += (names.empty() ? "" : ", ") + c.name;
    if (c.name != name) continue;
    animation::RigSpec& r = shot.camera;
    r.path = animation::PathSpec{};
    r.path.type = animation::PathType::kLinear;
    r.path.points = {c.position};
    if (r.lens.focus_on_target) {
      throw InputError(shot.source, "/camera/lens/focus_distance", "\"target\" follows the shot's focus target, which scene.use_camera replaces; give the focus distance in metres");
    }
    r.look = animation::LookSpec{};
    r.look.mode = animation::LookSpec::Mode::kKeys;
    r.look.key_times = {0.0};
    r.look.quaternions = {c.orientation};
    r.fov_y_rad = c.yfov_rad;
    r.ortho_height = c.perspective ? 0.0 : 2.0 * c.ymag;  // glTF ymag is the half height
    r.fov_keys.clear();
    r.roll_keys.clear();
    r.samples.reset();
    if (animator && animator->camera_animated(name)) {
      animation::RigSpec::Samples samples;
      for (int f = 0; f < shot.frame_count(); ++f) {
        const double t = shot.frame_time(f);
        const std::optional<GltfCamera> at = animator->camera(name, t);
        samples.times.push_back(t);
        samples.positions.push_back(at->position);
        samples.orientations.push_back(at->orientation);
      }
      r.samples = std::move(samples);
    }
    return;
  }
  throw InputError(shot.source, "/scene/use_camera", "no camera node named \"" + name + "\"; the scene has: " + (names.empty() ? "none" : names));
}

renderer::Camera pose_camera(const animation::Pose& pose, int width, int height) {
  if (pose.ortho_height > 0.0) return renderer::Camera::orthographic(pose.position, pose.orientation, pose.ortho_height, width, height);
  renderer::Camera c(pose.position, pose.orientation, pose.fov_y_rad, width, height);
  c.set_lens(pose.aperture_radius, pose.focus_distance);
  return c;
}

renderer::Camera shot_camera(const Shot& shot, const animation::Pose& pose) {
  return pose_camera(pose, shot.output.width, shot.output.height);
}

std::function<renderer::Camera(float)> shutter_camera(const Shot& shot, const animation::CameraRig& rig, int frame, int width, int height) {
  if (!shot.motion_blur()) return {};
  const double open = shot.shutter_time(frame, 0.0), close = shot.shutter_time(frame, 1.0);
  return [&rig, open, close, width, height](float s) { return pose_camera(rig.pose(open + static_cast<double>(s) * (close - open)), width, height); };
}

std::vector<std::string> parse_aov_names(const std::vector<std::string>& names, const std::string& file, const std::string& where) {
  static const std::vector<std::string> kNames = {"depth", "normal", "albedo", "id"};
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(kNames.begin(), kNames.end(), n) == kNames.end()) {
      throw InputError(file, where, "unknown AOV \"" + n + "\"; expected some of depth, normal, albedo, id");
    }
    if (std::find(out.begin(), out.end(), n) != out.end()) throw InputError(file, where, "AOV \"" + n + "\" given twice");
    out.push_back(n);
  }
  return out;
}

Shot model_shot(const std::filesystem::path& model, const glm::dvec3& lo, const glm::dvec3& hi) {
  Shot s;
  s.source = model.string();
  GltfFile file;
  file.path = model;
  s.scene.files.push_back(file);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * glm::length(hi - lo), 1e-6);
  const double fov = 40.0 * kDegToRad;
  // Fit the bounding sphere in the smaller (vertical) field of view, with a margin.
  const double distance = 1.15 * radius / portable::sin(0.5 * fov);
  const double elevation = 20.0 * kDegToRad;
  animation::RigSpec& c = s.camera;
  c.path.type = animation::PathType::kCatmullRom;
  c.path.closed = true;
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * constants::kPi * k / 12.0;
    c.path.points.push_back(centre + distance * glm::dvec3(portable::cos(elevation) * portable::sin(a), portable::sin(elevation),
                                                           portable::cos(elevation) * portable::cos(a)));
  }
  c.timing = animation::TimingSpec::eased(6.0, animation::Ease::kLinear);
  c.look.mode = animation::LookSpec::Mode::kFocus;
  c.look.target = centre;
  c.fov_y_rad = fov;
  s.output.dir = std::filesystem::path("out") / model.stem();
  s.duration = animation::CameraRig(s.camera).duration();
  return s;
}

}  // namespace scenes
