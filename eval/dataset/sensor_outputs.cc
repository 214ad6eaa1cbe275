#include "eval/dataset/sensor_outputs.h"

#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"
#include "sensor_models/tof/tof_point_cloud.h"

namespace tofir::eval {
namespace {

void WriteToFFiles(const sensors::SensorFrame& sensor_frame,
                   const sensors::GroundTruthImages& truth, const std::string& prefix) {
  const core::ToFFrame& frame = std::get<core::ToFFrame>(sensor_frame);
  const sensors::ToFPngImages png = sensors::ToFFrameToPngImages(frame);
  io::WritePng16(prefix + "_distance_mm.png", png.distance_mm);
  io::WritePng16(prefix + "_depth_mm.png", png.depth_mm);
  io::WritePng16(prefix + "_amplitude.png", png.amplitude);
  io::WritePng16(prefix + "_confidence.png", png.confidence);
  for (int k = 0; k < 4; ++k) {
    io::WritePng16(prefix + "_bucket" + std::to_string(k) + ".png", png.bucket[k]);
  }
  std::ostringstream ply;
  sensors::WritePointCloudPly(frame, truth.distance_m, ply);
  io::WriteFileAtomic(prefix + "_points.ply", ply.str());
}

void WriteThermalFiles(const sensors::SensorFrame& sensor_frame, const sensors::GroundTruthImages&,
                       const std::string& prefix) {
  const core::ThermalFrame& frame = std::get<core::ThermalFrame>(sensor_frame);
  const sensors::ThermalPngImages png = sensors::ThermalFrameToPngImages(frame);
  if (frame.mode == core::ThermalMode::kRadiometric) {
    io::WritePng16(prefix + "_cK.png", png.centi_kelvin);
  } else {
    io::WritePng16(prefix + "_counts.png", png.counts);
  }
  io::WritePng8(prefix + "_preview.png", png.preview);
}

void WriteStructuredLightFiles(const sensors::SensorFrame& sensor_frame,
                               const sensors::GroundTruthImages&, const std::string& prefix) {
  const core::StructuredLightFrame& frame = std::get<core::StructuredLightFrame>(sensor_frame);
  io::WritePng16(prefix + "_depth_mm.png", sensors::StructuredLightDepthMillimetres(frame));
}

}  // namespace

const std::map<std::string, SensorFileWriter>& SensorFileWriters() {
  static const std::map<std::string, SensorFileWriter> writers = {
      {"structured_light", WriteStructuredLightFiles},
      {"thermal", WriteThermalFiles},
      {"tof", WriteToFFiles},
  };
  return writers;
}

SensorOutput::SensorOutput(std::unique_ptr<sensors::Sensor> sensor, SensorFileWriter write)
    : sensor_(std::move(sensor)),
      state_(sensor_->MakeState()),
      workspace_(sensor_->MakeWorkspace()),
      write_(write) {}

void SensorOutput::RenderAndWrite(const SensorFrameRequest& request,
                                  const sensors::GroundTruthImages& truth,
                                  const std::string& prefix) {
  if (!request.carry_state) state_ = sensor_->MakeState();
  frame_ = sensors::SensorFrame();  // every frame is rendered into a fresh one
  sensor_->Render(request.context, request.exposure, state_.get(), workspace_.get(), &frame_);
  write_(frame_, truth, prefix);
}

std::unique_ptr<SensorOutput> MakeSensorOutput(const sensors::SensorPreset& preset,
                                               const sensors::ParticipatingMedium& medium,
                                               sensors::RenderQuality quality) {
  std::unique_ptr<sensors::Sensor> sensor = sensors::MakeSensor(preset, medium, quality);
  if (sensor == nullptr) return nullptr;
  const auto writer = SensorFileWriters().find(preset.type);
  TOFIR_CHECK(writer != SensorFileWriters().end());
  return std::make_unique<SensorOutput>(std::move(sensor), writer->second);
}

}  // namespace tofir::eval
