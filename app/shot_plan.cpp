#include "app/shot_plan.h"

#include "renderer/integrator.h"
#include "report/plan_view.h"
#include "scenes/framing_variant.h"

#include <glm/common.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace app {
namespace {

struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  bool empty() const { return !(lo.x <= hi.x); }
};

// World bounds of everything drawn (scenes::scene_bounds), as a Box.
Box scene_box(const renderer::SceneDesc& desc) {
  Box b;
  if (const auto bounds = scenes::scene_bounds(desc)) b.add(bounds->first), b.add(bounds->second);
  return b;
}

report::PlanAxis axis_named(const std::string& name) {
  if (name == "front") return report::PlanAxis::kFront;
  if (name == "side") return report::PlanAxis::kSide;
  return report::PlanAxis::kTop;
}

// What the view aims at or the path moves around, sampled like the path: the focus target, each
// composed subject, or a toric path's two subjects (a fixed one as one point).
std::vector<std::vector<glm::dvec3>> targets(const animation::CameraRig& rig, double t0, double t1, int samples) {
  const animation::LookSpec& look = rig.spec().look;
  std::vector<std::vector<glm::dvec3>> out;
  auto sample = [&](auto&& at, bool moving) {
    out.emplace_back();
    for (int i = 0; i <= (moving ? samples : 0); ++i) out.back().push_back(at(t0 + (t1 - t0) * i / samples));
  };
  if (look.mode == animation::LookSpec::Mode::kFocus) sample([&](double t) { return *rig.look_point(t); }, look.target_path.has_value());
  for (std::size_t k = 0; k < rig.subject_count(); ++k) {
    sample([&](double t) { return rig.subject_at(k, t); }, look.subjects[k].path.has_value());
  }
  if (const animation::ToricMotion* toric = rig.toric(); toric && rig.subject_count() < 2) {
    for (int k = 0; k < 2; ++k) sample([&](double t) { return toric->subject(k, t); }, rig.spec().toric->paths[k].has_value());
  }
  return out;
}

// The overlay of the shot's frames first..last: the path (sampled 8 times a frame, flagged
// where its frame is), a dot a second, view glyphs every `every` frames, the targets, look-ahead
// and up points, the path's key points (none for a toric path).

report::PlanOverlay make_overlay(const scenes::Shot& shot, const animation::CameraRig& rig, const PathCheck& check, int every) {
  report::PlanOverlay o;
  const int first = shot.first_frame(), last = shot.last_frame();
  const double t0 = shot.frame_time(first), t1 = shot.frame_time(last);
  const int samples = std::max(8 * (last - first), 1);
  for (int i = 0; i <= samples; ++i) {
    const double t = t0 + (t1 - t0) * i / samples;
    const int f = std::clamp(static_cast<int>(std::floor(t * shot.output.fps)), first, last);
    o.path.push_back({rig.pose(t).position, check.frames[static_cast<std::size_t>(f - first)].flagged()});
    if (const auto up = rig.up_point(t)) o.up_curve.push_back(*up);
  }
  o.targets = targets(rig, t0, t1, samples);
  for (int s = static_cast<int>(std::ceil(t0)); s <= t1; ++s) o.ticks.push_back({rig.pose(s).position, std::to_string(s) + " s"});
  o.frustum_every = every;
  const double aspect = static_cast<double>(shot.output.width) / shot.output.height;
  for (int f = first; f <= last; f += every) {
    const animation::Pose p = rig.pose(shot.frame_time(f));
    o.frusta.push_back({p.position, p.orientation, p.fov_y_rad, aspect, p.ortho_height, check.frames[static_cast<std::size_t>(f - first)].flagged()});
    if (rig.spec().look.mode == animation::LookSpec::Mode::kSecant) o.look_points.push_back(*rig.look_point(p.time));
  }
  if (!rig.spec().samples)
    for (std::size_t k = 0; k < rig.spec().path.points.size(); ++k) o.keys.push_back({rig.spec().path.points[k], static_cast<int>(k)});
  return o;
}

