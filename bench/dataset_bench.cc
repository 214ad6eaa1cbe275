// Dataset throughput (issue 6 "Measured"): `tofir dataset` on the default scenario (ToF SR4000 +
// thermal A300 + Kinect v1, ground truth per sensor) written to a temporary folder on 2 threads,
// with the time split per stage; and the ground-truth cameras' rays/s against bare Embree.
//
//   ninja -C build tofir_dataset_bench && build/bench/tofir_dataset_bench --benchmark_format=json
//
// BM_Dataset/<sensors>/<frames>: one WriteDataset run of <frames> frames per iteration (all
// sensors, or one). Counters (per frame written unless named otherwise):
//   fps               frames/s of the frame loop (rendering, encoding, hashing, writing, records;
//                     goal >= 20 for all sensors); fps_command: the whole command, worlds built
//   bytes_per_frame   bytes of the frame files; files_per_frame: their number
//   gt_rays_per_frame one ray per pixel of each selected sensor
//   ms_gt_<sensor>    ground-truth camera and its 16-bit images
//   ms_render_<sensor> the sensor's measurement model and its images (PLY text included)
//   ms_labels         labels.json and calibration.yaml contents
//   ms_files          encoding, hashing and writing the frame's files (parallel, wall time) ...
//   ms_cpu_png_encode, ms_cpu_sha256, ms_cpu_file_write  ... CPU time, summed over its threads
//   ms_record         the frame's record; ms_build_worlds, ms_finish: per frame, amortised
// BM_PngSettings: one frame's PNGs encoded with tofir's settings and with OpenCV's level 3.
// BM_ToFPointCloudPly: the ASCII PLY of one ToF frame (inside ms_render_tof), CPU ms and bytes.
// BM_GroundTruth/<sensor>: GroundTruthCamera::Render of the default pose against a bare
// rtcIntersect1 loop over the same rays (GroundTruthCamera::MakeRays), timed in the same
// iterations, alternating which runs first: gt_rays_per_s, bare_rays_per_s, ratio = gt / bare.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bare_embree.h"
#include "core/paths.h"
#include "core/scenario.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/dataset/dataset_writer.h"
#include "eval/run/scenario_session.h"
#include "io/png_io.h"
#include "scenes/world/ray_scene.h"
#include "sensor_models/ground_truth/ground_truth_camera.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/rig.h"
#include "sensor_models/tof/tof_camera.h"
#include "sensor_models/tof/tof_point_cloud.h"

