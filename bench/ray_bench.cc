// Ray tracing benchmarks on the default mine scenario with a 200 m drift (issue 2 "Measured"):
// world generation time, Embree BVH build, peak memory, and ground-truth camera rays/s next to a
// bare Embree rtcIntersect1 loop over exactly the same rays in the same run.
//
//   ninja -C build tofir_bench && build/bench/tofir_bench --benchmark_format=json
//
// Counters: rays_per_s (per benchmark), peak_rss_MB (getrusage ru_maxrss, the process peak so
// far), and for BM_GroundTruthVsBareEmbree: gt_rays_per_s, bare_rays_per_s and ratio = GT / bare
// (goal >= 0.9), both timed in the same iterations, alternating which runs first.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/bare_embree.h"
#include "core/paths.h"
#include "core/scenario.h"
#include "core/threading.h"
#include "scenes/world/material.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "scenes/world/world_builder.h"
#include "sensor_models/ground_truth/ground_truth_camera.h"
#include "sensor_models/rig/rig.h"

namespace tofir {
namespace {

constexpr double kTunnelLength_m = 200.0;
constexpr double kPoseTime_s = 3.0;  // people and vehicle in the drift, the crossing person near

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

core::Scenario BenchScenario() {
  core::Scenario s = core::LoadScenarioFile(core::DefaultScenarioPath());
  scenes::SetGeneratorNumber("length_m", kTunnelLength_m, &s.world);
  return s;
}

// Everything the ray benchmarks share, built once.
struct Fixture {
  core::Scenario scenario;
  scenes::World world;
  std::unique_ptr<scenes::RayScene> scene;
  std::unique_ptr<sensors::Rig> rig;
  std::vector<sensors::GroundTruthCamera> cameras;  // one per rig sensor
  std::vector<core::Transform> X_WS;                // at kPoseTime_s
  std::vector<std::vector<scenes::Ray>> rays;       // what each camera traces
  double generation_s = 0, bvh_build_s = 0;
};

Fixture& GetFixture() {
  static Fixture* f = [] {
    auto* fx = new Fixture;
    fx->scenario = BenchScenario();
    const auto t0 = std::chrono::steady_clock::now();
    fx->world = scenes::BuildWorld(fx->scenario, scenes::MaterialLibrary::Default());
    const auto t1 = std::chrono::steady_clock::now();
    fx->scene = std::make_unique<scenes::RayScene>(fx->world);
    const auto t2 = std::chrono::steady_clock::now();
    fx->generation_s = Seconds(t0, t1);
    fx->bvh_build_s = Seconds(t1, t2);
    const std::unique_ptr<scenes::PoseSource> motion =
        scenes::MakeScriptedMotion(fx->world, fx->scenario);
    const scenes::WorldPose pose = motion->PoseAt(kPoseTime_s);
    fx->scene->SetPose(pose);
    fx->rig = std::make_unique<sensors::Rig>(fx->scenario);
    for (int i = 0; i < fx->rig->size(); ++i) {
      const sensors::SensorPreset& p = fx->rig->presets()[i];
      fx->cameras.emplace_back(p.intrinsics, p.max_range_m);
      fx->X_WS.push_back(fx->rig->X_WS(fx->world, pose, i));
      fx->rays.emplace_back();
      fx->cameras.back().MakeRays(fx->X_WS.back(), 0.0f, &fx->rays.back());
    }
    std::fprintf(stderr,
                 "tunnel %.0f m: %zu static objects, %zu triangles; generation %.3f s, BVH "
                 "%.3f s, peak RSS %.0f MB\n",
                 kTunnelLength_m, fx->world.statics.size(), fx->scene->triangle_count(),
                 fx->generation_s, fx->bvh_build_s, PeakRssMb());
    return fx;
  }();
  return *f;
}

// Sensor index by argument: 0 = tof (176 x 144), 1 = thermal (320 x 240), 2 = kinect (640 x 480).
int SensorArg(const benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  return i < GetFixture().rig->size() ? i : 0;
}

void SetCommonCounters(benchmark::State& state, double rays_per_iteration) {
  state.counters["rays_per_s"] =
      benchmark::Counter(rays_per_iteration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_MB"] = PeakRssMb();
}

void BM_WorldGeneration(benchmark::State& state) {
  const core::Scenario scenario = BenchScenario();
  std::size_t triangles = 0;
  for (auto _ : state) {
    scenes::World world = scenes::BuildWorld(scenario, scenes::MaterialLibrary::Default());
    triangles = world.TriangleCount();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_WorldGeneration)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RaySceneBuild(benchmark::State& state) {
  const Fixture& f = GetFixture();
  for (auto _ : state) {
    scenes::RayScene scene(f.world);
    benchmark::DoNotOptimize(scene.embree_scene());
  }
  state.counters["triangles"] = static_cast<double>(f.scene->triangle_count());
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_RaySceneBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

// A pose update: every person part's transform plus the top-level rebuild.
void BM_SetPose(benchmark::State& state) {
  Fixture& f = GetFixture();
  const std::unique_ptr<scenes::PoseSource> motion =
      scenes::MakeScriptedMotion(f.world, f.scenario);
  const scenes::WorldPose p0 = motion->PoseAt(kPoseTime_s), p1 = motion->PoseAt(kPoseTime_s + 0.01);
  for (auto _ : state) f.scene->SetPose(p0, &p1);
  f.scene->SetPose(p0);
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_SetPose)->Unit(benchmark::kMicrosecond);

void BM_GroundTruthCamera(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const int s = SensorArg(state);
  const int threads = static_cast<int>(state.range(1));
  sensors::GroundTruthImages gt;
  for (auto _ : state) {
    f.cameras[s].Render(*f.scene, f.X_WS[s], threads, &gt);
    benchmark::DoNotOptimize(gt.depth_m.data());
  }
  state.SetLabel(f.rig->calibration().sensors[s].name);
  SetCommonCounters(state, static_cast<double>(f.rays[s].size()));
}
BENCHMARK(BM_GroundTruthCamera)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BareEmbreeIntersect1(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const int s = SensorArg(state);
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(bench::BareEmbree(*f.scene, f.rays[s], threads));
  state.SetLabel(f.rig->calibration().sensors[s].name);
  SetCommonCounters(state, static_cast<double>(f.rays[s].size()));
}
BENCHMARK(BM_BareEmbreeIntersect1)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// RayScene::IntersectBatch (16-ray packets, decoded hits) on the same rays.
void BM_RaySceneBatch(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const int s = SensorArg(state);
  const int threads = static_cast<int>(state.range(1));
  std::vector<scenes::RayHit> hits(f.rays[s].size());
  for (auto _ : state) {
    f.scene->IntersectBatch(f.rays[s].data(), f.rays[s].size(), hits.data(), threads);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetLabel(f.rig->calibration().sensors[s].name);
  SetCommonCounters(state, static_cast<double>(f.rays[s].size()));
}
BENCHMARK(BM_RaySceneBatch)
    ->ArgsProduct({{0, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The comparison the issue asks for: GT camera and bare rtcIntersect1 on the same rays, timed in
// the same iterations (alternating order, so neither profits from a warmer cache).
void BM_GroundTruthVsBareEmbree(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const int s = SensorArg(state);
  const int threads = static_cast<int>(state.range(1));
  sensors::GroundTruthImages gt;
  double gt_s = 0, bare_s = 0;
  int64_t n = 0;
  for (auto _ : state) {
    const bool gt_first = (n % 2) == 0;
    for (int k = 0; k < 2; ++k) {
      const auto a = std::chrono::steady_clock::now();
      if ((k == 0) == gt_first) {
        f.cameras[s].Render(*f.scene, f.X_WS[s], threads, &gt);
        benchmark::DoNotOptimize(gt.depth_m.data());
        gt_s += Seconds(a, std::chrono::steady_clock::now());
      } else {
        benchmark::DoNotOptimize(bench::BareEmbree(*f.scene, f.rays[s], threads));
        bare_s += Seconds(a, std::chrono::steady_clock::now());
      }
    }
    ++n;
  }
  const double rays = static_cast<double>(f.rays[s].size()) * static_cast<double>(n);
  state.SetLabel(f.rig->calibration().sensors[s].name);
  state.counters["gt_rays_per_s"] = rays / gt_s;
  state.counters["bare_rays_per_s"] = rays / bare_s;
  state.counters["ratio"] = bare_s / gt_s;
  state.counters["generation_s"] = f.generation_s;
  state.counters["bvh_build_s"] = f.bvh_build_s;
  state.counters["triangles"] = static_cast<double>(f.scene->triangle_count());
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_GroundTruthVsBareEmbree)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
}  // namespace tofir

BENCHMARK_MAIN();
