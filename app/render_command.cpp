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
#include "scenes/shot.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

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

int run_render(const RenderOptions& opt) {
  scenes::Shot shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
  if (opt.out_dir) shot.output.dir = *opt.out_dir;
  if (opt.frames) shot.output.frames = opt.frames;
  const scenes::OutputSpec& out = shot.output;

  std::optional<tbb::global_control> thread_limit;
  if (opt.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));
  }

  std::error_code ec;
  std::filesystem::create_directories(out.dir, ec);
  if (ec) throw renderer::Error(out.dir.string() + ": cannot create output directory: " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  const renderer::SceneDesc desc = scenes::builtin_scene(shot.scene.builtin);
  const renderer::RayScene scene(desc, opt.threads > 0 ? "threads=" + std::to_string(opt.threads) : "");
  const animation::CameraRig rig(shot.camera);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!opt.quiet) {
    std::fprintf(stderr, "flythrough: %s, scene \"%s\" (%zu triangles) built in %.2f s; path %.2f m over %.2f s\n",
                 shot.source.c_str(), shot.scene.builtin.c_str(), desc.triangle_count(), build_s, rig.path_length(),
                 rig.duration());
  }

  const int first = shot.first_frame(), last = shot.last_frame();
  const std::set<int> on_sheet = opt.contact_sheet ? sheet_frames(first, last) : std::set<int>{};
  renderer::ContactSheet sheet(kSheetColumns, kSheetCellWidth);
  Progress progress(last - first + 1, opt.quiet);
  std::uint64_t samples = 0;
  for (int f = first; f <= last; ++f) {
    const double t = shot.frame_time(f);
    const animation::Pose pose = rig.pose(t);
    const renderer::Camera camera(pose.position, pose.orientation, pose.fov_y_rad, out.width, out.height);
    const renderer::Image image =
        renderer::render_frame(scene, camera, {.spp = out.spp, .frame = static_cast<std::uint32_t>(f)});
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