namespace tofir {
namespace {

constexpr int kThreads = 2;
constexpr double kPoseTime_s = 0.1;  // a frame of the dataset's first frames

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// A folder of its own under the system's temporary folder, removed when done.
class TempFolder {
 public:
  TempFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("tofir_dataset_bench_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void BM_Dataset(benchmark::State& state, std::vector<std::string> sensors) {
  const int64_t frames = state.range(0);
  eval::DatasetSummary total;
  double command_s = 0;
  uint64_t files = 0, gt_rays = 0;
  for (auto _ : state) {
    state.PauseTiming();
    TempFolder folder;
    eval::DatasetOptions o;
    o.source = core::DefaultScenarioPath();
    o.frames = frames;
    o.out = (folder.path() / "out").string();
    o.sensors = sensors;
    o.threads = kThreads;
    o.progress = nullptr;
    state.ResumeTiming();
    const eval::DatasetSummary s = eval::WriteDataset(o);
    state.PauseTiming();
    const sensors::Rig rig(core::LoadScenarioFile(o.source));
    const eval::FrameRecord first = eval::ManifestFrames(eval::ReadManifest(o.out)).front();
    files += first.files.size() * static_cast<uint64_t>(s.frames_written);
    for (int i = 0; i < rig.size(); ++i) {
      const std::string& name = rig.calibration().sensors[i].name;
      if (!s.ground_truth_s.count(name)) continue;
      const core::CameraIntrinsics& k = rig.presets()[i].intrinsics;
      gt_rays += static_cast<uint64_t>(k.width) * k.height * s.frames_written;
    }
    state.ResumeTiming();
    command_s += s.seconds;
    total.frames_written += s.frames_written;
    total.frame_bytes += s.frame_bytes;
    total.build_s += s.build_s;
    total.frames_s += s.frames_s;
    for (const auto& [name, t] : s.ground_truth_s) total.ground_truth_s[name] += t;
    for (const auto& [name, t] : s.render_s) total.render_s[name] += t;
    total.labels_s += s.labels_s;
    total.files_s += s.files_s;
    total.cpu_encode_s += s.cpu_encode_s;
    total.cpu_hash_s += s.cpu_hash_s;
    total.cpu_write_s += s.cpu_write_s;
    total.record_s += s.record_s;
    total.finish_s += s.finish_s;
  }
  const double n = static_cast<double>(total.frames_written);
  const auto ms = [&](double seconds) { return 1e3 * seconds / n; };
  state.counters["fps"] = n / (total.frames_s + total.record_s);
  state.counters["fps_command"] = n / command_s;
  state.counters["bytes_per_frame"] = static_cast<double>(total.frame_bytes) / n;
  state.counters["files_per_frame"] = static_cast<double>(files) / n;
  state.counters["gt_rays_per_frame"] = static_cast<double>(gt_rays) / n;
  for (const auto& [name, t] : total.ground_truth_s) state.counters["ms_gt_" + name] = ms(t);
  for (const auto& [name, t] : total.render_s) state.counters["ms_render_" + name] = ms(t);
  state.counters["ms_labels"] = ms(total.labels_s);
  state.counters["ms_files"] = ms(total.files_s);
  state.counters["ms_cpu_png_encode"] = ms(total.cpu_encode_s);
  state.counters["ms_cpu_sha256"] = ms(total.cpu_hash_s);
  state.counters["ms_cpu_file_write"] = ms(total.cpu_write_s);
  state.counters["ms_record"] = ms(total.record_s);
  state.counters["ms_build_worlds"] = ms(total.build_s);
  state.counters["ms_finish"] = ms(total.finish_s);
}

// The default world, posed at kPoseTime_s, and its rig's ground-truth cameras.
struct GroundTruthFixture {
  std::unique_ptr<eval::ScenarioSession> session;
  std::unique_ptr<scenes::RayScene> scene;
  scenes::WorldPose pose;
};

GroundTruthFixture& GetGroundTruthFixture() {
  static GroundTruthFixture* f = [] {
    auto* fx = new GroundTruthFixture;
    fx->session = std::make_unique<eval::ScenarioSession>(
        core::LoadScenarioFile(core::DefaultScenarioPath()));
    fx->scene = std::make_unique<scenes::RayScene>(fx->session->world());
    fx->pose = fx->session->PoseAt(kPoseTime_s);
    fx->scene->SetPose(fx->pose);
    return fx;
  }();
  return *f;
}

void BM_GroundTruth(benchmark::State& state, std::string sensor) {
  GroundTruthFixture& f = GetGroundTruthFixture();
  const sensors::Rig& rig = f.session->rig();
  int index = -1;
  for (int i = 0; i < rig.size(); ++i) {
    if (rig.calibration().sensors[i].name == sensor) index = i;
  }
  TOFIR_CHECK(index >= 0);
  const sensors::SensorPreset& preset = rig.presets()[index];
  const sensors::GroundTruthCamera camera(preset.intrinsics, preset.max_range_m);
  const core::Transform X_WC = rig.X_WS(f.session->world(), f.pose, index);
  std::vector<scenes::Ray> rays;
  camera.MakeRays(X_WC, 0.0f, &rays);
  sensors::GroundTruthImages images;
  double gt_s = 0, bare_s = 0;
  int64_t iteration = 0, hits = 0;
  for (auto _ : state) {
    const auto bare = [&] {
      const Clock::time_point t = Clock::now();
      benchmark::DoNotOptimize(bench::BareEmbree(*f.scene, rays, kThreads));
      bare_s += Seconds(t, Clock::now());
    };
    if (iteration % 2 == 0) bare();
    const Clock::time_point t = Clock::now();
    camera.Render(*f.scene, X_WC, kThreads, &images);
    gt_s += Seconds(t, Clock::now());
    if (iteration % 2 == 1) bare();
    ++iteration;
  }
  for (uint16_t id : images.instance.values()) hits += id != scenes::kNoInstance;
  const double n = static_cast<double>(state.iterations());
  const double ray_count = static_cast<double>(rays.size());
  state.counters["rays_per_frame"] = ray_count;
  state.counters["hit_fraction"] = static_cast<double>(hits) / ray_count;
  state.counters["ms_per_frame"] = 1e3 * gt_s / n;
  state.counters["gt_rays_per_s"] = n * ray_count / gt_s;
  state.counters["bare_rays_per_s"] = n * ray_count / bare_s;
  state.counters["ratio"] = bare_s / gt_s;
}

// The PNG images of one default-scenario frame (all sensors), as read back by OpenCV.
const std::vector<std::pair<std::string, cv::Mat>>& FramePngs() {
  static const auto* images = [] {
    auto* list = new std::vector<std::pair<std::string, cv::Mat>>;
    TempFolder folder;
    eval::ScenarioSession session(core::LoadScenarioFile(core::DefaultScenarioPath()));
    session.WriteFrame(kPoseTime_s, 0, (folder.path() / "frame").string(), kThreads);
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder.path())) {
      if (entry.path().extension() != ".png") continue;
      list->emplace_back(entry.path().filename().string(),
                         cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED));
    }
    return list;
  }();
  return *images;
}

