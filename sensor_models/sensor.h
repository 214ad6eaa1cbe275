// The sensor interface (docs/sensors.md): every measurement model of the rig (ToF, thermal,
// structured light) behind one abstract class, made by name from a preset (as pbrt's
// `Camera::Create`), rendered with one exposure and one render context, into one sensor frame.
//
//   Exposure         which frame: time, frame index and the key of its random numbers
//   RenderContext    what the frame is rendered from: world, ray scene, poses, X_WC, threads
//   SensorState      what a sensor carries from frame to frame (held by the caller; thermal:
//                    bolometer lag and AGC smoothing; none for the others)
//   SensorWorkspace  scratch buffers sized once and reused between frames (held by the caller;
//                    never part of the result: a fresh workspace gives the same bytes)
//   SensorFrame      the sensor-kind frame of core/ (ToF, thermal or structured-light frame)
//
// Adding a sensor type: its .h/.cc with a class deriving from Sensor, one line in
// SensorRegistry() (sensor.cc), one test and one preset (docs/sensors.md). How hard a sensor
// samples its pixels is the RenderQuality it is made with (render_quality.h).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/depth_frame.h"
#include "core/error.h"
#include "core/math.h"
#include "core/thermal_frame.h"
#include "core/tof_frame.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/render_quality.h"
#include "sensor_models/rig/sensor_preset.h"

namespace tofir::sensors {

// The camera frame (OpenCV) in the world for a world pose: X_WC, e.g. Rig::X_WS.
using CameraPoseFn = std::function<core::Transform(const scenes::WorldPose&)>;

// Which frame to render and the key of its random numbers.
struct Exposure {
  double time_s = 0;  // exposure start: the ToF's bucket 0 starts integrating, the thermal and
                      // structured-light scene is posed at this time
  int64_t frame_index = 0;
  uint64_t seed = 0;       // scenario seed
  uint64_t sensor_id = 0;  // index of the sensor in the rig
};

// One interval over which a sensor integrates light, relative to the exposure time, s.
struct ExposureWindow {
  double begin_s = 0, end_s = 0;
};

// What a frame is rendered from. `scene` is posed by Render (SetPose) and left posed for its
// last exposure window; `world` is the world `scene` was built from.
struct RenderContext {
  const scenes::World* world = nullptr;
  scenes::RayScene* scene = nullptr;
  const scenes::PoseSource* poses = nullptr;
  CameraPoseFn X_WC;  // camera in the world for a world pose
  int threads = 0;    // <= 0: all cores
};

// The frame a sensor renders: one of the detector layer's frame types.
using SensorFrame = std::variant<core::ToFFrame, core::ThermalFrame, core::StructuredLightFrame>;

// What a sensor carries from frame to frame; a fresh state means "no history".
class SensorState {
 public:
  virtual ~SensorState() = default;
};

// A sensor's scratch buffers, reused between frames (buffers sized once avoid the page faults of
// fresh allocations every frame). Results never depend on a workspace's history.
class SensorWorkspace {
 public:
  virtual ~SensorWorkspace() = default;
};

class Sensor {
 public:
  virtual ~Sensor() = default;

  // The intervals the sensor integrates over, relative to the exposure time, in order (the
  // ToF's four buckets; one window [0, 0] for a snapshot sensor).
  virtual std::vector<ExposureWindow> ExposureWindows() const { return {ExposureWindow{}}; }
  // A fresh state (no history); nullptr for sensors without state.
  virtual std::unique_ptr<SensorState> MakeState() const { return nullptr; }
  // A workspace for Render (its buffers grow on first use).
  virtual std::unique_ptr<SensorWorkspace> MakeWorkspace() const = 0;
  // Renders one frame into `frame` (set to this sensor's frame kind, resized when its size
  // differs). `state` (from MakeState, may be nullptr: a fresh one) is updated; frames must then
  // come in increasing time. `workspace` (from MakeWorkspace, may be nullptr: a temporary one)
  // serves one Render at a time.
  virtual void Render(const RenderContext& context, const Exposure& exposure, SensorState* state,
                      SensorWorkspace* workspace, SensorFrame* frame) const = 0;
};

// Makes the sensor of a preset in a medium, sampling its pixels at a quality.
using SensorFactory = std::function<std::unique_ptr<Sensor>(
    const SensorPreset& preset, const ParticipatingMedium& medium, RenderQuality quality)>;

// The sensor types with a measurement model, by preset `type`.
const std::map<std::string, SensorFactory>& SensorRegistry();

// The sensor of a preset (by its `type`) at a quality (kStandard: the preset's own sampling);
// nullptr for types without a measurement model.
std::unique_ptr<Sensor> MakeSensor(const SensorPreset& preset, const ParticipatingMedium& medium,
                                   RenderQuality quality = RenderQuality::kStandard);

// The frame of kind Frame that Render fills: `frame` made that kind when it holds another.
template <typename Frame>
Frame& FrameAs(SensorFrame* frame) {
  if (!std::holds_alternative<Frame>(*frame)) frame->emplace<Frame>();
  return std::get<Frame>(*frame);
}

// The state of type T a Render was given; nullptr when it was given none (a fresh state).
template <typename T>
T* StateAs(SensorState* state) {
  if (state == nullptr) return nullptr;
  T* typed = dynamic_cast<T*>(state);
  TOFIR_CHECK(typed != nullptr);
  return typed;
}

// The workspace of type T a Render was given, or `local` (made by `make`) when it was given none.
template <typename T, typename Make>
T& WorkspaceOr(SensorWorkspace* workspace, std::unique_ptr<SensorWorkspace>* local,
               const Make& make) {
  if (workspace == nullptr) {
    *local = make();
    workspace = local->get();
  }
  T* typed = dynamic_cast<T*>(workspace);
  TOFIR_CHECK(typed != nullptr);
  return *typed;
}

}  // namespace tofir::sensors
