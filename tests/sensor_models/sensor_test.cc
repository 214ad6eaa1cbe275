// Tests of the sensor interface (sensor_models/sensor.h): the registry makes every shipped
// preset's sensor, the exposure windows, and one parameterised suite over every sensor model
// (ToF SR4000, thermal A300, Kinect structured light) for the properties they share through the
// interface: 1 and N threads and a reused workspace give the bytes of a fresh render, clear and
// in mist; the exposure seed keys the noise and nothing else; adaptive sampling agrees with the
// sensor's brute-force mode within the tolerance of its own tests. The render qualities: draft
// traces one camera ray per pixel, standard is the preset's own sampling, reference brute force.
// The thermal state carries the bolometer lag.
#include "sensor_models/sensor.h"
#include "tests/inline_world.h"
#include "tests/sensor_models/frame_comparison.h"
#include "tests/sensor_models/sensor_test_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/render_quality.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {
namespace {

using testing::CameraAtOrigin;
using testing::NoMotion;

// Two boxes at different depths and temperatures in front of a wall at 3 m, and a small tilted
// box up and to the right of the image centre: depth edges, slanted faces and temperature edges
// for every sensor's adaptive paths. The image centre sees the near box; the bottom-right corner
// sees the wall. `box_c` is the boxes' temperature in Celsius.
scenes::World MakeWorld(const std::string& box_c = "31.85") {
  const std::string box =
      "material: blackbody, reflectance_nir: 0.5, emissivity: 0.95, "
      "temperature_c: " +
      box_c;
  return testing::WorldFromYaml(R"(name: sensor_suite
seed: 3
world:
  type: primitives
  air_temperature_c: 20
  objects:
    - {name: wall, shape: box, size_m: [0.1, 60, 60], pose_m: [3.05, 0, 0], material: blackbody,
       reflectance_nir: 0.5, emissivity: 0.95, temperature_c: 20}
    - {name: near_box, shape: box, size_m: [0.4, 0.5, 0.6], pose_m: [1.8, 0.2, 0.1], )" +
                                box +
                                R"(}
    - {name: far_box, shape: box, size_m: [0.3, 0.3, 0.3], pose_m: [2.4, -0.4, -0.2], )" +
                                box +
                                R"(}
    - {name: tilted_box, shape: box, size_m: [0.1, 0.15, 0.15], pose_m: [1.2, -0.17, 0.12],
       rpy_deg: [10, 20, 30], )" +
                                box + R"(}
)")
      .world;
}

Exposure MakeExposure(int64_t frame_index, double time_s = 0, uint64_t seed = 17) {
  Exposure e;
  e.time_s = time_s;
  e.frame_index = frame_index;
  e.seed = seed;
  e.sensor_id = 1;
  return e;
}

// The bytes of every image of a sensor frame, in a fixed order.
std::vector<uint8_t> FrameBytes(const SensorFrame& frame) {
  std::vector<uint8_t> bytes;
  auto add = [&](const auto& image) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(image.data());
    bytes.insert(bytes.end(), p, p + image.values().size() * sizeof(*image.data()));
  };
  if (const auto* tof = std::get_if<core::ToFFrame>(&frame)) {
    add(tof->distance_m);
    add(tof->amplitude_e);
    add(tof->confidence);
    for (const core::ImageF& b : tof->bucket_e) add(b);
  } else if (const auto* thermal = std::get_if<core::ThermalFrame>(&frame)) {
    add(thermal->counts);
    add(thermal->temperature_K);
  } else {
    const auto& sl = std::get<core::StructuredLightFrame>(frame);
    add(sl.depth_m);
    add(sl.disparity_px);
    add(sl.valid);
  }
  return bytes;
}