// BM_PngSettings: the frame's PNGs encoded on one thread by tofir (io/png_io.h: OpenCV's fast
// path, through io::FileBatch, so hashing and writing are included) against OpenCV at compression
// level 3 (libpng's adaptive filters; tofir's setting before): CPU ms and bytes of each, per frame.
void BM_PngSettings(benchmark::State& state) {
  const auto& images = FramePngs();
  double raw_bytes = 0;
  for (const auto& [name, mat] : images) {
    raw_bytes += static_cast<double>(mat.total() * mat.elemSize());
  }
  double now_s = 0, level3_s = 0, now_bytes = 0, level3_bytes = 0;
  for (auto _ : state) {
    TempFolder folder;
    std::filesystem::create_directories(folder.path());
    const std::clock_t t0 = std::clock();
    {
      io::FileBatch batch;
      for (const auto& [name, mat] : images) {
        const std::string path = (folder.path() / name).string();
        if (mat.depth() == CV_16U) {
          core::ImageU16 image(mat.cols, mat.rows);
          std::memcpy(image.data(), mat.data, image.size() * sizeof(uint16_t));
          io::WritePng16(path, image);
        } else {
          core::ImageU8 image(mat.cols, mat.rows, mat.channels());
          cv::Mat rgb = mat;
          if (mat.channels() == 3) cv::cvtColor(mat, rgb, cv::COLOR_BGR2RGB);
          std::memcpy(image.data(), rgb.data, image.size());
          io::WritePng8(path, image);
        }
      }
      for (const io::WrittenFile& f : batch.Commit(1)) now_bytes += static_cast<double>(f.bytes);
    }
    const std::clock_t t1 = std::clock();
    for (const auto& [name, mat] : images) {
      std::vector<uchar> bytes;
      cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3});
      level3_bytes += static_cast<double>(bytes.size());
    }
    const std::clock_t t2 = std::clock();
    now_s += static_cast<double>(t1 - t0) / CLOCKS_PER_SEC;
    level3_s += static_cast<double>(t2 - t1) / CLOCKS_PER_SEC;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["images"] = static_cast<double>(images.size());
  state.counters["raw_bytes"] = raw_bytes;
  state.counters["bytes_now"] = now_bytes / n;
  state.counters["bytes_level3"] = level3_bytes / n;
  state.counters["cpu_ms_now"] = 1e3 * now_s / n;
  state.counters["cpu_ms_level3"] = 1e3 * level3_s / n;
  state.counters["speedup"] = level3_s / now_s;
}

// BM_ToFPointCloudPly: the ASCII PLY of one default-scenario ToF frame (part of ms_render_tof):
// CPU ms per frame, bytes and points.
void BM_ToFPointCloudPly(benchmark::State& state) {
  GroundTruthFixture& f = GetGroundTruthFixture();
  const sensors::Rig& rig = f.session->rig();
  int index = -1;
  for (int i = 0; i < rig.size(); ++i) {
    if (rig.presets()[i].type == "tof" && index < 0) index = i;
  }
  TOFIR_CHECK(index >= 0);
  const sensors::ToFCamera camera(sensors::ToFParameters::FromPreset(rig.presets()[index]),
                                  sensors::ParticipatingMedium());
  sensors::Exposure exposure;
  exposure.time_s = kPoseTime_s;
  exposure.seed = f.session->scenario().seed;
  exposure.sensor_id = static_cast<uint64_t>(index);
  core::ToFFrame frame;
  camera.Render(
      f.session->world(), f.scene.get(), f.session->poses(),
      [&](const scenes::WorldPose& pose) { return rig.X_WS(f.session->world(), pose, index); },
      exposure, kThreads, &frame);
  const core::ImageF truth =
      f.session->RenderGroundTruth(kPoseTime_s, kThreads)[static_cast<std::size_t>(index)]
          .distance_m;
  double cpu_s = 0, bytes = 0;
  for (auto _ : state) {
    const std::clock_t t = std::clock();
    std::ostringstream ply;
    sensors::WritePointCloudPly(frame, truth, ply);
    bytes = static_cast<double>(ply.str().size());
    cpu_s += static_cast<double>(std::clock() - t) / CLOCKS_PER_SEC;
  }
  int64_t points = 0;
  for (float d : frame.distance_m.values()) points += std::isfinite(d) ? 1 : 0;
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu_s / static_cast<double>(state.iterations());
  state.counters["bytes"] = bytes;
  state.counters["points"] = static_cast<double>(points);
}

void RegisterAll() {
  constexpr int64_t kFrames = 8;
  for (const char* sensors : {"all", "tof", "thermal", "kinect"}) {
    std::vector<std::string> names;
    if (std::string(sensors) != "all") names.push_back(sensors);
    benchmark::RegisterBenchmark((std::string("BM_Dataset/") + sensors).c_str(), BM_Dataset, names)
        ->Arg(kFrames)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("BM_PngSettings", BM_PngSettings)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ToFPointCloudPly", BM_ToFPointCloudPly)
      ->Unit(benchmark::kMillisecond);
  for (const char* sensor : {"tof", "thermal", "kinect"}) {
    benchmark::RegisterBenchmark((std::string("BM_GroundTruth/") + sensor).c_str(), BM_GroundTruth,
                                 std::string(sensor))
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace
}  // namespace tofir

int main(int argc, char** argv) {
  tofir::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
