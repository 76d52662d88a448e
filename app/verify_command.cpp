// flythrough verify: a manifest's frames against a fresh render, or the files against the
// manifest; differences measured and written as images.
#include "app/commands.h"
#include "scenes/shot.h"
#include "app/manifest.h"
#include "app/render_job.h"
#include "renderer/error.h"
#include "renderer/frame_checksum.h"
#include "scenes/error.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>

namespace app {
namespace {

namespace fs = std::filesystem;

// A scratch directory for re-rendered frames, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "flythrough-verify-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw renderer::Error(tmpl + ": cannot create a scratch directory");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string describe(const renderer::FrameDifference& d) {
  if (!d.comparable) return d.why;
  char buf[256];
  if (std::isinf(d.psnr_db)) std::snprintf(buf, sizeof buf, "max abs diff %.6g (%s at %d,%d), PSNR inf", d.max_abs, d.max_channel.c_str(), d.max_x, d.max_y);
  else std::snprintf(buf, sizeof buf, "max abs diff %.6g (%s at %d,%d), PSNR %.2f dB", d.max_abs, d.max_channel.c_str(), d.max_x, d.max_y, d.psnr_db);
  std::string s = buf;
  s += ", " + std::to_string(d.differing) + " values differ";
  if (!d.why.empty()) s += "; " + d.why;
  return s;
}

// Native-mode checksums differ between Embree kernel ISAs: when rendered frames mismatch and
// were recorded under another ISA than this machine uses, that is the likely cause.
void explain_isa_mismatch(const VerifyOptions& opt, const RenderRecipe& recipe, const std::set<std::string>& isas) {
  const DeviceOptions here{.portable = recipe.portable || opt.device.portable, .embree_config = opt.device.embree_config};
  const std::string isa = embree_isa(here);
  std::string others;
  for (const std::string& i : isas) {
    if (i.empty() || i == isa) continue;
    if (!others.empty()) others += ", ";
    others += i;
  }
  if (recipe.portable || others.empty()) return;
  std::fprintf(stderr,
               "flythrough: note: %s: the mismatching frames were rendered in native mode with Embree's %s kernels, this machine "
               "uses %s; native checksums differ between kernel ISAs, so this is the likely cause. Render with --portable for "
               "checksums that match on every x86-64 CPU.\n",
               opt.manifest.string().c_str(), others.c_str(), isa.c_str());
}

}  // namespace

