// flythrough_update_bench: per-frame cost of deforming a 1M-triangle mesh and updating its BVH.
//
//   build/bench/flythrough_update_bench [--frames N] [--side S]
//
// A tower of 4 sides, each S/4 x S quads (default S = 708: 1.0M triangles, 0.5M vertices), twisted
// by a keyed angle every frame (animation::DeformStack on TBB chunks, positions and normals),
// then sent to a dynamic RayScene mesh. Reported, all in this one run on this machine:
//   - deformation throughput, M vertices/s (all threads);
//   - RayScene::commit with a refit (the frame-to-frame twist stays under the rebuild rule);
//   - RayScene::commit with a rebuild (a deformation past the rule's 10% threshold);
//   - building a fresh RayScene from the same mesh (a full rebuild from scratch);
// and the ratios refit : rebuild.
#include "animation/deform.h"
#include "renderer/ray_scene.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

renderer::Mesh tower(int side) {
  renderer::Mesh m;
  m.name = "tower";
  const float h = 2.0f, height = 24.0f;
  const glm::vec3 corners[4] = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};
  for (int s = 0; s < 4; ++s) {
    const glm::vec3 a = corners[s], b = corners[(s + 1) % 4];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, glm::vec3(0, 1, 0)));
    const auto base = static_cast<unsigned>(m.positions.size());
    for (int j = 0; j <= side; ++j)
      for (int i = 0; i <= side / 4; ++i) {
        const float u = static_cast<float>(i) / static_cast<float>(side / 4), v = static_cast<float>(j) / static_cast<float>(side);
        m.positions.push_back(a + u * (b - a) + glm::vec3(0, v * height, 0));
        m.normals.push_back(n);
      }
    const auto row = static_cast<unsigned>(side / 4 + 1);
    for (unsigned j = 0; j < static_cast<unsigned>(side); ++j)
      for (unsigned i = 0; i + 1 < row; ++i) {
        const unsigned q = base + j * row + i;
        m.triangles.push_back({q, q + 1, q + row + 1});
        m.triangles.push_back({q, q + row + 1, q + row});
      }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 12, side = 708;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = std::max(2, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--side")) side = std::max(8, std::atoi(argv[i + 1]));
  }
  renderer::SceneDesc d;
  d.materials.emplace_back();
  renderer::Mesh m = tower(side);
  m.dynamic = true;
  const std::vector<glm::vec3> rest_p = m.positions, rest_n = m.normals;
  std::printf("mesh: %zu triangles, %zu vertices\n", m.triangles.size(), m.positions.size());
  d.meshes.push_back(m);
  double t0 = now();
  renderer::RayScene scene(d);
  const double first_build = now() - t0;

  animation::DeformSpec twist;
  twist.type = animation::DeformType::kTwist;
  twist.axis = animation::Axis::kY;
  const std::vector<glm::dvec2> keys = {{0.0, 0.0}, {4.0, 2.0}};
  twist.angle = animation::ScalarTrack(keys);
  const animation::Box box = animation::bounds_of(std::span<const glm::vec3>(rest_p));

  std::vector<glm::vec3> p, n;
  double deform_s = 0.0, refit_s = 0.0;
  std::size_t refits = 0, rebuilds = 0;
  for (int f = 1; f <= frames; ++f) {
    const double t = 0.01 * f;  // small steps: stays under the rebuild rule
    p = rest_p;
    n = rest_n;
    t0 = now();
    const animation::DeformStack stack(std::span<const animation::DeformSpec>(&twist, 1), box, t);
    constexpr std::size_t kChunk = 4096;
    tbb::parallel_for(std::size_t{0}, (p.size() + kChunk - 1) / kChunk, [&](std::size_t c) {
      const std::size_t a = c * kChunk, k = std::min(kChunk, p.size() - a);
      stack.apply(std::span<glm::vec3>(p.data() + a, k), std::span<glm::vec3>(n.data() + a, k));
    });
    deform_s += now() - t0;
    scene.set_mesh_vertices(0, p, n);
    const renderer::UpdateStats u = scene.commit();
    refit_s += u.seconds;
    refits += u.refitted;
    rebuilds += u.rebuilt;
  }
  // Rebuilds: alternate between two far-apart shapes so the rule rebuilds every time.
  double rebuild_s = 0.0;
  int rebuild_frames = 0;
  for (int f = 0; f < std::max(2, frames / 3); ++f) {
    const double t = f % 2 == 0 ? 3.5 : 0.0;
    p = rest_p;
    n = rest_n;
    const animation::DeformStack stack(std::span<const animation::DeformSpec>(&twist, 1), box, t);
    stack.apply(p, n);
    scene.set_mesh_vertices(0, p, n);
    const renderer::UpdateStats u = scene.commit();
    if (u.rebuilt == 1) rebuild_s += u.seconds, ++rebuild_frames;
  }
  // A fresh scene from scratch (BVH build of the whole mesh, device start included).
  double fresh_s = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    t0 = now();
    renderer::RayScene fresh(d);
    fresh_s = std::min(fresh_s, now() - t0);
  }
  const double verts = static_cast<double>(rest_p.size());
  std::printf("deformation (twist, positions + normals, all threads): %.1f M vertices/s (%.2f ms per frame)\n",
              verts * frames / deform_s * 1e-6, 1e3 * deform_s / frames);
  std::printf("refit commit:   %.2f ms per frame (%zu refits, %zu rebuilds in %d frames)\n", 1e3 * refit_s / frames, refits, rebuilds, frames);
  if (rebuild_frames > 0) std::printf("rebuild commit: %.2f ms per frame (%d frames)\n", 1e3 * rebuild_s / rebuild_frames, rebuild_frames);
  std::printf("fresh RayScene: %.2f ms (first build %.2f ms)\n", 1e3 * fresh_s, 1e3 * first_build);
  if (rebuild_frames > 0) std::printf("refit is %.1fx faster than a rebuild commit, %.1fx faster than a fresh scene\n",
                                      (rebuild_s / rebuild_frames) / (refit_s / frames), fresh_s / (refit_s / frames));
  return 0;
}
