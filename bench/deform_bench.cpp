// flythrough_deform_bench (Google Benchmark): deformation throughput on a 1M-vertex mesh.
//
//   build/bench/flythrough_deform_bench --benchmark_min_time=0.5
//
// The mesh: a 1000 x 1000 vertex tower surface (a cylinder of radius 1 and height 10 with
// outward normals). One iteration is one frame: copy the rest positions (and normals) into
// the working buffers and deform them in place, chunk by chunk (16384 vertices), on
// `threads` TBB workers (tbb::task_arena). Reported: items_per_second = vertices per second.
//   BM_Deform/kind/normals/threads
//     kind 0 twist, 1 taper (quadratic), 2 bend, 3 ffd 3x3x3 with 4 moved points (sparse sum),
//          4 ffd 3x3x3 with every point moved (whole-lattice contraction), 5 stack twist+taper+bend
//     normals 0: positions only; 1: positions and normals (cofactor of the Jacobian)
#include "animation/deform.h"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

namespace {

constexpr std::size_t kChunk = 16384;

struct Mesh {
  std::vector<glm::vec3> positions, normals;
};

const Mesh& tower() {
  static const Mesh m = [] {
    Mesh t;
    const int rings = 1000, around = 1000;
    t.positions.reserve(static_cast<std::size_t>(rings) * around);
    for (int r = 0; r < rings; ++r) {
      for (int a = 0; a < around; ++a) {
        const double phi = 2.0 * std::numbers::pi * a / around;
        t.positions.push_back(glm::vec3(std::cos(phi), 10.0 * r / (rings - 1), std::sin(phi)));
        t.normals.push_back(glm::vec3(std::cos(phi), 0.0, std::sin(phi)));
      }
    }
    return t;
  }();
  return m;
}

animation::FfdOffset offset(int i, int j, int k, glm::dvec3 d) {
  animation::FfdOffset o;
  o.index = {i, j, k};
  o.delta = {animation::ScalarTrack(d.x), animation::ScalarTrack(d.y), animation::ScalarTrack(d.z)};
  return o;
}

std::vector<animation::DeformSpec> specs(int kind) {
  animation::DeformSpec s;
  switch (kind) {
    case 0:
      s.type = animation::DeformType::kTwist;
      s.angle = animation::ScalarTrack(2.0);
      return {s};
    case 1:
      s.type = animation::DeformType::kTaper;
      return {s};
    case 2:
      s.type = animation::DeformType::kBend;
      s.angle = animation::ScalarTrack(1.2);
      return {s};
    case 3:
      s.type = animation::DeformType::kFfd;
      s.offsets = {offset(1, 3, 1, {0.5, 0, 0}), offset(2, 3, 2, {0, 0.5, 0}), offset(0, 1, 0, {-0.3, 0, 0}),
                   offset(3, 2, 3, {0, 0, 0.4})};
      return {s};
    case 4: {
      s.type = animation::DeformType::kFfd;
      std::mt19937_64 rng(1);
      std::uniform_real_distribution<double> d(-0.2, 0.2);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          for (int k = 0; k < 4; ++k) s.offsets.push_back(offset(i, j, k, {d(rng), d(rng), d(rng)}));
      return {s};
    }
    default: {
      auto a = specs(0), b = specs(1), c = specs(2);
      return {a[0], b[0], c[0]};
    }
  }
}

void BM_Deform(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const bool normals = state.range(1) != 0;
  const int threads = static_cast<int>(state.range(2));
  const Mesh& rest = tower();
  const auto list = specs(kind);
  const animation::DeformStack stack(list, animation::bounds_of(std::span<const glm::vec3>(rest.positions)), 0.0);
  if (kind == 3 && !stack[0].ffd_sparse()) state.SkipWithError("expected the sparse FFD sum");
  if (kind == 4 && stack[0].ffd_sparse()) state.SkipWithError("expected the lattice contraction");
  Mesh work = rest;
  const std::size_t n = rest.positions.size();
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kChunk), [&](const tbb::blocked_range<std::size_t>& r) {
        const std::size_t len = r.end() - r.begin();
        std::memcpy(static_cast<void*>(work.positions.data() + r.begin()), rest.positions.data() + r.begin(), len * sizeof(glm::vec3));
        std::span<glm::vec3> p(work.positions.data() + r.begin(), len), nn;
        if (normals) {
          std::memcpy(static_cast<void*>(work.normals.data() + r.begin()), rest.normals.data() + r.begin(), len * sizeof(glm::vec3));
          nn = std::span<glm::vec3>(work.normals.data() + r.begin(), len);
        }
        stack.apply(p, nn);
      });
    });
    benchmark::DoNotOptimize(work.positions.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
  state.counters["Mvert_per_s"] = benchmark::Counter(static_cast<double>(n) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Deform)
    ->ArgNames({"kind", "normals", "threads"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
