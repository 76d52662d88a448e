#include "scenes/shot.h"

#include "scenes/builtin_scenes.h"
#include "scenes/json_reader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace scenes {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Keys that docs/shot-format.md defines but this version cannot honour yet: an explicit error
// instead of a silent ignore or a misleading "unknown key".
void reject_unsupported(const JsonObject& o, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    if (o.has(k)) o.fail(k, std::string("'") + k + "' is defined by the shot format but not supported by this version of flythrough");
  }
}

[[noreturn]] void unsupported_value(const JsonObject& o, const std::string& key, const std::string& value,
                                    const std::string& supported) {
  o.fail(key, "\"" + value + "\" is defined by the shot format but not supported by this version of flythrough; "
              "supported: " + supported);
}

SceneRef parse_scene(const JsonObject& o) {
  reject_unsupported(o, {"gltf", "files", "animation", "use_camera"});
  SceneRef s;
  s.builtin = o.string("builtin");
  const auto names = builtin_scene_names();
  if (std::find(names.begin(), names.end(), s.builtin) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
    o.fail("builtin", "unknown built-in scene \"" + s.builtin + "\"; expected one of " + list);
  }
  o.finish();
  return s;
}

animation::PathSpec parse_path(const JsonObject& o) {
  animation::PathSpec p;
  const std::string type = o.string("type", "catmull-rom");
  if (type == "linear") {
    p.type = animation::PathType::kLinear;
  } else if (type == "catmull-rom") {
    p.type = animation::PathType::kCatmullRom;
    p.alpha = o.number("alpha", 0.5);
    if (p.alpha < 0.0 || p.alpha > 1.0) o.fail("alpha", "expected a number in [0, 1] (0 uniform, 0.5 centripetal, 1 chordal)");
  } else if (type == "kochanek-bartels" || type == "bspline" || type == "bezier") {
    unsupported_value(o, "type", type, "\"linear\", \"catmull-rom\"");
  } else {
    o.fail("type", "expected one of \"linear\", \"catmull-rom\", \"kochanek-bartels\", \"bspline\", \"bezier\", got \"" + type + "\"");
  }
  reject_unsupported(o, {"tcb", "interpolate"});
  p.points = o.vec3_list("points", 2);
  p.closed = o.boolean("closed", false);
  o.finish();
  return p;
}

animation::TimingSpec parse_timing(const JsonObject& o) {
  reject_unsupported(o, {"key_times", "speed"});
  animation::TimingSpec t;
  t.duration = o.number("duration");
  if (!(t.duration > 0.0)) o.fail("duration", "expected a duration in seconds > 0");
  const std::string ease = o.choice("ease", {"linear", "sine", "parabolic"}, "linear");
  t.ease = ease == "sine" ? animation::Ease::kSine : ease == "parabolic" ? animation::Ease::kParabolic : animation::Ease::kLinear;
  t.ease_in = o.number("ease_in", 0.0);
  t.ease_out = o.number("ease_out", 0.0);
  if (t.ease_in < 0.0) o.fail("ease_in", "expected seconds >= 0");
  if (t.ease_out < 0.0) o.fail("ease_out", "expected seconds >= 0");
  if (t.ease_in + t.ease_out > t.duration) o.fail("ease_out", "expected ease_in + ease_out <= duration");
  o.finish();
  return t;
}

animation::LookSpec parse_look(const JsonObject& o) {
  animation::LookSpec l;
  const std::string mode = o.string("mode");
  if (mode == "focus") {
    reject_unsupported(o, {"target_path"});
    l.mode = animation::LookSpec::Mode::kFocus;
    l.target = o.vec3("target");
  } else if (mode == "tangent") {
    l.mode = animation::LookSpec::Mode::kTangent;
  } else if (mode == "secant" || mode == "keys") {
    unsupported_value(o, "mode", mode, "\"focus\", \"tangent\"");
  } else {
    o.fail("mode", "expected one of \"focus\", \"secant\", \"tangent\", \"keys\", got \"" + mode + "\"");
  }
  o.finish();
  return l;
}

