#include "scenes/framing_variant.h"

#include "scenes/error.h"

#include <glm/common.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

namespace scenes {
namespace {

const char* const kSyntax =
    "expected VIEW[:PARAM][+UP] with VIEW one of shot, focus, secant[:METRES], tangent, compose[:X/Y] and UP one of "
    "world, curve, frenet, rmf, shot";

[[noreturn]] void fail(const std::string& variant, const std::string& message) {
  throw InputError("--framing", variant, message);
}

// The screen position of compose:X/Y, each in [-1, 1].
glm::dvec2 parse_screen_param(const std::string& variant, const std::string& param) {
  const std::size_t slash = param.find('/');
  const std::string xs = param.substr(0, slash), ys = slash == std::string::npos ? "" : param.substr(slash + 1);
  char* xe = nullptr;
  char* ye = nullptr;
  const double x = std::strtod(xs.c_str(), &xe), y = std::strtod(ys.c_str(), &ye);
  if (xs.empty() || ys.empty() || xe != xs.c_str() + xs.size() || ye != ys.c_str() + ys.size() || !(std::abs(x) <= 1.0) || !(std::abs(y) <= 1.0)) {
    fail(variant, "expected compose:X/Y with X and Y in [-1, 1] (normalised screen coordinates, x right, y up), got \"" + param + "\"");
  }
  return {x, y};
}

// compose[:X/Y]: without X/Y, the shot's own composition when its look is compose; else one
// subject at X/Y (default the upper left thirds point, -1/3, 1/3): the shot's first composed
// subject, or its focus target, else the scene's centre.
void compose_variant(const std::string& text, const std::optional<std::string>& param, const animation::RigSpec& rig, FramingVariant& v) {
  using Look = animation::LookSpec::Mode;
  const std::optional<glm::dvec2> at = param ? std::optional(parse_screen_param(text, *param)) : std::nullopt;
  if (!rig.roll_keys.empty()) fail(text, "the shot has roll keys (camera.roll_deg), and compose decides the roll; compare it without them");
  if (rig.look.mode == Look::kCompose && !at) {
    v.look = rig.look;
    return;
  }
  v.look = animation::LookSpec{};
  v.look.mode = Look::kCompose;
  animation::Subject subject;
  const glm::dvec2 s = at ? *at : glm::dvec2(-1.0 / 3.0, 1.0 / 3.0);
  subject.screen_keys = {glm::dvec3(0.0, s.x, s.y)};
  if (rig.look.mode == Look::kCompose) {
    subject.point = rig.look.subjects[0].point;
    subject.path = rig.look.subjects[0].path;
    v.look.fov_range = rig.look.fov_range;
  } else if (rig.look.mode == Look::kFocus) {
    subject.point = rig.look.target;
    subject.path = rig.look.target_path;
  } else {
    v.needs_scene_centre = true;
  }
  v.look.subjects = {subject};
}

}  // namespace

FramingVariant parse_framing_variant(const std::string& text, const Shot& shot) {
  using Look = animation::LookSpec::Mode;
  using Up = animation::UpSpec::Mode;
  const animation::RigSpec& rig = shot.camera;
  FramingVariant v;
  v.name = text;
  v.look = rig.look;
  v.up = rig.up;
  if (text.empty()) fail(text, std::string("empty variant; ") + kSyntax);

  const std::size_t plus = text.find('+');
  const std::string head = text.substr(0, plus);
  const std::optional<std::string> up = plus == std::string::npos ? std::nullopt : std::optional(text.substr(plus + 1));
  const std::size_t colon = head.find(':');
  const std::string view = head.substr(0, colon);
  const std::optional<std::string> param = colon == std::string::npos ? std::nullopt : std::optional(head.substr(colon + 1));

  if (view == "shot" || view == "focus" || view == "tangent") {
    if (param) fail(text, "'" + view + "' takes no parameter; only secant (secant:METRES) and compose (compose:X/Y) do");
  }
  if (view == "shot") {
    // The shot's own look, as parsed and validated with the shot.
  } else if (view == "focus") {
    v.look = animation::LookSpec{};
    v.look.mode = Look::kFocus;
    if (rig.look.mode == Look::kFocus) {
      v.look.target = rig.look.target;
      v.look.target_path = rig.look.target_path;
    } else if (rig.look.mode == Look::kCompose) {
      v.look.target = rig.look.subjects[0].point;  // the shot's first subject, centred
      v.look.target_path = rig.look.subjects[0].path;
    } else {
      v.needs_scene_centre = true;
    }
  } else if (view == "secant") {
    if (rig.toric) fail(text, "secant looks ahead by arc length along a curve, and this shot's path is toric; compare focus, tangent or compose");
    v.look = animation::LookSpec{};
    v.look.mode = Look::kSecant;
    if (param) {
      char* end = nullptr;
      const double ahead = std::strtod(param->c_str(), &end);
      if (param->empty() || end != param->c_str() + param->size() || !std::isfinite(ahead) || !(ahead > 0.0)) {
        fail(text, "expected secant:METRES with METRES > 0 (metres of arc length to look ahead), got \"" + *param + "\"");
      }
      v.look.ahead = ahead;
    } else if (rig.look.mode == Look::kSecant) {
      v.look.ahead = rig.look.ahead;
    } else {
      v.look.ahead = 0.05 * animation::CameraRig(rig).path_length();
      if (!(v.look.ahead > 0.0)) v.look.ahead = 1.0;
    }
  } else if (view == "tangent") {
    v.look = animation::LookSpec{};
    v.look.mode = Look::kTangent;
  } else if (view == "compose") {
    compose_variant(text, param, rig, v);
  } else if (view == "world" || view == "curve" || view == "up-curve" || view == "frenet" || view == "rmf") {
    fail(text, "'" + view + "' is an up mode; name a view first, e.g. tangent+" + view + " (" + kSyntax + ")");
  } else {
    fail(text, "unknown view '" + view + "'; " + kSyntax);
  }

  if (up) {
    if (v.look.mode == Look::kKeys) {
      fail(text, "the shot's look is keyed orientations, which ignore the up; give a view (focus, secant, tangent) to "
                 "compare up modes");
    }
    if (*up == "shot") {
      v.up = rig.up;
    } else if (*up == "world" || *up == "frenet" || *up == "rmf") {
      v.up = animation::UpSpec{};
      v.up.vector = rig.up.vector;
      v.up.mode = *up == "world" ? Up::kWorld : *up == "frenet" ? Up::kFrenet : Up::kRmf;
      if (rig.toric && v.up.mode != Up::kWorld) fail(text, "'" + *up + "' needs a curve's derivatives, and this shot's path is toric; use world or curve");
    } else if (*up == "curve" || *up == "up-curve") {
      if (!(rig.up.mode == Up::kCurve && rig.up.path)) {
        fail(text, "'" + *up + "' needs the shot's up curve (camera.up {\"mode\": \"curve\", \"path\": ...}); this shot has none");
      }
      v.up = rig.up;
    } else {
      fail(text, "unknown up '" + *up + "'; " + kSyntax);
    }
  }
  return v;
}

std::vector<FramingVariant> parse_framing_list(const std::string& list, const Shot& shot) {
  std::vector<FramingVariant> out;
  std::set<std::string> names, stems;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw InputError("--framing", "", std::string("empty entry in \"") + list + "\"; " + kSyntax);
    if (!names.insert(item).second) fail(item, "listed twice");
    if (!stems.insert(variant_file_stem(item)).second) {
      fail(item, "gives the same file name (" + variant_file_stem(item) + ") as an earlier variant");
    }
    out.push_back(parse_framing_variant(item, shot));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<std::pair<glm::dvec3, glm::dvec3>> scene_bounds(const renderer::SceneDesc& desc) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  glm::dvec3 lo(kInf), hi(-kInf);
  auto add = [&](const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  for (const renderer::Mesh& m : desc.meshes) {
    if (m.prototype) continue;
    for (const glm::vec3& p : m.positions) add(glm::dvec3(p));
  }
  for (const renderer::Instance& inst : desc.instances) {
    if (inst.mesh >= desc.meshes.size()) continue;
    for (const glm::vec3& p : desc.meshes[inst.mesh].positions) add(glm::dvec3(inst.transform * glm::vec4(p, 1.0f)));
  }
  if (!(lo.x <= hi.x)) return std::nullopt;
  return std::pair{lo, hi};
}

glm::dvec3 scene_centre(const renderer::SceneDesc& desc) {
  const auto b = scene_bounds(desc);
  return b ? 0.5 * (b->first + b->second) : glm::dvec3(0.0);
}

std::string variant_file_stem(const std::string& name) {
  std::string s = name;
  for (char& c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return s;
}

}  // namespace scenes