TEST(SensorRegistryTest, MakesEveryTypeAndNothingElse) {
  for (const char* type : {"tof", "thermal", "structured_light"}) {
    EXPECT_EQ(SensorRegistry().count(type), 1u) << type;
  }
  SensorPreset other = LoadSensorPreset("sr4000");
  other.type = "lidar";
  EXPECT_EQ(MakeSensor(other, {}), nullptr);
  const std::unique_ptr<Sensor> tof = MakeSensor(LoadSensorPreset("sr4000"), {});
  ASSERT_NE(tof, nullptr);
  EXPECT_NE(dynamic_cast<const ToFCamera*>(tof.get()), nullptr);
  const std::unique_ptr<Sensor> thermal = MakeSensor(LoadSensorPreset("flir_a300"), {});
  ASSERT_NE(thermal, nullptr);
  EXPECT_NE(dynamic_cast<const ThermalCamera*>(thermal.get()), nullptr);
  EXPECT_NE(dynamic_cast<ThermalState*>(thermal->MakeState().get()), nullptr);
  EXPECT_EQ(tof->MakeState(), nullptr);
}

TEST(SensorTest, ToFWindowsAreItsFourBuckets) {
  const ToFParameters p = ToFParameters::FromPreset(LoadSensorPreset("sr4000"));
  const ToFCamera tof(p);
  const std::vector<ExposureWindow> windows = tof.ExposureWindows();
  ASSERT_EQ(windows.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    // Bucket k starts after k integrations and readouts and integrates for t_int.
    EXPECT_DOUBLE_EQ(windows[k].begin_s, k * (p.integration_time_s + p.readout_time_s));
    EXPECT_DOUBLE_EQ(windows[k].end_s, windows[k].begin_s + p.integration_time_s);
  }
  const std::unique_ptr<Sensor> kinect = MakeSensor(LoadSensorPreset("kinect_v1"), {});
  ASSERT_EQ(kinect->ExposureWindows().size(), 1u);
  EXPECT_EQ(kinect->ExposureWindows()[0].end_s, 0.0);
}

// One sensor model of the parameterised suite: its preset and, for sensors with a brute-force
// sampling mode, the sensor with its noise off and the check that an adaptive frame agrees with
// the brute-force one.
struct SensorCase {
  std::string model;
  std::function<std::unique_ptr<Sensor>(const SensorPreset&)> make_quiet;  // noise off
  // Expects adaptive frame `a` to agree with brute-force frame `b` of the preset's quiet sensor.
  std::function<void(const SensorPreset&, const SensorFrame& a, const SensorFrame& b)> expect_agree;
};

// The sensor of a preset with its noise off.
template <typename Camera, typename Parameters>
std::unique_ptr<Sensor> MakeQuiet(const SensorPreset& preset) {
  Parameters p = Parameters::FromPreset(preset);
  p.noise = false;
  return std::make_unique<Camera>(p);
}

const SensorCase kToF{
    "sr4000", MakeQuiet<ToFCamera, ToFParameters>,
    // Tolerance of ToFCameraTest.AdaptiveSamplingMatchesBruteForce: both use the same sub-pixel
    // strata; smooth pixels take the mean of their four corners instead of 16 jittered interior
    // points, which on a slanted face scatters by slope / (n^2 sqrt 12): within max(1 mm, a
    // quarter of the pixel's own temporal noise sigma_d), indistinguishable within the noise.
    [](const SensorPreset& preset, const SensorFrame& a, const SensorFrame& b) {
      testing::NoiseComparison c;
      testing::CompareWithinNoise(std::get<core::ToFFrame>(a), std::get<core::ToFFrame>(b),
                                  ToFParameters::FromPreset(preset).min_snr, /*amplitude=*/false,
                                  &c);
      EXPECT_GT(c.compared, 20000);  // of 176 x 144 pixels
    }};

