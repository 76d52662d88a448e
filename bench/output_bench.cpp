// flythrough_output_bench: what writing frames adds to rendering them, and what recording a
// frame in the manifest costs as the sequence grows, measured in one run.
//
//   build/bench/flythrough_output_bench [--frames N] [--width W] [--height H] [--records R] [--dir D]
//
// 1. N frames of the default shot (`direct`, 4 spp, default 1920x1080) rendered three ways:
//    rendering only; rendering with each frame's output (exr_pixels, atomic fsync'ed EXR,
//    checksum of the converted pixels, manifest journal record) done right after it; and with
//    the output on an OrderedWorker while the next frame renders, as `flythrough render` does.
//    Prints wall times and the output's share of the rendering-only time.
// 2. R frame records (default 10,000) appended to one manifest: the time of the first 10 and
//    of the last 10 (each record is fdatasync'ed, so the figures are the disk's), then the
//    merge into manifest.json.
// D (default: a new directory under TMPDIR) receives the files; removed afterwards.
#include "app/manifest.h"
#include "app/ordered_worker.h"
#include "app/render_job.h"
#include "renderer/exr_writer.h"
#include "renderer/frame_checksum.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace {

namespace fs = std::filesystem;

double seconds_of(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

app::Manifest header_for(const app::RenderJob& job) {
  app::Manifest h;
  h.program = "flythrough_output_bench";
  h.shot_hash = job.hash;
  h.recipe.width = job.shot.output.width;
  h.recipe.height = job.shot.output.height;
  return h;
}

// What `flythrough render` does with a rendered frame (render_command.cpp, Recorder::output).
void output(const app::FrameRenderer& fr, const app::Manifest& header, const fs::path& dir, const app::RenderedFrame& r) {
  const std::string name = "frame." + std::to_string(r.frame) + ".exr";
  const renderer::FramePixels pixels = renderer::exr_pixels(r.image);
  fr.write(r, dir / name, &pixels);
  app::record_frame(dir, header, {.frame = r.frame, .file = name, .checksum = renderer::frame_checksum(pixels), .host = "bench"}, false);
}

void records(const fs::path& dir, int n) {
  app::Manifest h;
  h.program = "flythrough_output_bench";
  h.shot_hash = "records";
  app::claim_manifest(dir, h, true);
  auto record = [&](int f) { app::record_frame(dir, h, {.frame = f, .file = "f." + std::to_string(f) + ".exr", .checksum = "c", .host = "bench"}, false); };
  const double first = seconds_of([&] { for (int f = 0; f < 10; ++f) record(f); });
  for (int f = 10; f < n - 10; ++f) record(f);
  const double last = seconds_of([&] { for (int f = n - 10; f < n; ++f) record(f); });
  const double merge = seconds_of([&] { app::merge_journal(dir); });
  std::printf("manifest: %d frame records; first 10: %.2f ms each, last 10: %.2f ms each (ratio %.2f); merge into manifest.json %.0f ms\n", n,
              first * 100.0, last * 100.0, last / first, merge * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 4, width = 1920, height = 1080, n_records = 10000;
  fs::path dir = fs::temp_directory_path() / ("flythrough_output_bench_" + std::to_string(::getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--width") width = std::max(16, std::atoi(argv[i + 1]));
    else if (a == "--height") height = std::max(16, std::atoi(argv[i + 1]));
    else if (a == "--records") n_records = std::max(20, std::atoi(argv[i + 1]));
    else if (a == "--dir") dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: flythrough_output_bench [--frames N] [--width W] [--height H] [--records R] [--dir D]\n");
      return 2;
    }
  }
  fs::remove_all(dir);
  fs::create_directories(dir / "serial");
  fs::create_directories(dir / "overlapped");
  fs::create_directories(dir / "records");

  app::RenderOptions opt;
  opt.resolution = std::make_pair(width, height);
  app::RenderJob job = app::prepare_job(opt);
  const app::Manifest header = header_for(job);
  app::FrameRenderer fr(job, 0);
  const int first = 40;
  fr.render(first);  // warm-up: page faults and caches, not measured

  const double render_only = seconds_of([&] { for (int f = first; f < first + frames; ++f) fr.render(f); });
  const double serial = seconds_of([&] {
    for (int f = first; f < first + frames; ++f) output(fr, header, dir / "serial", fr.render(f));
  });
  const double overlapped = seconds_of([&] {
    app::OrderedWorker worker(2);
    for (int f = first; f < first + frames; ++f) {
      auto r = std::make_shared<app::RenderedFrame>(fr.render(f));
      worker.submit([&, r] { output(fr, header, dir / "overlapped", *r); });
    }
    worker.finish();
  });
  std::printf("flythrough_output_bench: default shot, %d frames at %dx%d, direct 4 spp\n", frames, width, height);
  std::printf("  rendering only                  %7.2f s\n", render_only);
  std::printf("  output after each frame         %7.2f s  (+%.1f%%)\n", serial, 100.0 * (serial / render_only - 1.0));
  std::printf("  output overlapped (the default) %7.2f s  (+%.1f%%)\n", overlapped, 100.0 * (overlapped / render_only - 1.0));
  records(dir / "records", n_records);
  fs::remove_all(dir);
  return 0;
}
