// The measurement files each sensor type writes into a frame folder, next to the ground truth:
//   tof               <sensor>_{distance_mm,depth_mm,amplitude,confidence,bucket0..3}.png,
//                     <sensor>_points.ply
//   thermal           <sensor>_cK.png (radiometric) or <sensor>_counts.png (relative),
//                     <sensor>_preview.png
//   structured_light  <sensor>_depth_mm.png
// The sensor comes from sensors::MakeSensor and its file writer from SensorFileWriters, both by
// the preset's `type`.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sensor_models/ground_truth/ground_truth_camera.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/sensor.h"

namespace tofir::eval {

// What one sensor needs to render a frame.
struct SensorFrameRequest {
  sensors::RenderContext context;  // world, scene, poses, camera pose, threads
  sensors::Exposure exposure;      // time: the frame time plus the sensor's time offset
  // true: the sensor's state carries over from its previous frame (`tofir run`: thermal
  // bolometer lag and AGC smoothing); false: the frame renders from a fresh state (datasets,
  // `tofir render`: every frame independent).
  bool carry_state = false;
};

// Writes a sensor frame's files as `prefix` + "_<product>.<ext>"; `truth` is the ground truth of
// the same camera and frame (the ToF point cloud flags its phase-wrapped points from it).
using SensorFileWriter = void (*)(const sensors::SensorFrame& frame,
                                  const sensors::GroundTruthImages& truth,
                                  const std::string& prefix);
// The file writer of each sensor type with a measurement model, by preset `type` (one line per
// type, as sensors::SensorRegistry).
const std::map<std::string, SensorFileWriter>& SensorFileWriters();

// One rig sensor: its model, the state and workspace it renders with, and its file writer.
class SensorOutput {
 public:
  SensorOutput(std::unique_ptr<sensors::Sensor> sensor, SensorFileWriter write);
  // Renders the frame and writes its files as `prefix` + "_<product>.<ext>".
  void RenderAndWrite(const SensorFrameRequest& request, const sensors::GroundTruthImages& truth,
                      const std::string& prefix);
  // The intervals the sensor integrates over, relative to its exposure time.
  std::vector<sensors::ExposureWindow> ExposureWindows() const {
    return sensor_->ExposureWindows();
  }
  // The frame the latest RenderAndWrite made (the closed loop's input).
  const sensors::SensorFrame& frame() const { return frame_; }

 private:
  std::unique_ptr<sensors::Sensor> sensor_;
  std::unique_ptr<sensors::SensorState> state_;  // carried between frames (carry_state)
  std::unique_ptr<sensors::SensorWorkspace> workspace_;
  SensorFileWriter write_;
  sensors::SensorFrame frame_;
};

// The output of a preset's type, its sensor at `quality`; nullptr for types without a
// measurement model.
std::unique_ptr<SensorOutput> MakeSensorOutput(const sensors::SensorPreset& preset,
                                               const sensors::ParticipatingMedium& medium,
                                               sensors::RenderQuality quality);

}  // namespace tofir::eval
