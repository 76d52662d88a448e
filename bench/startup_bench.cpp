// flythrough_startup_bench: time and memory from the command to the first traced ray.
//
//   build/bench/flythrough_startup_bench [MODEL.glb ...]
//
// Without arguments: DamagedHelmet, ToyCar, Avocado and LightsPunctualLamp from ../shared/gltf
// (those present). Each model runs in a child process of its own (peak memory is per process),
// which loads it as `flythrough render MODEL` does (load_gltf, then a RayScene the description
// is moved into) and traces one 64x36 frame; it prints the breakdown (parse, image decode,
// textures and their MIP levels, the rest of the load, BVH build, first frame), the texture
// memory and the process's peak resident memory. The parent adds the child's whole wall time,
// process start (dynamic libraries) and exit included.
#include "animation/camera_rig.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "scenes/gltf_loader.h"
#include "scenes/shot.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int one(const fs::path& model) {
  const auto t0 = Clock::now();
  scenes::GltfScene g = scenes::load_gltf(model);
  const double load = since(t0);
  std::size_t texture_bytes = 0;
  for (const renderer::Texture& t : g.desc.textures) texture_bytes += t.bytes();
  const scenes::Shot shot = scenes::model_shot(model, g.bounds_min, g.bounds_max);
  const std::size_t triangles = g.desc.triangle_count();
  const auto t1 = Clock::now();
  const renderer::RayScene scene(std::move(g.desc));
  const double bvh = since(t1);
  const animation::Pose p = animation::CameraRig(shot.camera).pose(0.0);
  const auto t2 = Clock::now();
  renderer::render_frame(scene, renderer::Camera(p.position, p.orientation, p.fov_y_rad, 64, 36), {.spp = 1});
  const double frame = since(t2);
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  const scenes::GltfLoadTimes& t = g.times;
  std::printf("%-24s %8zu %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %8.0f %8.0f", model.filename().string().c_str(), triangles,
              t.parse_s, t.decode_s, t.textures_s, load - t.parse_s - t.decode_s - t.textures_s, bvh, frame, since(t0),
              static_cast<double>(texture_bytes) / 1e6, static_cast<double>(ru.ru_maxrss) / 1024.0);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--one") return one(argv[2]);
  std::vector<fs::path> models;
  for (int i = 1; i < argc; ++i) models.emplace_back(argv[i]);
  if (models.empty()) {
    const fs::path shared = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf";
    for (const char* m : {"DamagedHelmet/DamagedHelmet.glb", "ToyCar/ToyCar.gltf", "Avocado/draco/Avocado.gltf",
                          "LightsPunctualLamp/LightsPunctualLamp.gltf"}) {
      if (fs::exists(shared / m)) models.push_back(shared / m);
    }
  }
  std::printf("flythrough_startup_bench: seconds from the start of loading; MB (texture memory, peak resident memory)\n");
  std::printf("%-24s %8s %6s %6s %6s %6s %6s %6s %6s %8s %8s %8s\n", "model", "tris", "parse", "decode", "tex+MIP", "rest", "BVH",
              "frame", "total", "tex MB", "peak MB", "process");
  for (const fs::path& m : models) {
    const auto t0 = Clock::now();
    std::string cmd(1, '"');  // appended piece by piece: GCC 12 misreads operator+ chains (-Wrestrict)
    cmd += argv[0];
    cmd += "\" --one \"";
    cmd += m.string();
    cmd += '"';
    std::fflush(stdout);  // the child's line follows the header
    if (std::system(cmd.c_str()) != 0) {
      std::printf("%s: failed\n", m.string().c_str());
      continue;
    }
    std::printf(" %7.2fs\n", since(t0));
  }
  return 0;
}