const SensorCase kThermal{
    "flir_a300", MakeQuiet<ThermalCamera, ThermalParameters>,
    // Tolerance of ThermalCameraTest.AdaptiveSamplingMatchesSixteenSamplesPerPixel: supersampled
    // pixels trace the identical rays; smooth pixels differ by the corner mean against the
    // 16-point mean of one surface, bounded by the smoothness rule's radiance span of NETD/4
    // (x 1.1 below 30 C) plus one ADC step of 10 mK: NETD/2 per pixel, 2 mK on average.
    [](const SensorPreset& preset, const SensorFrame& a, const SensorFrame& b) {
      const testing::TemperatureDifference diff =
          testing::Compare(std::get<core::ThermalFrame>(a), std::get<core::ThermalFrame>(b));
      EXPECT_LT(diff.max_K, 0.5 * ThermalParameters::FromPreset(preset).netd_k);
      EXPECT_LT(diff.mean_K, 0.002);
    }};

const SensorCase kStructuredLight{"kinect_v1", nullptr, nullptr};  // one sampling mode only

std::string CaseName(const ::testing::TestParamInfo<SensorCase>& info) { return info.param.model; }

// GoogleTest prints a case (in failures and the test list) by its model.
void PrintTo(const SensorCase& c, std::ostream* os) { *os << c.model; }

// A frame of `sensor` from the camera at the origin in a still world, through the interface.
SensorFrame RenderStill(const Sensor& sensor, const scenes::World& world, int threads,
                        const Exposure& exposure, SensorWorkspace* workspace = nullptr) {
  scenes::RayScene scene(world);
  const NoMotion poses;
  const RenderContext context{&world, &scene, &poses,
                              [](const scenes::WorldPose&) { return CameraAtOrigin(); }, threads};
  SensorFrame frame;
  sensor.Render(context, exposure, nullptr, workspace, &frame);
  return frame;
}

class EverySensorTest : public ::testing::TestWithParam<SensorCase> {
 protected:
  void SetUp() override {
    preset_ = LoadSensorPreset(GetParam().model);
    sensor_ = MakeSensor(preset_, {});
    ASSERT_NE(sensor_, nullptr);
  }
  static SensorFrame Render(const Sensor& sensor, const scenes::World& world, int threads,
                            const Exposure& exposure, SensorWorkspace* workspace = nullptr) {
    return RenderStill(sensor, world, threads, exposure, workspace);
  }
  SensorPreset preset_;
  std::unique_ptr<Sensor> sensor_;
};

// Clear and in homogeneous mist (visibility 20 m: backscatter, extinction and, for the Kinect,
// pattern contrast), with noise on: 1, 3 and 4 threads and a workspace that rendered another
// frame before give the bytes of a fresh single-threaded render.
TEST_P(EverySensorTest, SameBytesForAnyThreadCountAndWorkspace) {
  const scenes::World world = MakeWorld();
  ParticipatingMedium mist;
  mist.AddHomogeneous(MediumType::kMist, 20);
  for (const ParticipatingMedium* medium : {static_cast<const ParticipatingMedium*>(nullptr),
                                            static_cast<const ParticipatingMedium*>(&mist)}) {
    const std::unique_ptr<Sensor> sensor =
        medium != nullptr ? MakeSensor(preset_, *medium) : MakeSensor(preset_, {});
    const std::vector<uint8_t> reference = FrameBytes(Render(*sensor, world, 1, MakeExposure(2)));
    ASSERT_FALSE(reference.empty());
    // A workspace that rendered another frame (another noise key) before, on 4 threads.
    const std::unique_ptr<SensorWorkspace> workspace = sensor->MakeWorkspace();
    const std::vector<uint8_t> other =
        FrameBytes(Render(*sensor, world, 4, MakeExposure(1), workspace.get()));
    EXPECT_NE(other, reference);  // the frame index keys the noise
    EXPECT_EQ(FrameBytes(Render(*sensor, world, 4, MakeExposure(2), workspace.get())), reference);
    EXPECT_EQ(FrameBytes(Render(*sensor, world, 3, MakeExposure(2))), reference);
  }
}