animation::UpSpec parse_up(const JsonObject& o) {
  animation::UpSpec u;
  const std::string mode = o.string("mode", "world");
  if (mode == "curve" || mode == "frenet" || mode == "rmf") unsupported_value(o, "mode", mode, "\"world\"");
  if (mode != "world") o.fail("mode", "expected one of \"world\", \"curve\", \"frenet\", \"rmf\", got \"" + mode + "\"");
  u.vector = o.vec3("vector", {0.0, 1.0, 0.0});
  if (!(glm::length(u.vector) > 0.0)) o.fail("vector", "expected a non-zero vector");
  u.vector = glm::normalize(u.vector);
  o.finish();
  return u;
}

animation::RigSpec parse_camera(const JsonObject& o) {
  reject_unsupported(o, {"roll_deg"});
  animation::RigSpec r;
  r.path = parse_path(o.object("path"));
  r.timing = parse_timing(o.object("timing"));
  if (auto look = o.optional_object("look")) r.look = parse_look(*look);
  if (auto up = o.optional_object("up")) r.up = parse_up(*up);
  const double fov = o.number("fov_y", 50.0);
  if (!(fov > 0.0 && fov < 180.0)) o.fail("fov_y", "expected a vertical field of view in degrees in (0, 180)");
  r.fov_y_rad = fov * kDegToRad;
  o.finish();
  return r;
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
  if (out.integrator == "preview" || out.integrator == "path") {
    unsupported_value(o, "integrator", out.integrator, "\"direct\"");
  } else if (out.integrator != "direct") {
    o.fail("integrator", "expected one of \"preview\", \"direct\", \"path\", got \"" + out.integrator + "\"");
  }
  out.frames = o.int_pair("frames");
  if (out.frames && out.frames->first > out.frames->second) o.fail("frames", "expected [first, last] with first <= last");
  if (o.has("aovs")) {
    const nlohmann::json& a = o.raw("aovs");
    if (!a.is_array()) o.fail("aovs", "expected an array of AOV names");
    if (!a.empty()) {
      o.fail("aovs", "AOVs (depth, normal, albedo, id) are defined by the shot format but not supported by this "
                     "version of flythrough; expected []");
    }
  }
  o.finish();
  return out;
}

}  // namespace

int Shot::frame_count() const {
  const double n = std::ceil(camera.timing.duration * output.fps - 1e-9);
  return std::max(1, static_cast<int>(n));
}
int Shot::first_frame() const { return output.frames ? output.frames->first : 0; }
int Shot::last_frame() const { return output.frames ? output.frames->second : frame_count() - 1; }

Shot parse_shot(const std::string& text, const std::string& file, const std::filesystem::path& base_dir) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset of the error; turn it into line:column for humans.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw InputError(file, "line " + std::to_string(line) + ", column " + std::to_string(col),
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  }
  const JsonObject root(doc, "", file);
  Shot shot;
  shot.source = file;
  shot.scene = parse_scene(root.object("scene"));
  shot.camera = parse_camera(root.object("camera"));
  if (auto out = root.optional_object("output")) shot.output = parse_output(*out, base_dir);
  else shot.output.dir = base_dir / shot.output.dir;
  reject_unsupported(root, {"deform"});
  root.finish();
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
  c.timing = {.duration = 4.0, .ease = animation::Ease::kSine, .ease_in = 1.0, .ease_out = 1.0};
  c.look = {.mode = animation::LookSpec::Mode::kFocus, .target = {0.0, kCityDomeY, 0.0}};
  c.up = {.vector = {0.0, 1.0, 0.0}};
  c.fov_y_rad = 55.0 * kDegToRad;
  s.output = OutputSpec{};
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

}  // namespace scenes
