// flythrough compare: framing variants of one shot side by side — a labelled contact sheet
// (variants x times), metrics per variant (CSV, JSON, a table on stdout), a plot of angular
// speed and roll over time, and each variant's poses. Path, timing, scene and output settings
// are the shot's; each variant replaces camera.look / camera.up only.
#include "animation/camera_rig.h"
#include "animation/framing_metrics.h"
#include "app/commands.h"
#include "app/pose_table.h"
#include "app/progress.h"
#include "renderer/atomic_file.h"
#include "renderer/camera.h"
#include "renderer/contact_sheet.h"
#include "renderer/error.h"
#include "renderer/integrator.h"
#include "renderer/plot.h"
#include "renderer/ray_scene.h"
#include "scenes/framing_variant.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace app {
namespace {

namespace fs = std::filesystem;

struct VariantResult {
  scenes::FramingVariant variant;
  std::string poses_file;
  animation::FramingAnalysis analysis;
};

// The CSV columns, in the order the README documents.
const char* const kMetricColumns =
    "variant,mean_ang_speed_deg_s,max_ang_speed_deg_s,max_ang_accel_deg_s2,rms_jerk_deg_s3,mean_roll_deg,max_roll_deg,"
    "flips,max_target_offset_px,mean_travel_angle_deg,max_travel_angle_deg,mean_rot_speed_deg_s,max_rot_speed_deg_s\n";

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void write_text(const fs::path& path, const std::string& text) {
  renderer::write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw renderer::Error(path.string() + ": cannot write");
  });
}

void write_poses(const fs::path& path, const animation::CameraRig& rig, const scenes::Shot& shot) {
  renderer::write_atomically(path, [&](const fs::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw renderer::Error(path.string() + ": cannot open for writing");
    std::fputs(kPoseCsvHeader, f);
    for (int frame = shot.first_frame(); frame <= shot.last_frame(); ++frame) {
      write_pose_csv_row(f, frame, rig.pose(shot.frame_time(frame)));
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) throw renderer::Error(path.string() + ": cannot write");
  });
}

std::string metrics_csv(const std::vector<VariantResult>& results) {
  std::string s = kMetricColumns;
  for (const VariantResult& r : results) {
    const animation::FramingMetrics& m = r.analysis.metrics;
    s += r.variant.name;
    for (double v : {m.mean_ang_speed_deg_s, m.max_ang_speed_deg_s, m.max_ang_accel_deg_s2, m.rms_jerk_deg_s3,
                     m.mean_roll_deg, m.max_roll_deg}) {
      s += ',';
      s += number(v);
    }
    s += ',';
    s += std::to_string(m.flips);
    s += ',';
    if (m.max_target_offset_px) s += number(*m.max_target_offset_px);
    for (double v : {m.mean_travel_angle_deg, m.max_travel_angle_deg, m.mean_rot_speed_deg_s, m.max_rot_speed_deg_s}) {
      s += ',';
      s += number(v);
    }
    s += '\n';
  }
  return s;
}

// The roll series for plotting: a gap where it wraps around +-180 degrees (a jump of more than
// 180 degrees between samples is the same attitude seen from the other side of the wrap).
renderer::PlotSeries roll_series(const std::string& name, const std::vector<double>& t, const std::vector<double>& roll) {
  renderer::PlotSeries s{name, {}, {}};
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && std::abs(roll[i] - roll[i - 1]) > 180.0) {
      s.x.push_back(0.5 * (t[i - 1] + t[i]));
      s.y.push_back(std::nan(""));
    }
    s.x.push_back(t[i]);
    s.y.push_back(roll[i]);
  }
  return s;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void print_table(const std::vector<VariantResult>& results) {
  std::size_t w = 7;
  for (const VariantResult& r : results) w = std::max(w, r.variant.name.size());
  const int wi = static_cast<int>(w);
  std::printf("%-*s  %21s  %10s  %10s  %13s  %5s  %9s  %13s\n", wi, "", "view speed (deg/s)", "accel", "jerk rms",
              "roll (deg)", "", "target", "travel (deg)");
  std::printf("%-*s  %10s %10s  %10s  %10s  %6s %6s  %5s  %9s  %6s %6s\n", wi, "variant", "mean", "max", "deg/s^2",
              "deg/s^3", "mean", "max", "flips", "px max", "mean", "max");
  for (const VariantResult& r : results) {
    const animation::FramingMetrics& m = r.analysis.metrics;
    char target[32] = "-";
    if (m.max_target_offset_px) std::snprintf(target, sizeof target, "%.3g", *m.max_target_offset_px);
    std::printf("%-*s  %10.3f %10.3f  %10.4g  %10.4g  %6.2f %6.2f  %5d  %9s  %6.2f %6.2f\n", wi, r.variant.name.c_str(),
                m.mean_ang_speed_deg_s, m.max_ang_speed_deg_s, m.max_ang_accel_deg_s2, m.rms_jerk_deg_s3, m.mean_roll_deg,
                m.max_roll_deg, m.flips, target, m.mean_travel_angle_deg, m.max_travel_angle_deg);
  }
}

}  // namespace