// The values of a frame's main image: ToF distance, thermal counts, structured-light depth.
std::vector<double> MainImage(const SensorFrame& frame) {
  std::vector<double> values;
  auto add = [&](const auto& image) {
    values.assign(image.values().begin(), image.values().end());
  };
  if (const auto* tof = std::get_if<core::ToFFrame>(&frame)) {
    add(tof->distance_m);
  } else if (const auto* thermal = std::get_if<core::ThermalFrame>(&frame)) {
    add(thermal->counts);
  } else {
    add(std::get<core::StructuredLightFrame>(frame).depth_m);
  }
  return values;
}

// The exposure seed keys the noise: the same seed gives the same frame from a fresh sensor;
// another seed gives another noise realisation, which moves more than a quarter of the pixels of
// the main image. ToF distances and thermal counts move nearly everywhere (0.99 and 0.95 of the
// pixels); the Kinect's depth is quantised to 1/8 px disparity steps, on which a new noise
// realisation leaves many pixels (it moves 0.45 of them).
TEST_P(EverySensorTest, ExposureSeedKeysTheNoise) {
  const scenes::World world = MakeWorld();
  const SensorFrame seed17 = Render(*sensor_, world, 2, MakeExposure(0));
  const std::unique_ptr<Sensor> again = MakeSensor(preset_, {});
  EXPECT_EQ(FrameBytes(Render(*again, world, 2, MakeExposure(0))), FrameBytes(seed17));
  const std::vector<double> a = MainImage(seed17);
  const std::vector<double> b = MainImage(Render(*sensor_, world, 2, MakeExposure(0, 0, 18)));
  ASSERT_EQ(a.size(), b.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    moved += a[i] != b[i] && !(std::isnan(a[i]) && std::isnan(b[i]));
  }
  std::printf("%s: seeds 17 and 18 differ in %.3f of the pixels\n", GetParam().model.c_str(),
              static_cast<double>(moved) / a.size());
  EXPECT_GT(moved, a.size() / 4);
}

INSTANTIATE_TEST_SUITE_P(Presets, EverySensorTest,
                         ::testing::Values(kToF, kThermal, kStructuredLight), CaseName);

// The sensors with a brute-force sampling mode (the preset's `sampling: brute_force`, noise off):
// the adaptive frame of the suite's scene agrees with it within the sensor's own tolerance.
class SampledSensorTest : public EverySensorTest {};

TEST_P(SampledSensorTest, AdaptiveSamplingMatchesBruteForce) {
  const scenes::World world = MakeWorld();
  SensorPreset brute = preset_;
  brute.parameters.at("sampling").text = "brute_force";
  const SensorFrame a = Render(*GetParam().make_quiet(preset_), world, 2, MakeExposure(0));
  const SensorFrame b = Render(*GetParam().make_quiet(brute), world, 2, MakeExposure(0));
  GetParam().expect_agree(preset_, a, b);
}

INSTANTIATE_TEST_SUITE_P(Presets, SampledSensorTest, ::testing::Values(kToF, kThermal), CaseName);

TEST(RenderQualityTest, NamesParseBack) {
  for (RenderQuality q :
       {RenderQuality::kDraft, RenderQuality::kStandard, RenderQuality::kReference}) {
    EXPECT_EQ(ParseRenderQuality(RenderQualityName(q)), q);
  }
  EXPECT_THROW(ParseRenderQuality("fast"), core::Error);
}

// A camera of a preset at a quality, as MakeSensor makes it, with its own Render (statistics).
template <typename Camera, typename Parameters>
Camera CameraAt(const std::string& model, RenderQuality quality) {
  Parameters p = Parameters::FromPreset(LoadSensorPreset(model));
  p.ApplyQuality(quality);
  return Camera(p);
}

// The suite's scene (static: nothing moves) from the camera at the origin.
struct StillScene {
  scenes::World world = MakeWorld();
  NoMotion poses;
  CameraPoseFn X_WC = [](const scenes::WorldPose&) { return CameraAtOrigin(); };
};

