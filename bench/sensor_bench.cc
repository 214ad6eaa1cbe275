// Sensor pipeline benchmarks in the default tunnel (issues 3 and 4 "Measured"): SR4000 ToF frames
// (4 buckets, homogeneous mist of visibility 20 m), the cost factors of a local mist cloud and of
// surface multipath, FLIR A300 thermal frames (same mist, and clear air as in the default
// scenario), Kinect v1 frames (same mist), and ToF + thermal together, on 2 threads
// (TOFIR_BENCH_THREADS=n for n: the pipeline and its bare-Embree baseline alike).
//
//   ninja -C build tofir_sensor_bench && build/bench/tofir_sensor_bench --benchmark_format=json
//
// Counters:
//   fps             frames/s of the pipeline (goals: ToF >= 60, thermal >= 60, Kinect >= 15,
//                   ToF + thermal >= 30, ToF + thermal + Kinect >= 10)
//   ms_per_frame    the same as a time
//   rays_per_frame  rays the pipeline traced (ToFRenderStats / ThermalRenderStats::rays)
//   bare_fps        frames/s bare Embree alone would reach on the frame's rays (a ratio of 1:
//                   the ceiling of any pipeline that traces these rays on this machine)
//   pipeline_rays_per_s, bare_rays_per_s, ratio = pipeline / bare (goal >= 0.5): the bare
//                   baseline is a rtcIntersect1 loop over exactly the rays the pipeline traced
//                   (recorded once through the stats' ray_log), timed in the same iterations on
//                   the scene as the last bucket left it, alternating which of the two runs first.
//   edge_fraction   pixels (ToF: pixel-buckets) supersampled by adaptive sampling, over all
//   texture_fraction  thermal pixels supersampled without rays on a planar patch
//   reflection_rays_per_frame  thermal mirror rays of specular low-emissivity surfaces
//   lamp_rays_per_frame  rays of the lamps' ambient light (pixel-centre and shadow rays)
//   ray_range_m     where the ToF's rays end in the mist (ToFCamera::RayRange_m)
//   predicted_corner_fraction  ToF corners of buckets 1-3 predicted from bucket 0 without a ray
//   refined_fraction  thermal pixels split into quarters by 5 more rays
//   cost_factor     (local cloud, multipath) frame time over the plain mist frame's, both timed in
//                   the same iterations.
// All frames are at kPoseTime_s (the vehicle drives at 3 m/s, so the camera moves: every ToF
// bucket is traced in full) with the frame index advancing, so noise differs between frames.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "bench/bare_embree.h"
#include "core/error.h"
#include "core/paths.h"
#include "core/scenario.h"
#include "core/thermal_frame.h"
#include "core/threading.h"
#include "core/tof_frame.h"
#include "scenes/world/material.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "scenes/world/world_builder.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/rig.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir {
namespace {

// 2, or a positive TOFIR_BENCH_THREADS.
int BenchThreads() {
  const char* env = std::getenv("TOFIR_BENCH_THREADS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : 2;
}
const int kThreads = BenchThreads();
constexpr double kPoseTime_s = 3.0;     // the crossing person in front of the vehicle
constexpr double kVisibility_m = 20.0;  // homogeneous mist
constexpr double kCloudRadius_m = 0.8;  // local cloud, 1 sigma, kCloudAhead_m ahead of the ToF
constexpr double kCloudAhead_m = 3.0;

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Everything the benchmarks share, built once.
struct Fixture {
  core::Scenario scenario;
  scenes::World world;
  std::unique_ptr<scenes::RayScene> scene;
  std::unique_ptr<scenes::PoseSource> motion;
  std::unique_ptr<sensors::Rig> rig;
  int tof_index = -1, thermal_index = -1, kinect_index = -1;
  std::unique_ptr<sensors::ToFCamera> tof_mist, tof_cloud, tof_multipath;
  std::unique_ptr<sensors::ThermalCamera> thermal, thermal_clear;  // mist; clear air
  std::unique_ptr<sensors::StructuredLightCamera> kinect;
  // Each camera's workspace, kept between frames as a pipeline keeps it.
  std::map<const sensors::Sensor*, std::unique_ptr<sensors::SensorWorkspace>> workspaces;
};

sensors::ParticipatingMedium Mist(const core::Vec3* center) {
  core::MediumConfig c;
  c.type = "mist";
  c.visibility_m = kVisibility_m;
  if (center != nullptr) {
    c.center_m = *center;
    c.radius_m = kCloudRadius_m;
  }
  return sensors::ParticipatingMedium::FromConfigs({c});
}

Fixture& GetFixture() {
  static Fixture* f = [] {
    auto* fx = new Fixture;
    fx->scenario = core::LoadScenarioFile(core::DefaultScenarioPath());
    fx->world = scenes::BuildWorld(fx->scenario, scenes::MaterialLibrary::Default());
    fx->scene = std::make_unique<scenes::RayScene>(fx->world);
    fx->motion = scenes::MakeScriptedMotion(fx->world, fx->scenario);
    fx->rig = std::make_unique<sensors::Rig>(fx->scenario);
    for (int i = 0; i < fx->rig->size(); ++i) {
      const std::string& type = fx->rig->presets()[i].type;
      if (type == "tof" && fx->tof_index < 0) fx->tof_index = i;
      if (type == "thermal" && fx->thermal_index < 0) fx->thermal_index = i;
      if (type == "structured_light" && fx->kinect_index < 0) fx->kinect_index = i;
    }
    TOFIR_CHECK(fx->tof_index >= 0 && fx->thermal_index >= 0 && fx->kinect_index >= 0);
    const sensors::ToFParameters tof =
        sensors::ToFParameters::FromPreset(fx->rig->presets()[fx->tof_index]);
    // The cloud kCloudAhead_m along the ToF's optical axis at the frame time.
    const core::Transform X_WS = fx->rig->X_WS(fx->world, *fx->motion, kPoseTime_s, fx->tof_index);
    const core::Vec3 center = X_WS * core::Vec3(0, 0, kCloudAhead_m);
    fx->tof_mist = std::make_unique<sensors::ToFCamera>(tof, Mist(nullptr));
    fx->tof_cloud = std::make_unique<sensors::ToFCamera>(tof, Mist(&center));
    sensors::ToFParameters multipath = tof;
    multipath.multipath = true;
    fx->tof_multipath = std::make_unique<sensors::ToFCamera>(multipath, Mist(nullptr));
    const sensors::ThermalParameters thermal =
        sensors::ThermalParameters::FromPreset(fx->rig->presets()[fx->thermal_index]);
    fx->thermal = std::make_unique<sensors::ThermalCamera>(thermal, Mist(nullptr));
    fx->thermal_clear = std::make_unique<sensors::ThermalCamera>(
        thermal, sensors::ParticipatingMedium::FromConfigs({}));
    fx->kinect = std::make_unique<sensors::StructuredLightCamera>(
        sensors::StructuredLightParameters::FromPreset(fx->rig->presets()[fx->kinect_index]),
        Mist(nullptr));
    std::fprintf(stderr, "default tunnel: %zu triangles, ToF %s, thermal %s, %d threads\n",
                 fx->scene->triangle_count(), fx->rig->presets()[fx->tof_index].model.c_str(),
                 fx->rig->presets()[fx->thermal_index].model.c_str(), kThreads);
    return fx;
  }();
  return *f;
}

// The workspace of a camera of the fixture, made on first use.
sensors::SensorWorkspace* WorkspaceOf(const sensors::Sensor& camera) {
  std::unique_ptr<sensors::SensorWorkspace>& w = GetFixture().workspaces[&camera];
  if (w == nullptr) w = camera.MakeWorkspace();
  return w.get();
}

sensors::ToFRenderStats RenderToF(const sensors::ToFCamera& cam, int64_t frame, core::ToFFrame* out,
                                  std::vector<scenes::Ray>* ray_log = nullptr) {
  Fixture& f = GetFixture();
  sensors::Exposure exposure;
  exposure.time_s = kPoseTime_s;
  exposure.frame_index = frame;
  exposure.seed = f.scenario.seed;
  exposure.sensor_id = static_cast<uint64_t>(f.tof_index);
  sensors::ToFRenderStats stats;
  stats.ray_log = ray_log;
  cam.Render(
      f.world, f.scene.get(), *f.motion,
      [&](const scenes::WorldPose& pose) { return f.rig->X_WS(f.world, pose, f.tof_index); },
      exposure, kThreads, out, &stats, WorkspaceOf(cam));
  return stats;
}

sensors::ThermalRenderStats RenderThermal(const sensors::ThermalCamera& cam, int64_t frame,
                                          core::ThermalFrame* out,
                                          std::vector<scenes::Ray>* ray_log = nullptr) {
  Fixture& f = GetFixture();
  sensors::Exposure exposure;
  exposure.time_s = kPoseTime_s;
  exposure.frame_index = frame;
  exposure.seed = f.scenario.seed;
  exposure.sensor_id = static_cast<uint64_t>(f.thermal_index);
  sensors::ThermalRenderStats stats;
  stats.ray_log = ray_log;
  cam.Render(
      f.world, f.scene.get(), *f.motion,
      [&](const scenes::WorldPose& pose) { return f.rig->X_WS(f.world, pose, f.thermal_index); },
      exposure, kThreads, out, nullptr, &stats, WorkspaceOf(cam));
  return stats;
}

sensors::StructuredLightRenderStats RenderKinect(int64_t frame, core::StructuredLightFrame* out,
                                                 std::vector<scenes::Ray>* ray_log = nullptr) {
  Fixture& f = GetFixture();
  sensors::Exposure exposure;
  exposure.time_s = kPoseTime_s;
  exposure.frame_index = frame;
  exposure.seed = f.scenario.seed;
  exposure.sensor_id = static_cast<uint64_t>(f.kinect_index);
  sensors::StructuredLightRenderStats stats;
  stats.ray_log = ray_log;
  f.kinect->Render(
      f.world, f.scene.get(), *f.motion,
      [&](const scenes::WorldPose& pose) { return f.rig->X_WS(f.world, pose, f.kinect_index); },
      exposure, kThreads, out, &stats, nullptr, WorkspaceOf(*f.kinect));
  return stats;
}

double BareEmbree(const scenes::RayScene& scene, const std::vector<scenes::Ray>& rays) {
  return bench::BareEmbree(scene, rays, kThreads);
}

// Frame rate, rays and the bare-Embree ratio of one pipeline; `render(frame)` renders one frame
// and returns its ray count. The benchmark's own time covers the pipeline only.
template <typename RenderFn>
void PipelineVsBare(benchmark::State& state, const std::vector<scenes::Ray>& rays,
                    const RenderFn& render) {
  Fixture& f = GetFixture();
  double pipeline_s = 0, bare_s = 0, rays_total = 0;
  int64_t frame = 0;
  for (auto _ : state) {
    const bool bare_first = frame % 2 == 0;
    if (bare_first) {
      state.PauseTiming();
      const Clock::time_point t0 = Clock::now();
      benchmark::DoNotOptimize(BareEmbree(*f.scene, rays));
      bare_s += Seconds(t0, Clock::now());
      state.ResumeTiming();
    }
    const Clock::time_point t0 = Clock::now();
    rays_total += static_cast<double>(render(frame));
    pipeline_s += Seconds(t0, Clock::now());
    if (!bare_first) {
      state.PauseTiming();
      const Clock::time_point t1 = Clock::now();
      benchmark::DoNotOptimize(BareEmbree(*f.scene, rays));
      bare_s += Seconds(t1, Clock::now());
      state.ResumeTiming();
    }
    ++frame;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fps"] = n / pipeline_s;
  state.counters["ms_per_frame"] = 1e3 * pipeline_s / n;
  state.counters["rays_per_frame"] = rays_total / n;
  state.counters["pipeline_rays_per_s"] = rays_total / pipeline_s;
  state.counters["bare_rays_per_s"] = n * static_cast<double>(rays.size()) / bare_s;
  state.counters["ratio"] =
      state.counters["pipeline_rays_per_s"] / state.counters["bare_rays_per_s"];
  state.counters["bare_fps"] = n / bare_s;
}

void BM_ToFMist(benchmark::State& state) {
  Fixture& f = GetFixture();
  core::ToFFrame frame;
  std::vector<scenes::Ray> rays;
  const sensors::ToFRenderStats first = RenderToF(*f.tof_mist, -1, &frame, &rays);
  PipelineVsBare(state, rays, [&](int64_t i) { return RenderToF(*f.tof_mist, i, &frame).rays; });
  const double buckets = 4.0 * frame.width() * frame.height();
  state.counters["edge_fraction"] = static_cast<double>(first.edge_pixels) / buckets;
  state.counters["lamp_rays_per_frame"] = static_cast<double>(first.lamp_rays);
  state.counters["ray_range_m"] = f.tof_mist->RayRange_m();
  state.counters["predicted_corner_fraction"] = static_cast<double>(first.predicted_corners) /
                                                (3.0 * (frame.width() + 1) * (frame.height() + 1));
}
BENCHMARK(BM_ToFMist)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// Thermal frames in mist (the ToF benchmark's) and, as the default scenario has it, in clear
// air, where the rock's texture and every edge keep their full contrast.
void ThermalVsBareEmbree(benchmark::State& state, const sensors::ThermalCamera& cam) {
  core::ThermalFrame frame;
  std::vector<scenes::Ray> rays;
  const sensors::ThermalRenderStats first = RenderThermal(cam, -1, &frame, &rays);
  PipelineVsBare(state, rays, [&](int64_t i) { return RenderThermal(cam, i, &frame).rays; });
  state.counters["edge_fraction"] =
      static_cast<double>(first.edge_pixels) / static_cast<double>(first.pixels);
  state.counters["texture_fraction"] =
      static_cast<double>(first.texture_pixels) / static_cast<double>(first.pixels);
  state.counters["refined_fraction"] =
      static_cast<double>(first.refined_pixels) / static_cast<double>(first.pixels);
  state.counters["reflection_rays_per_frame"] = static_cast<double>(first.reflection_rays);
}
void BM_ThermalVsBareEmbree(benchmark::State& state) {
  ThermalVsBareEmbree(state, *GetFixture().thermal);
}
BENCHMARK(BM_ThermalVsBareEmbree)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
void BM_ThermalClearAir(benchmark::State& state) {
  ThermalVsBareEmbree(state, *GetFixture().thermal_clear);
}
BENCHMARK(BM_ThermalClearAir)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_KinectVsBareEmbree(benchmark::State& state) {
  core::StructuredLightFrame frame;
  std::vector<scenes::Ray> rays;
  RenderKinect(-1, &frame, &rays);
  PipelineVsBare(state, rays, [&](int64_t i) { return RenderKinect(i, &frame).rays; });
}
BENCHMARK(BM_KinectVsBareEmbree)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// A variant's frame time over the plain mist frame's, alternating the two in each iteration.
void CostFactor(benchmark::State& state, const sensors::ToFCamera& variant) {
  Fixture& f = GetFixture();
  core::ToFFrame frame;
  double base_s = 0, variant_s = 0, rays_total = 0;
  int64_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Clock::time_point t0 = Clock::now();
    RenderToF(*f.tof_mist, i, &frame);
    base_s += Seconds(t0, Clock::now());
    state.ResumeTiming();
    const Clock::time_point t1 = Clock::now();
    rays_total += static_cast<double>(RenderToF(variant, i, &frame).rays);
    variant_s += Seconds(t1, Clock::now());
    ++i;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fps"] = n / variant_s;
  state.counters["ms_per_frame"] = 1e3 * variant_s / n;
  state.counters["mist_ms_per_frame"] = 1e3 * base_s / n;
  state.counters["rays_per_frame"] = rays_total / n;
  state.counters["cost_factor"] = variant_s / base_s;
}

void BM_ToFLocalCloudCost(benchmark::State& state) { CostFactor(state, *GetFixture().tof_cloud); }
BENCHMARK(BM_ToFLocalCloudCost)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_ToFMultipathCost(benchmark::State& state) {
  CostFactor(state, *GetFixture().tof_multipath);
}
BENCHMARK(BM_ToFMultipathCost)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// One ToF (mist) and one thermal frame per iteration, as the rig renders them at 30 Hz, and with
// a Kinect frame too: the default rig's three sensors (earlier goals: >= 30 and >= 10 fps).
void RigFrames(benchmark::State& state, bool with_kinect) {
  Fixture& f = GetFixture();
  core::ToFFrame tof;
  core::ThermalFrame thermal;
  core::StructuredLightFrame kinect;
  double rays_total = 0;
  int64_t i = 0;
  for (auto _ : state) {
    rays_total += static_cast<double>(RenderToF(*f.tof_mist, i, &tof).rays);
    rays_total += static_cast<double>(RenderThermal(*f.thermal, i, &thermal).rays);
    if (with_kinect) rays_total += static_cast<double>(RenderKinect(i, &kinect).rays);
    ++i;
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays_per_frame"] = rays_total / static_cast<double>(state.iterations());
}

void BM_ToFPlusThermal(benchmark::State& state) { RigFrames(state, false); }
BENCHMARK(BM_ToFPlusThermal)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_ToFThermalKinect(benchmark::State& state) { RigFrames(state, true); }
BENCHMARK(BM_ToFThermalKinect)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace tofir

BENCHMARK_MAIN();
