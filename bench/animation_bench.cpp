// flythrough_animation_bench (Google Benchmark): the camera-path hot paths.
//
//   build/bench/flythrough_animation_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// On a 100-key centripetal Catmull-Rom path with randomised, uneven key spacing:
//   BM_Inverse/<method>  one u(s) query at a pseudo-random s (ns per query); the counter
//                        max_rel_error is that method's measured max |l(u(s)) - s| / length
//   BM_Pose/<framing>    a full CameraRig::pose(t): timing, inverse, position and framing, for
//                        0 focus+world, 1 secant+world, 2 tangent+world, 3 tangent+frenet,
//                        4 tangent+rmf, 5 focus+up curve, 6 keyed orientation (squad)
//   BM_Build             building the ArcLength (quadrature intervals, bucket table) for the path
#include "animation/arc_length.h"
#include "animation/camera_rig.h"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <random>
#include <vector>

namespace {

std::vector<glm::dvec3> path_points(int n) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> step(0.5, 20.0), coord(-1.0, 1.0);
  std::vector<glm::dvec3> p;
  glm::dvec3 at(0.0);
  for (int i = 0; i < n; ++i) {
    p.push_back(at);
    at += glm::normalize(glm::dvec3(coord(rng), 0.3 * coord(rng), coord(rng)) + glm::dvec3(1e-3)) * step(rng);
  }
  return p;
}

std::vector<double> query_fractions() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> f(0.0, 1.0);
  std::vector<double> q(4096);
  for (double& x : q) x = f(rng);
  return q;
}

void BM_Inverse(benchmark::State& state) {
  const auto method = static_cast<animation::ArcLengthMethod>(state.range(0));
  const animation::ArcLength al(animation::Curve::catmull_rom(path_points(100), 0.5, false), {.method = method});
  std::vector<double> s = query_fractions();
  for (double& x : s) x *= al.length();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(al.param_at_distance(s[i]));
    i = (i + 1) & 4095;
  }
  state.counters["max_rel_error"] = al.max_relative_error(20000);
  state.counters["tolerance"] = al.spec().tolerance;
}
BENCHMARK(BM_Inverse)
    ->ArgName("method")
    ->Arg(static_cast<int>(animation::ArcLengthMethod::kNewton))
    ->Arg(static_cast<int>(animation::ArcLengthMethod::kTableU))
    ->Arg(static_cast<int>(animation::ArcLengthMethod::kTableS))
    ->Arg(static_cast<int>(animation::ArcLengthMethod::kPolyline));

// Framing variants for BM_Pose: view mode x up mode (and keyed orientation).
enum Framing { kFocusWorld, kSecantWorld, kTangentWorld, kTangentFrenet, kTangentRmf, kFocusCurve, kKeysSquad };

void BM_Pose(benchmark::State& state) {
  animation::RigSpec spec;
  spec.path.points = path_points(100);
  spec.timing = animation::TimingSpec::eased(60.0, animation::Ease::kSine, 5.0, 5.0);
  spec.look.target = {10, 0, 10};
  spec.look.ahead = 5.0;
  switch (static_cast<Framing>(state.range(0))) {
    case kFocusWorld: spec.look.mode = animation::LookSpec::Mode::kFocus; break;
    case kSecantWorld: spec.look.mode = animation::LookSpec::Mode::kSecant; break;
    case kTangentWorld: break;
    case kTangentFrenet: spec.up.mode = animation::UpSpec::Mode::kFrenet; break;
    case kTangentRmf: spec.up.mode = animation::UpSpec::Mode::kRmf; break;
    case kFocusCurve: {
      spec.look.mode = animation::LookSpec::Mode::kFocus;
      spec.up.mode = animation::UpSpec::Mode::kCurve;
      animation::PathSpec up;
      up.points = path_points(100);
      for (auto& p : up.points) p.y += 20.0;
      spec.up.path = up;
      break;
    }
    case kKeysSquad: {
      spec.look.mode = animation::LookSpec::Mode::kKeys;
      spec.look.interpolation = animation::Interpolation::kSquad;
      for (int i = 0; i < 20; ++i) {
        spec.look.key_times.push_back(3.0 * i);
        spec.look.quaternions.push_back(glm::normalize(glm::dquat(1.0, 0.1 * i, 0.05 * i, -0.02 * i)));
      }
      break;
    }
  }
  const animation::CameraRig rig(spec);
  std::vector<double> t = query_fractions();
  for (double& x : t) x *= 60.0;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rig.pose(t[i]));
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_Pose)
    ->ArgName("framing")
    ->Arg(kFocusWorld)
    ->Arg(kSecantWorld)
    ->Arg(kTangentWorld)
    ->Arg(kTangentFrenet)
    ->Arg(kTangentRmf)
    ->Arg(kFocusCurve)
    ->Arg(kKeysSquad);

void BM_Build(benchmark::State& state) {
  const animation::Curve c = animation::Curve::catmull_rom(path_points(100), 0.5, false);
  for (auto _ : state) {
    animation::ArcLength al(c);
    benchmark::DoNotOptimize(al.length());
  }
}
BENCHMARK(BM_Build)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