// Standard is the preset's own sampling: ApplyQuality(kStandard) changes no parameter, so
// MakeSensor's default and kStandard give the bytes of the camera made from the preset alone
// (tofir's outputs before --quality existed: scripts/output-hashes.sh checks those).
TEST(RenderQualityTest, StandardIsThePresetsOwnSampling) {
  const StillScene s;
  for (const char* model : {"sr4000", "flir_a300", "kinect_v1"}) {
    const SensorPreset preset = LoadSensorPreset(model);
    std::unique_ptr<Sensor> plain;
    if (preset.type == "tof") {
      ToFParameters p = ToFParameters::FromPreset(preset);
      p.ApplyQuality(RenderQuality::kStandard);
      EXPECT_EQ(p.sampling, ToFSampling::kAdaptive);
      EXPECT_EQ(p.samples_per_pixel, 16);
      plain = std::make_unique<ToFCamera>(ToFParameters::FromPreset(preset));
    } else if (preset.type == "thermal") {
      ThermalParameters p = ThermalParameters::FromPreset(preset);
      p.ApplyQuality(RenderQuality::kStandard);
      EXPECT_EQ(p.sampling, ThermalSampling::kAdaptive);
      EXPECT_EQ(p.samples_per_pixel, 16);
      plain = std::make_unique<ThermalCamera>(ThermalParameters::FromPreset(preset));
    } else {
      StructuredLightParameters p = StructuredLightParameters::FromPreset(preset);
      p.ApplyQuality(RenderQuality::kStandard);
      EXPECT_EQ(p.lateral_rays, LateralRays::kNearEdges);
      plain =
          std::make_unique<StructuredLightCamera>(StructuredLightParameters::FromPreset(preset));
    }
    const std::vector<uint8_t> bytes = FrameBytes(RenderStill(*plain, s.world, 2, MakeExposure(4)));
    EXPECT_EQ(FrameBytes(RenderStill(*MakeSensor(preset, {}), s.world, 2, MakeExposure(4))), bytes)
        << model;
    EXPECT_EQ(FrameBytes(RenderStill(*MakeSensor(preset, {}, RenderQuality::kStandard), s.world, 2,
                                     MakeExposure(4))),
              bytes)
        << model;
  }
}

// Draft ToF: exactly one pixel-centre ray per pixel in bucket 0 and none in buckets 1-3 of this
// still scene (their light is bucket 0's), no corners, no supersampled pixels; its frame is
// byte-identical to brute force with one sample, which traces every bucket (the still scene gives
// every bucket the same light). MakeSensor at kDraft makes that camera. Standard traces the
// (W + 1) x (H + 1) corners and 16 rays per edge pixel; reference 16 rays per pixel and bucket.
TEST(RenderQualityTest, ToFDraftTracesOneRayPerPixel) {
  const StillScene s;
  auto render = [&](const ToFCamera& camera, ToFRenderStats* stats) {
    core::ToFFrame frame;
    scenes::RayScene scene(s.world);
    camera.Render(s.world, &scene, s.poses, s.X_WC, MakeExposure(3), 2, &frame, stats);
    return frame;
  };
  const ToFCamera draft = CameraAt<ToFCamera, ToFParameters>("sr4000", RenderQuality::kDraft);
  ToFParameters one_sample = ToFParameters::FromPreset(LoadSensorPreset("sr4000"));
  one_sample.sampling = ToFSampling::kBruteForce;
  one_sample.samples_per_pixel = 1;
  ToFRenderStats d, b, st, ref;
  const core::ToFFrame draft_frame = render(draft, &d);
  const core::ToFFrame brute_frame = render(ToFCamera(one_sample), &b);
  render(CameraAt<ToFCamera, ToFParameters>("sr4000", RenderQuality::kStandard), &st);
  render(CameraAt<ToFCamera, ToFParameters>("sr4000", RenderQuality::kReference), &ref);
  const int64_t n_pix = 176 * 144;
  EXPECT_EQ(d.primary_rays, n_pix);
  EXPECT_EQ(d.rays, n_pix);  // no lamps, no multipath
  EXPECT_EQ(d.edge_pixels, 0);
  EXPECT_EQ(d.predicted_corners, 0);
  EXPECT_EQ(b.primary_rays, 4 * n_pix);
  EXPECT_EQ(FrameBytes(draft_frame), FrameBytes(brute_frame));
  EXPECT_EQ(
      FrameBytes(draft_frame),
      FrameBytes(RenderStill(*MakeSensor(LoadSensorPreset("sr4000"), {}, RenderQuality::kDraft),
                             s.world, 2, MakeExposure(3))));
  EXPECT_GT(st.edge_pixels, 0);
  EXPECT_EQ(st.primary_rays, 177 * 145 + 16 * st.edge_pixels);
  EXPECT_EQ(ref.primary_rays, 16 * 4 * n_pix);
  std::printf("ToF primary rays per pixel and frame: draft %.3f, standard %.3f, reference %.3f\n",
              static_cast<double>(d.primary_rays) / n_pix,
              static_cast<double>(st.primary_rays) / n_pix,
              static_cast<double>(ref.primary_rays) / n_pix);
}