// What the plan frames: the path and what steers it, and the scene within half a path-size of
// it on each side, at least 10 m (so a ground plane kilometres wide does not shrink the path
// to a speck).
Box framed_box(const report::PlanOverlay& o, const Box& scene) {
  Box b;
  for (const auto& s : o.path) b.add(s.position);
  for (const auto& target : o.targets)
    for (const glm::dvec3& p : target) b.add(p);
  for (const glm::dvec3& p : o.up_curve) b.add(p);
  for (const auto& k : o.keys) b.add(k.position);
  if (scene.empty()) return b;
  const glm::dvec3 grow = glm::max(0.5 * (b.hi - b.lo), glm::dvec3(10.0));
  Box out = b;
  out.add(glm::clamp(scene.lo, b.lo - grow, b.hi + grow));
  out.add(glm::clamp(scene.hi, b.lo - grow, b.hi + grow));
  return out;
}

// Preview shading, darkened with depth along the view so that higher ground reads brighter
// from above (or nearer, from the front or side).
renderer::Image background(const renderer::RayScene& scene, const renderer::Camera& camera, int frame) {
  renderer::RenderSettings s;
  s.integrator = renderer::Integrator::kPreview;
  s.spp = 4;
  s.frame = static_cast<std::uint32_t>(frame);
  s.aovs.depth = true;
  renderer::Image img = renderer::render_frame(scene, camera, s);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float d : img.depth)
    if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
  for (std::size_t i = 0; i < img.pixels.size() && hi > lo; ++i) {
    if (std::isfinite(img.depth[i])) img.pixels[i] *= glm::vec4(glm::vec3(1.0f - 0.6f * (img.depth[i] - lo) / (hi - lo)), 1.0f);
  }
  return img;
}

std::vector<std::string> summary(const scenes::Shot& shot, const animation::CameraRig& rig, const PathCheck& check, const PlanSettings& settings) {
  char line[512];
  std::vector<std::string> out;
  const std::string label = settings.label.empty() ? shot.source : settings.label;
  std::snprintf(line, sizeof line, "%s view of %s: frames %d-%d, path %.1f m over %.2f s", settings.view.c_str(), label.c_str(),
                shot.first_frame(), shot.last_frame(), rig.path_length(), rig.duration());
  out.emplace_back(line);
  if (check.min_frame >= 0) {
    std::snprintf(line, sizeof line, "minimum clearance %.2f m at frame %d (t = %.3f s)", static_cast<double>(check.min_clearance), check.min_frame,
                  shot.frame_time(check.min_frame));
  } else {
    std::snprintf(line, sizeof line, "minimum clearance: no surface outside which the camera stays");
  }
  out.emplace_back(line);
  out.push_back(check.any_flagged() ? "inside or passing through geometry: frames " + check.flagged_ranges() : "the path stays clear of geometry");
  return out;
}

}  // namespace

ShotPlan write_shot_plan(const std::filesystem::path& out, const scenes::Shot& shot, const animation::CameraRig& rig, renderer::RayScene& scene,
                         const scenes::SceneAnimator& animator, const PlanSettings& settings) {
  ShotPlan plan;
  plan.check = check_path(rig, shot, shot.first_frame(), shot.last_frame(), scene, animator);
  // The background shows the scene at the first frame.
  if (animator.animated()) animator.apply(shot.frame_time(shot.first_frame()), scene);
  const Box scene_bounds = scene_box(scene.desc());
  const int frames = shot.last_frame() - shot.first_frame() + 1;
  const int every = settings.every > 0 ? settings.every : std::max(1, (frames + 23) / 24);
  report::PlanOverlay overlay = make_overlay(shot, rig, plan.check, every);
  const Box framed = framed_box(overlay, scene_bounds);
  const report::PlanView view(axis_named(settings.view), framed.lo, framed.hi, settings.size.first, settings.size.second);
  overlay.title = plan.lines = summary(shot, rig, plan.check, settings);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  const Box sb = scene_bounds.empty() ? framed : scene_bounds;
  report::write_plan(out, background(scene, view.camera(sb.lo, sb.hi), shot.first_frame()), view, overlay);
  return plan;
}

}  // namespace app
