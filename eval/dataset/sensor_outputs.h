// The measurement files each sensor type writes into a frame folder, next to the ground truth:
//   tof               <sensor>_{distance_mm,depth_mm,amplitude,confidence,bucket0..3}.png,
//                     <sensor>_points.ply
//   thermal           <sensor>_cK.png (radiometric) or <sensor>_counts.png (relative),
//                     <sensor>_preview.png
//   structured_light  <sensor>_depth_mm.png
// One class per type behind one interface, chosen by the preset's `type`.
#pragma once

#include <memory>
#include <string>

#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir::eval {

// What one sensor needs to render a frame.
struct SensorFrameRequest {
  const scenes::World* world = nullptr;
  scenes::RayScene* scene = nullptr;
  const scenes::PoseSource* poses = nullptr;
  sensors::CameraPoseFn X_WC;  // camera in the world for a world pose
  double time_s = 0;           // the frame time plus the sensor's time offset
  int64_t frame_index = 0;
  uint64_t seed = 0;
  uint64_t sensor_id = 0;  // index in the rig
  int threads = 0;
};

class SensorOutput {
 public:
  virtual ~SensorOutput() = default;
  // Renders the frame and writes its files as `prefix` + "_<product>.<ext>".
  virtual void RenderAndWrite(const SensorFrameRequest& request, const std::string& prefix) = 0;
};

// The writer for a preset's type; nullptr for types without a measurement model.
std::unique_ptr<SensorOutput> MakeSensorOutput(const sensors::SensorPreset& preset,
                                               const sensors::ParticipatingMedium& medium);

}  // namespace tofir::eval