// Draft thermal: one pixel-centre ray per padded pixel (no corners, no strata, quarters or
// textured patches); reference all 16 strata of every pixel; standard the corners and more.
TEST(RenderQualityTest, ThermalDraftTracesOneRayPerPixel) {
  const StillScene s;
  auto stats_of = [&](RenderQuality q) {
    const ThermalCamera camera = CameraAt<ThermalCamera, ThermalParameters>("flir_a300", q);
    core::ThermalFrame frame;
    scenes::RayScene scene(s.world);
    ThermalRenderStats stats;
    camera.Render(s.world, &scene, s.poses, s.X_WC, MakeExposure(3), 2, &frame, nullptr, &stats);
    return stats;
  };
  const ThermalRenderStats d = stats_of(RenderQuality::kDraft);
  const ThermalRenderStats st = stats_of(RenderQuality::kStandard);
  const ThermalRenderStats ref = stats_of(RenderQuality::kReference);
  EXPECT_EQ(d.primary_rays, d.pixels);
  EXPECT_EQ(d.edge_pixels + d.texture_pixels + d.refined_pixels, 0);
  EXPECT_EQ(ref.primary_rays, 16 * ref.pixels);
  EXPECT_GT(st.edge_pixels, 0);
  EXPECT_GT(st.primary_rays, d.primary_rays);  // the corners alone are (Wp + 1) x (Hp + 1)
  std::printf("thermal primary rays per pixel: draft %.3f, standard %.3f, reference %.3f\n",
              static_cast<double>(d.primary_rays) / d.pixels,
              static_cast<double>(st.primary_rays) / st.pixels,
              static_cast<double>(ref.primary_rays) / ref.pixels);
}

