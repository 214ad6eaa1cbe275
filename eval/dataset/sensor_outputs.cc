#include "eval/dataset/sensor_outputs.h"

#include <sstream>
#include <type_traits>

#include "io/png_io.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"

namespace tofir::eval {
namespace {

// The exposure of a sensor type from a request; the ToF camera names its start `start_s`.
template <typename Exposure>
Exposure MakeExposure(const SensorFrameRequest& r) {
  Exposure e;
  if constexpr (std::is_same_v<Exposure, sensors::ToFExposure>) {
    e.start_s = r.time_s;
  } else {
    e.time_s = r.time_s;
  }
  e.frame_index = r.frame_index;
  e.seed = r.seed;
  e.sensor_id = r.sensor_id;
  return e;
}

class ToFOutput : public SensorOutput {
 public:
  ToFOutput(const sensors::SensorPreset& preset, const sensors::ParticipatingMedium& medium)
      : camera_(sensors::ToFParameters::FromPreset(preset), medium) {}

  void RenderAndWrite(const SensorFrameRequest& r, const std::string& prefix) override {
    core::ToFFrame frame;
    camera_.Render(*r.world, r.scene, *r.poses, r.X_WC, MakeExposure<sensors::ToFExposure>(r),
                   r.threads, &frame);
    const sensors::ToFPngImages png = sensors::ToFFrameToPngImages(frame);
    io::WritePng16(prefix + "_distance_mm.png", png.distance_mm);
    io::WritePng16(prefix + "_depth_mm.png", png.depth_mm);
    io::WritePng16(prefix + "_amplitude.png", png.amplitude);
    io::WritePng16(prefix + "_confidence.png", png.confidence);
    for (int k = 0; k < 4; ++k) {
      io::WritePng16(prefix + "_bucket" + std::to_string(k) + ".png", png.bucket[k]);
    }
    std::ostringstream ply;
    sensors::WritePointCloudPly(frame, ply);
    io::WriteFileAtomic(prefix + "_points.ply", ply.str());
  }

 private:
  sensors::ToFCamera camera_;
};

class ThermalOutput : public SensorOutput {
 public:
  ThermalOutput(const sensors::SensorPreset& preset, const sensors::ParticipatingMedium& medium)
      : camera_(sensors::ThermalParameters::FromPreset(preset), medium) {}

  void RenderAndWrite(const SensorFrameRequest& r, const std::string& prefix) override {
    core::ThermalFrame frame;
    camera_.Render(*r.world, r.scene, *r.poses, r.X_WC, MakeExposure<sensors::ThermalExposure>(r),
                   r.threads, &frame);
    const sensors::ThermalPngImages png = sensors::ThermalFrameToPngImages(frame);
    if (frame.mode == core::ThermalMode::kRadiometric) {
      io::WritePng16(prefix + "_cK.png", png.centi_kelvin);
    } else {
      io::WritePng16(prefix + "_counts.png", png.counts);
    }
    io::WritePng8(prefix + "_preview.png", png.preview);
  }

 private:
  sensors::ThermalCamera camera_;
};

class StructuredLightOutput : public SensorOutput {
 public:
  StructuredLightOutput(const sensors::SensorPreset& preset,
                        const sensors::ParticipatingMedium& medium)
      : camera_(sensors::StructuredLightParameters::FromPreset(preset), medium) {}

  void RenderAndWrite(const SensorFrameRequest& r, const std::string& prefix) override {
    core::StructuredLightFrame frame;
    camera_.Render(*r.world, r.scene, *r.poses, r.X_WC,
                   MakeExposure<sensors::StructuredLightExposure>(r), r.threads, &frame);
    io::WritePng16(prefix + "_depth_mm.png", sensors::StructuredLightDepthMillimetres(frame));
  }

 private:
  sensors::StructuredLightCamera camera_;
};

}  // namespace

std::unique_ptr<SensorOutput> MakeSensorOutput(const sensors::SensorPreset& preset,
                                               const sensors::ParticipatingMedium& medium) {
  if (preset.type == "tof") return std::make_unique<ToFOutput>(preset, medium);
  if (preset.type == "thermal") return std::make_unique<ThermalOutput>(preset, medium);
  if (preset.type == "structured_light") {
    return std::make_unique<StructuredLightOutput>(preset, medium);
  }
  return nullptr;
}

}  // namespace tofir::eval