int run_compare(const CompareOptions& opt) {
  embree_device_config(0, opt.device);  // a bad --embree-config is an input error before anything loads
  const bool model = opt.shot && scenes::is_gltf_file(*opt.shot);
  std::optional<renderer::SceneDesc> loaded;
  scenes::SceneAnimator animator;
  scenes::Shot shot;
  if (model) {
    // A model file: the same once-around flight `render MODEL` makes.
    scenes::GltfScene g = scenes::load_gltf(*opt.shot);
    for (const std::string& w : g.warnings) std::fprintf(stderr, "flythrough: warning: %s: %s\n", opt.shot->c_str(), w.c_str());
    shot = scenes::model_shot(*opt.shot, g.bounds_min, g.bounds_max);
    animator = scenes::SceneAnimator(g.desc, g.motion, g.cameras);
    animator.mark_dynamic(g.desc);
    loaded = std::move(g.desc);
  } else {
    shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
  }
  // The variants are checked before the scene is loaded, unless the camera comes from the scene.
  auto load = [&] {
    std::vector<scenes::GltfCamera> cameras;
    std::vector<std::string> warnings;
    loaded = scenes::load_scene(shot.scene, &cameras, &warnings, &animator);
    if (!shot.deform.empty()) {
      for (const std::string& w : animator.set_deformers(shot.deform, *loaded, shot.source)) std::fprintf(stderr, "flythrough: warning: %s\n", w.c_str());
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "flythrough: warning: %s\n", w.c_str());
    scenes::use_scene_camera(shot, cameras, &animator);
  };
  if (!model && shot.scene.use_camera) load();
  if (opt.frames) shot.output.frames = opt.frames;
  std::vector<scenes::FramingVariant> variants = scenes::parse_framing_list(opt.framing, shot);
  if (!loaded) load();
  loaded->motion_steps = shot.geometry_steps();
  const renderer::SceneDesc& desc = *loaded;
  const bool need_centre = std::any_of(variants.begin(), variants.end(), [](const auto& v) { return v.needs_scene_centre; });
  if (need_centre) {
    const glm::dvec3 centre = scenes::scene_centre(desc);
    for (scenes::FramingVariant& v : variants) {
      if (v.needs_scene_centre) v.look.target = centre;
    }
  }
  const fs::path dir = opt.out_dir ? *opt.out_dir : shot.output.dir / "compare";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw renderer::Error(dir.string() + ": cannot create output directory: " + ec.message());

  std::optional<tbb::global_control> thread_limit;
  if (opt.threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));

  // Metrics and poses per variant (cheap), before the rendering.
  const int first = shot.first_frame(), last = shot.last_frame();
  const double h = 1.0 / (animation::kMetricSamplesPerFrame * shot.output.fps);
  std::vector<VariantResult> results;
  std::vector<animation::CameraRig> rigs;
  rigs.reserve(variants.size());
  for (const scenes::FramingVariant& v : variants) {
    animation::RigSpec spec = shot.camera;
    v.apply(spec);
    rigs.emplace_back(spec);
    VariantResult r{v, "poses_" + scenes::variant_file_stem(v.name) + ".csv", {}};
    const auto samples = animation::sample_framing(rigs.back(), shot.frame_time(first), shot.frame_time(last), h);
    r.analysis = animation::analyse_framing(
        samples, {.spacing = h, .samples_per_frame = animation::kMetricSamplesPerFrame, .image_height = shot.output.height});
    write_poses(dir / r.poses_file, rigs.back(), shot);
    results.push_back(std::move(r));
  }

  // Contact sheet: one row per variant, `samples` evenly spaced frames.
  const int frame_count = last - first + 1;
  const int columns = std::min(opt.samples, frame_count);
  std::vector<int> sheet_frames;
  for (int i = 0; i < columns; ++i) {
    sheet_frames.push_back(first + (columns == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (frame_count - 1) / (columns - 1)))));
  }
  const int cell_w = opt.cell_width;
  const int cell_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(cell_w) * shot.output.height / shot.output.width)));
  std::vector<std::string> names;
  for (const auto& v : variants) names.push_back(v.name);
  const int label_w = renderer::LabelledGrid::label_width_for(names);
  renderer::LabelledGrid grid(static_cast<int>(variants.size()), columns, cell_w, cell_h, label_w);
  for (std::size_t r = 0; r < variants.size(); ++r) grid.set_row_label(static_cast<int>(r), variants[r].name);
  for (int c = 0; c < columns; ++c) {
    char label[64];
    std::snprintf(label, sizeof label, "t=%.2f s (#%d)", shot.frame_time(sheet_frames[static_cast<std::size_t>(c)]),
                  sheet_frames[static_cast<std::size_t>(c)]);
    grid.set_column_label(c, label);
  }
  renderer::RayScene scene(desc, embree_device_config(opt.threads, effective_device(opt.device, shot.output.portable)));
  const renderer::Integrator integrator = opt.integrator == "path"     ? renderer::Integrator::kPath
                                          : opt.integrator == "direct" ? renderer::Integrator::kDirect
                                                                       : renderer::Integrator::kPreview;
  const int cells = static_cast<int>(variants.size()) * columns;
  Progress progress(cells, opt.quiet, "cell");
  std::uint64_t samples = 0;
  int done = 0;
  for (std::size_t r = 0; r < variants.size(); ++r) {
    for (int c = 0; c < columns; ++c) {
      const int f = sheet_frames[static_cast<std::size_t>(c)];
      if (animator.animated()) animator.apply(shot.frame_time(f), scene, shot.step_times(f));  // the scene at the cell's time
      const animation::Pose pose = rigs[r].pose(shot.frame_time(f));
      const renderer::Camera camera = scenes::pose_camera(pose, cell_w, cell_h);
      renderer::RenderSettings settings{.integrator = integrator, .spp = opt.spp, .frame = static_cast<std::uint32_t>(f), .max_bounces = shot.output.max_bounces};
      settings.camera_at = scenes::shutter_camera(shot, rigs[r], f, cell_w, cell_h);
      const renderer::Image image = renderer::render_frame(scene, camera, settings);
      grid.set_cell(static_cast<int>(r), c, image);
      samples += static_cast<std::uint64_t>(cell_w) * static_cast<std::uint64_t>(cell_h) * static_cast<std::uint64_t>(opt.spp);
      progress.update(++done, f, samples);
    }
  }
  progress.finish();
  grid.write(dir / "contact_sheet.png");
  grid.write(dir / "contact_sheet.exr");

  // Plot: view angular speed and roll over time, one line per variant.
  renderer::PlotPanel speed{"View angular speed", "deg/s", {}}, roll{"Roll against world up (positive: banked right)", "deg", {}};
  for (const VariantResult& r : results) {
    speed.series.push_back({r.variant.name, r.analysis.time, r.analysis.view_speed_deg_s});
    roll.series.push_back(roll_series(r.variant.name, r.analysis.time, r.analysis.roll_deg));
  }
  renderer::write_plot(dir / "plot.png", {speed, roll});

  // Metrics.
  write_text(dir / "metrics.csv", metrics_csv(results));
  nlohmann::json j;
  j["shot"] = shot.source;
  j["frames"] = {first, last};
  j["fps"] = shot.output.fps;
  j["sample_rate_hz"] = animation::kMetricSamplesPerFrame * shot.output.fps;
  j["image_height_px"] = shot.output.height;
  j["contact_sheet"] = {{"png", "contact_sheet.png"},
                        {"exr", "contact_sheet.exr"},
                        {"width", grid.width()},
                        {"height", grid.height()},
                        {"rows", variants.size()},
                        {"columns", columns},
                        {"cell", {cell_w, cell_h}},
                        {"label_width", label_w},
                        {"header_height", renderer::LabelledGrid::kHeaderHeight},
                        {"gutter", renderer::LabelledGrid::kGutter},
                        {"frames", sheet_frames},
                        {"integrator", opt.integrator},
                        {"spp", opt.spp}};
  j["plot"] = "plot.png";
  nlohmann::json list = nlohmann::json::array();
  for (const VariantResult& r : results) {
    const animation::FramingMetrics& m = r.analysis.metrics;
    list.push_back({{"variant", r.variant.name},
                    {"poses", r.poses_file},
                    {"mean_ang_speed_deg_s", m.mean_ang_speed_deg_s},
                    {"max_ang_speed_deg_s", m.max_ang_speed_deg_s},
                    {"max_ang_accel_deg_s2", m.max_ang_accel_deg_s2},
                    {"rms_jerk_deg_s3", m.rms_jerk_deg_s3},
                    {"mean_roll_deg", m.mean_roll_deg},
                    {"max_roll_deg", m.max_roll_deg},
                    {"flips", m.flips},
                    {"max_target_offset_px", m.max_target_offset_px ? finite_or_null(*m.max_target_offset_px) : nlohmann::json(nullptr)},
                    {"mean_travel_angle_deg", m.mean_travel_angle_deg},
                    {"max_travel_angle_deg", m.max_travel_angle_deg},
                    {"mean_rot_speed_deg_s", m.mean_rot_speed_deg_s},
                    {"max_rot_speed_deg_s", m.max_rot_speed_deg_s}});
  }
  j["variants"] = list;
  write_text(dir / "metrics.json", j.dump(2) + "\n");

  print_table(results);
  std::printf("flythrough: compared %zu framings over frames %d-%d; wrote %s (contact_sheet.png/.exr, metrics.csv/.json, "
              "plot.png, poses_*.csv)\n",
              variants.size(), first, last, dir.string().c_str());
  return kExitOk;
}

}  // namespace app