// Draft Kinect: the pixel-centre rays only, no lateral-noise rays (the projector's shadow rays
// stay: they are the model's per-pixel physics). Reference shifts every pixel's sample, standard
// only those near depth edges (docs/structured_light.md).
TEST(RenderQualityTest, KinectDraftTracesOneCameraRayPerPixel) {
  const StillScene s;
  auto render = [&](RenderQuality q, StructuredLightRenderStats* stats) {
    const StructuredLightCamera camera =
        CameraAt<StructuredLightCamera, StructuredLightParameters>("kinect_v1", q);
    core::StructuredLightFrame frame;
    scenes::RayScene scene(s.world);
    camera.Render(s.world, &scene, s.poses, s.X_WC, MakeExposure(3), 2, &frame, stats);
    return SensorFrame(frame);
  };
  StructuredLightRenderStats d, st, ref;
  const SensorFrame draft = render(RenderQuality::kDraft, &d);
  const SensorFrame standard = render(RenderQuality::kStandard, &st);
  const SensorFrame reference = render(RenderQuality::kReference, &ref);
  const int64_t n_pix = 640 * 480;
  EXPECT_EQ(d.primary_rays, n_pix);
  EXPECT_EQ(d.lateral_rays, 0);
  EXPECT_GT(d.shadow_rays, 0);
  EXPECT_GT(st.lateral_rays, 0);
  EXPECT_GE(ref.lateral_rays, n_pix);
  // Reference against standard: the same valid pixels; depths differ only where a shifted
  // sample crosses a crease of one object (same instance, off the centre's tangent plane) that
  // the centre samples one pixel apart did not flag as an edge. Measured: 10 pixels, on the
  // tilted box, by 1-2 disparity steps; bound: 1e-4 of the pixels.
  const auto& a = std::get<core::StructuredLightFrame>(reference);
  const auto& b = std::get<core::StructuredLightFrame>(standard);
  int differ = 0;
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    ASSERT_EQ(a.valid.data()[i], b.valid.data()[i]) << i;
    differ += a.valid.data()[i] && a.depth_m.data()[i] != b.depth_m.data()[i];
  }
  std::printf("Kinect reference and standard depths differ at %d pixels\n", differ);
  EXPECT_LE(differ, n_pix / 10000);
  EXPECT_NE(FrameBytes(draft), FrameBytes(standard));  // the depth edges no longer jitter
  std::printf("Kinect camera rays per pixel: draft %.3f, standard %.3f, reference %.3f\n",
              static_cast<double>(d.primary_rays + d.lateral_rays) / n_pix,
              static_cast<double>(st.primary_rays + st.lateral_rays) / n_pix,
              static_cast<double>(ref.primary_rays + ref.lateral_rays) / n_pix);
}

// The state carries the bolometer lag: after a frame of 305 K boxes, a frame of 325 K boxes one
// time constant later reads the box's radiance 1/e of the way back to the 305 K frame's
// (zero-order hold, docs/thermal.md), where a fresh state reads the 325 K box.
TEST(SensorTest, ThermalStateCarriesTheBolometerLag) {
  ThermalParameters p = ThermalParameters::FromPreset(LoadSensorPreset("flir_a300"));
  p.noise = false;
  const ThermalCamera camera(p);
  const NoMotion poses;
  auto render = [&](const scenes::World& world, double time_s, SensorState* state) {
    scenes::RayScene scene(world);
    SensorFrame frame;
    camera.Render(
        {&world, &scene, &poses, [](const scenes::WorldPose&) { return CameraAtOrigin(); }, 2},
        MakeExposure(0, time_s), state, nullptr, &frame);
    return std::get<core::ThermalFrame>(frame);
  };
  const scenes::World cool = MakeWorld("31.85"), warm = MakeWorld("51.85");  // 305, 325 K
  const core::ThermalFrame fresh_cool = render(cool, 0.0, nullptr);
  const core::ThermalFrame fresh_warm = render(warm, p.time_constant_s, nullptr);
  const std::unique_ptr<SensorState> state = camera.MakeState();
  render(cool, 0.0, state.get());
  const core::ThermalFrame lagged = render(warm, p.time_constant_s, state.get());
  // The image centre sees the near box. Radiance, not temperature, lags: compare radiances.
  const int u = p.intrinsics.width / 2, v = p.intrinsics.height / 2;
  auto radiance = [&](const core::ThermalFrame& f, int x, int y) {
    return camera.planck().Radiance(f.temperature_K.at(x, y));
  };
  const double fraction = (radiance(lagged, u, v) - radiance(fresh_warm, u, v)) /
                          (radiance(fresh_cool, u, v) - radiance(fresh_warm, u, v));
  // Tolerance: the 14-bit ADC step is 0.2 % of the 20 K radiance difference.
  EXPECT_NEAR(fraction, std::exp(-1.0), 0.01);
  // Where the scene did not change (the wall in the bottom-right corner), neither does the lag.
  const int x = p.intrinsics.width - 2, y = p.intrinsics.height - 2;
  ASSERT_EQ(fresh_cool.temperature_K.at(x, y), fresh_warm.temperature_K.at(x, y));
  EXPECT_EQ(lagged.temperature_K.at(x, y), fresh_warm.temperature_K.at(x, y));
}

}  // namespace
}  // namespace tofir::sensors
