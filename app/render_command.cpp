// flythrough render: frames of a shot to EXR files, a contact sheet, progress on stderr.
#include "animation/camera_rig.h"
#include "app/commands.h"
#include "app/progress.h"
#include "renderer/camera.h"
#include "renderer/contact_sheet.h"
#include "renderer/error.h"
#include "renderer/exr_writer.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "scenes/builtin_scenes.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/shot.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <tuple>

namespace app {
namespace {

constexpr int kSheetFrames = 12;
constexpr int kSheetColumns = 4;
constexpr int kSheetCellWidth = 320;

// Up to kSheetFrames frame numbers spread evenly over [first, last], both ends included.
std::set<int> sheet_frames(int first, int last) {
  std::set<int> out;
  const int n = last - first + 1;
  const int k = std::min(n, kSheetFrames);
  for (int i = 0; i < k; ++i) {
    out.insert(first + (k == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (n - 1) / (k - 1)))));
  }
  return out;
}

}  // namespace

std::optional<std::pair<int, int>> parse_frame_range(const std::string& text) {
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  const int n = std::sscanf(text.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
  if (n == 1 && text.find_first_not_of("0123456789") == std::string::npos) b = a;
  else if (!(n == 3 && dash == '-')) return std::nullopt;
  if (a < 0 || b < a || text.find_first_not_of("0123456789-") != std::string::npos) return std::nullopt;
  return std::make_pair(a, b);
}

std::optional<std::pair<int, int>> parse_resolution(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return std::nullopt;
  if (w < 1 || h < 1 || w > 16384 || h > 16384) return std::nullopt;
  return std::make_pair(w, h);
}

namespace {

bool is_model(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb";
}

}  // namespace

int run_render(const RenderOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  scenes::Shot shot;
  renderer::SceneDesc desc;
  if (opt.shot && is_model(*opt.shot)) {
    // Just show me my model: load it once, frame it from its bounds.
    scenes::GltfScene g = scenes::load_gltf(*opt.shot);
    for (const std::string& w : g.warnings) std::fprintf(stderr, "flythrough: warning: %s: %s\n", opt.shot->c_str(), w.c_str());
    shot = scenes::model_shot(*opt.shot, g.bounds_min, g.bounds_max);
    desc = std::move(g.desc);
  } else {
    shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
    std::vector<scenes::GltfCamera> cameras;
    std::vector<std::string> warnings;
    desc = scenes::load_scene(shot.scene, &cameras, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "flythrough: warning: %s\n", w.c_str());
    scenes::use_scene_camera(shot, cameras);
  }
  if (opt.out_dir) shot.output.dir = *opt.out_dir;
  if (opt.frames) shot.output.frames = opt.frames;
  if (opt.resolution) std::tie(shot.output.width, shot.output.height) = *opt.resolution;
  if (opt.spp) shot.output.spp = *opt.spp;
  if (opt.fps) shot.output.fps = *opt.fps;
  if (opt.aovs) {
    std::string error;
    if (!scenes::parse_aov_names(*opt.aovs, shot.output.aovs, error)) throw scenes::InputError("--aovs", "", error);
  }
  if (opt.integrator) {
    if (*opt.integrator != "direct" && *opt.integrator != "preview" && *opt.integrator != "path") {
      throw scenes::InputError("--integrator", "", "unknown integrator \"" + *opt.integrator + "\"; expected \"preview\", \"direct\" or \"path\"");
    }
    shot.output.integrator = *opt.integrator;
  }
  const scenes::OutputSpec& out = shot.output;

  std::optional<tbb::global_control> thread_limit;
  if (opt.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));
  }

  std::error_code ec;
  std::filesystem::create_directories(out.dir, ec);
  if (ec) throw renderer::Error(out.dir.string() + ": cannot create output directory: " + ec.message());

  const renderer::RayScene scene(desc, opt.threads > 0 ? "threads=" + std::to_string(opt.threads) : "");
  const animation::CameraRig rig(shot.camera);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!opt.quiet) {
    const std::string scene_name = shot.scene.files.empty() ? shot.scene.builtin : shot.scene.files.front().path.filename().string();
    std::fprintf(stderr, "flythrough: %s, scene \"%s\" (%zu triangles) loaded and built in %.2f s; path %.2f m over %.2f s\n",
                 shot.source.c_str(), scene_name.c_str(), desc.triangle_count(), build_s, rig.path_length(), rig.duration());
  }

  const renderer::Integrator integrator = out.integrator == "preview" ? renderer::Integrator::kPreview
                                          : out.integrator == "path"  ? renderer::Integrator::kPath
                                                                      : renderer::Integrator::kDirect;
  renderer::AovSet aovs;
  for (const std::string& a : out.aovs) {
    aovs.depth |= a == "depth";
    aovs.normal |= a == "normal";
    aovs.albedo |= a == "albedo";
    aovs.id |= a == "id";
  }
  const int first = shot.first_frame(), last = shot.last_frame();
  const std::set<int> on_sheet = opt.contact_sheet ? sheet_frames(first, last) : std::set<int>{};
  renderer::ContactSheet sheet(kSheetColumns, kSheetCellWidth);
  Progress progress(last - first + 1, opt.quiet);
  std::uint64_t samples = 0;
  for (int f = first; f <= last; ++f) {
    const double t = shot.frame_time(f);
    const animation::Pose pose = rig.pose(t);
    const renderer::Camera camera = scenes::shot_camera(shot, pose);
    const renderer::Image image =
        renderer::render_frame(scene, camera, {.integrator = integrator, .spp = out.spp, .frame = static_cast<std::uint32_t>(f), .max_bounces = out.max_bounces, .aovs = aovs});
    renderer::write_exr(out.dir / scenes::frame_file_name(out.name, f), image,
                        {.world_to_camera = camera.camera_from_world(),
                         .world_to_ndc = camera.ndc_from_world(),
                         .fps = out.fps,
                         .frame = f});
    if (on_sheet.count(f)) {
      char label[64];
      std::snprintf(label, sizeof label, "frame %d  t=%.3f s", f, t);
      sheet.add(label, image);
    }
    samples += static_cast<std::uint64_t>(out.width) * static_cast<std::uint64_t>(out.height) *
               static_cast<std::uint64_t>(out.spp);
    progress.update(f - first + 1, f, samples);
  }
  const double seconds = progress.finish();
  const int count = last - first + 1;

  std::printf("flythrough: wrote %d frame%s (%d-%d) to %s\n", count, count == 1 ? "" : "s", first, last,
              (out.dir / out.name).string().c_str());
  if (sheet.size() > 0) {
    const std::filesystem::path sheet_path = out.dir / "contact_sheet.png";
    sheet.write(sheet_path);
    std::printf("flythrough: contact sheet %s\n", sheet_path.string().c_str());
  }
  if (!opt.quiet) {
    std::fprintf(stderr, "flythrough: %.2f s for %d frames (%.3f s per frame, %dx%d, %d spp)\n", seconds, count,
                 seconds / count, out.width, out.height, out.spp);
  }
  return kExitOk;
}

}  // namespace app
