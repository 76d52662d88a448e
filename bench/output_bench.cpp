// flythrough_output_bench: what writing frames adds to rendering them, and what recording a
// frame in the manifest costs as the sequence grows, measured in one run.
//
//   build/bench/flythrough_output_bench [--frames N] [--width W] [--height H] [--records R] [--rounds K] [--dir D]
//
// 1. N frames of the default shot (`direct`, 4 spp, default 1920x1080) rendered three ways:
//    rendering only; rendering with each frame's output (exr_pixels, atomic fsync'ed EXR,
//    checksum of the converted pixels, manifest journal record) done right after it; and with
//    the output on an OrderedWorker while the next frame renders, as `flythrough render` does.
//    The three alternate for K rounds (default 5; N default 3); prints the median over the
//    rounds of each round's wall-time and process-CPU-time ratio to rendering only; then one pass with every stage timed alone
//    (scene update, render with its time inside Embree, convert, encode + write, checksum,
//    manifest record) as shares.
// 2. R frame records (default 10,000) appended to one manifest: the time of the first 10 and
//    of the last 10 (each record is fdatasync'ed, so the figures are the disk's), then the
//    merge into manifest.json.
// D (default: a new directory under TMPDIR) receives the files; removed afterwards.
#include "app/manifest.h"
#include "app/ordered_worker.h"
#include "app/process_memory.h"
#include "app/render_job.h"
#include "renderer/exr_writer.h"
#include "renderer/frame_checksum.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Cost {
  double wall = 0, cpu = 0;  // seconds; cpu: the whole process's user + system time
};

double process_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

Cost cost_of(const std::function<void()>& fn) {
  const double cpu0 = process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), process_cpu_seconds() - cpu0};
}

// "+4.1% [+2.0%, +6.3%]": the median ratio minus 1 and the range, as percentages.
std::string added(std::vector<double> ratios) {
  std::sort(ratios.begin(), ratios.end());
  const std::size_t n = ratios.size();
  const double median = n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
  char text[96];
  std::snprintf(text, sizeof text, "%+5.1f%% [%+.1f%%, %+.1f%%]", 100 * (median - 1), 100 * (ratios.front() - 1), 100 * (ratios.back() - 1));
  return text;
}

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
  app::record_frame(dir, header, {.frame = r.frame, .file = name, .checksum = renderer::frame_checksum(pixels), .host = "bench",
                                                           .summary = app::summarize(pixels)}, false);
}

// One pass over the frames with every stage timed on its own, summed over the frames: the
// frame-time breakdown (render: scene update, and inside the tiles CPU time in Embree against
// shading, sampling and film; output: convert, encode + write + fsync, checksum, record).
void breakdown(app::FrameRenderer& fr, const app::Manifest& header, const fs::path& dir, int first, int frames) {
  double update = 0, render = 0, trace_cpu = 0, tiles_cpu = 0, convert = 0, write = 0, checksum = 0, summarize = 0, record = 0;
  for (int f = first; f < first + frames; ++f) {
    const app::RenderedFrame r = fr.render(f);
    update += r.update.seconds;
    render += r.render_s;
    trace_cpu += r.stats.trace_total();
    tiles_cpu += r.stats.tile_s;
    renderer::FramePixels pixels;
    convert += seconds_of([&] { pixels = renderer::exr_pixels(r.image); });
    const std::string name = "frame." + std::to_string(f) + ".exr";
    write += seconds_of([&] { fr.write(r, dir / name, &pixels); });
    std::string sum;
    checksum += seconds_of([&] { sum = renderer::frame_checksum(pixels); });
    app::FrameSummary summary;
    summarize += seconds_of([&] { summary = app::summarize(pixels); });
    record += seconds_of([&] { app::record_frame(dir, header, {.frame = f, .file = name, .checksum = sum, .host = "bench", .summary = summary}, false); });
  }
  const double total = update + render + convert + write + checksum + summarize + record;
  std::printf("breakdown, shares of %.2f s (serial, %d frames): scene update %.1f%%, render %.1f%% (of its CPU time: inside Embree %.0f%%, "
              "shading + sampling + film %.0f%%), convert %.1f%%, encode + write + fsync %.1f%%, checksum %.1f%%, summary %.1f%%, manifest record %.2f%%\n",
              total, frames, 100 * update / total, 100 * render / total, 100 * trace_cpu / tiles_cpu, 100 * (1 - trace_cpu / tiles_cpu),
              100 * convert / total, 100 * write / total, 100 * checksum / total, 100 * summarize / total, 100 * record / total);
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
  app::keep_freed_memory();  // as the flythrough command does
  int frames = 3, width = 1920, height = 1080, n_records = 10000, rounds = 5;
  fs::path dir = fs::temp_directory_path() / ("flythrough_output_bench_" + std::to_string(::getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--width") width = std::max(16, std::atoi(argv[i + 1]));
    else if (a == "--height") height = std::max(16, std::atoi(argv[i + 1]));
    else if (a == "--records") n_records = std::max(20, std::atoi(argv[i + 1]));
    else if (a == "--rounds") rounds = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--dir") dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: flythrough_output_bench [--frames N] [--width W] [--height H] [--records R] [--rounds K] [--dir D]\n");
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

  renderer::set_exr_threads(static_cast<int>(std::thread::hardware_concurrency()));  // as `render` does
  const std::function<void()> modes[3] = {
      [&] { for (int f = first; f < first + frames; ++f) fr.render(f); },
      [&] { for (int f = first; f < first + frames; ++f) output(fr, header, dir / "serial", fr.render(f)); },
      [&] {
        app::OrderedWorker worker(2);
        for (int f = first; f < first + frames; ++f) {
          auto r = std::make_shared<app::RenderedFrame>(fr.render(f));
          worker.submit([&, r] { output(fr, header, dir / "overlapped", *r); });
        }
        worker.finish();
      }};
  // Interleaved rounds, A B C A B C ...: each round's ratios compare runs made one after the
  // other, so drifts of the machine's speed cancel; the median ratio over the rounds counts.
  std::vector<double> serial_wall, overlapped_wall, serial_cpu, overlapped_cpu;
  double render_wall = 1e30;
  for (int round = 0; round < rounds; ++round) {
    Cost c[3];
    for (int m = 0; m < 3; ++m) c[m] = cost_of(modes[m]);
    render_wall = std::min(render_wall, c[0].wall);
    serial_wall.push_back(c[1].wall / c[0].wall);
    overlapped_wall.push_back(c[2].wall / c[0].wall);
    serial_cpu.push_back(c[1].cpu / c[0].cpu);
    overlapped_cpu.push_back(c[2].cpu / c[0].cpu);
  }
  std::printf("flythrough_output_bench: default shot, %d frames at %dx%d, direct 4 spp, %d interleaved rounds\n", frames, width,
              height, rounds);
  std::printf("  rendering only                   %7.2f s (fastest round)\n", render_wall);
  std::printf("  output after each frame          wall %s   CPU %s\n", added(serial_wall).c_str(), added(serial_cpu).c_str());
  std::printf("  output overlapped (the default)  wall %s   CPU %s\n", added(overlapped_wall).c_str(), added(overlapped_cpu).c_str());
  std::printf("  (added to rendering only: median over the rounds [min, max])\n");
  fs::create_directories(dir / "breakdown");
  breakdown(fr, header, dir / "breakdown", first, frames);
  records(dir / "records", n_records);
  fs::remove_all(dir);
  return 0;
}