int run_verify(const VerifyOptions& opt) {
  const std::optional<Manifest> manifest = read_manifest_file(opt.manifest);
  if (!manifest) throw scenes::InputError(opt.manifest.string(), "", "no such manifest");
  const fs::path dir = opt.manifest.has_parent_path() ? opt.manifest.parent_path() : fs::path(".");
  const fs::path diff_dir = opt.diff_dir ? *opt.diff_dir : dir / "verify-diff";
  const RenderRecipe& recipe = manifest->recipe;

  std::optional<tbb::global_control> thread_limit;
  if (opt.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));
  }
  // The shot is loaded (and its BVH built) only when a frame has to be rendered.
  std::unique_ptr<RenderJob> job;
  std::unique_ptr<FrameRenderer> renderer;
  std::unique_ptr<ScratchDir> scratch;
  auto render = [&](int f) -> renderer::FramePixels {
    if (!renderer) {
      RenderOptions ro;
      if (opt.shot) ro.shot = *opt.shot;
      else if (recipe.shot) ro.shot = fs::path(*recipe.shot).is_absolute() ? fs::path(*recipe.shot) : dir / *recipe.shot;
      ro.resolution = std::make_pair(recipe.width, recipe.height);
      ro.spp = recipe.spp;
      ro.fps = recipe.fps;
      ro.integrator = recipe.integrator;
      ro.aovs = recipe.aovs;
      ro.device = {.portable = recipe.portable || opt.device.portable, .embree_config = opt.device.embree_config};
      job = std::make_unique<RenderJob>(prepare_job(ro));
      job->shot.output.name = recipe.name;
      if (job->hash != manifest->shot_hash) {
        std::fprintf(stderr, "flythrough: warning: %s: the shot or its input files changed since the manifest was written (shot hash differs)\n",
                     opt.manifest.string().c_str());
      }
      renderer = std::make_unique<FrameRenderer>(*job, opt.threads);
      scratch = std::make_unique<ScratchDir>();
    }
    const RenderedFrame r = renderer->render(f);
    const fs::path tmp = scratch->path() / ("frame." + std::to_string(f) + ".exr");
    renderer->write(r, tmp);  // through the EXR writer, exactly as render does
    renderer::FramePixels p = renderer::read_frame_pixels(tmp);
    fs::remove(tmp);
    return p;
  };

  embree_device_config(0, opt.device);  // a bad --embree-config is an input error before any frame
  int ok = 0, bad = 0;
  std::set<std::string> mismatched_isas;  // native-mode frames that differ, by the ISA that rendered them
  for (const auto& [f, entry] : manifest->frames) {
    const fs::path file = dir / entry.file;
    std::optional<renderer::FramePixels> on_disk;
    std::string file_sum, file_error;
    std::error_code ec;
    if (fs::exists(file, ec)) {
      try {
        on_disk = renderer::read_frame_pixels(file);
        file_sum = renderer::frame_checksum(*on_disk);
      } catch (const renderer::Error& e) {
        file_error = e.what();
      }
    }
    std::optional<renderer::FramePixels> fresh;
    std::string problem;
    if (!opt.files) {
      fresh = render(f);
      if (renderer::frame_checksum(*fresh) != entry.checksum) problem = "render != manifest";
      if (!file_error.empty()) problem += std::string(problem.empty() ? "" : "; ") + "file unreadable: " + file_error;
      else if (on_disk && file_sum != entry.checksum) problem += std::string(problem.empty() ? "" : "; ") + "file != manifest";
    } else if (!on_disk && file_error.empty()) {
      std::printf("%s  MISSING\n", file.string().c_str());
      ++bad;
      continue;
    } else if (!file_error.empty()) {
      problem = "file unreadable: " + file_error;
    } else if (file_sum != entry.checksum) {
      problem = "file != manifest";
      try {
        fresh = render(f);  // the reference the manifest describes
      } catch (const std::exception& e) {
        problem += std::string("; cannot render it for a comparison: ") + e.what();
      }
    }
    if (problem.empty()) {
      std::printf("%s  OK\n", file.string().c_str());
      ++ok;
      continue;
    }
    ++bad;
    if (fresh) mismatched_isas.insert(entry.isa);
    std::string line = file.string() + "  MISMATCH  " + problem;
    if (on_disk && fresh) {
      const renderer::FrameDifference d = renderer::compare_frames(*on_disk, *fresh);
      line += "; render - file: " + describe(d);
      if (d.comparable && d.differing > 0) {
        fs::create_directories(diff_dir, ec);
        const fs::path diff = diff_dir / (fs::path(entry.file).stem().string() + ".diff.exr");
        try {
          renderer::write_difference_exr(diff, *on_disk, *fresh);
          line += "; difference image " + diff.string();
        } catch (const renderer::Error& e) {
          line += std::string("; no difference image: ") + e.what();
        }
      }
    } else if (!fresh && on_disk) {
      line += "; no render to compare pixels with";
    } else if (fresh && !on_disk) {
      line += "; no file to compare pixels with";
    }
    std::printf("%s\n", line.c_str());
  }
  // Frames a render of this shot planned (a shard that never ran, a crashed process) but that no
  // process recorded.
  for (int f : manifest->planned) {
    if (manifest->frames.count(f)) continue;
    std::printf("%s  MISSING  planned but never recorded in the manifest\n", (dir / scenes::frame_file_name(manifest->recipe.name, f)).string().c_str());
    ++bad;
  }
  std::fflush(stdout);
  explain_isa_mismatch(opt, recipe, mismatched_isas);
  if (!opt.quiet) {
    std::fprintf(stderr, "flythrough: verify %s: %d frame%s OK, %d not OK (%s)\n", opt.manifest.string().c_str(), ok,
                 ok == 1 ? "" : "s", bad, opt.files ? "files against the manifest" : "rendered again");
  }
  return bad > 0 ? kExitRuntime : kExitOk;
}

}  // namespace app
