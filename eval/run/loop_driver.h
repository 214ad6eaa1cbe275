// Runs the closed loop inside `tofir run` (docs/closed_loop.md): after each time-line frame is
// rendered and written, the loop step gets that frame's measurements of its sensors and the
// odometry so far, its alert goes to the simulated vehicle at the frame's exposure time plus
// the latency, and frames/NNNNNN/detections.json records what it saw and decided. The truth
// the outcome is scored against (people's positions, visibility, danger zone) is recorded
// beside it, never given to the loop.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/metrics/loop_metrics.h"
#include "eval/run/scenario_session.h"
#include "loop/closed_loop.h"
#include "loop/intervention_controller.h"
#include "loop/loop_config.h"
#include "sim/odometry.h"
#include "sim/simulator.h"

namespace tofir::eval {

class LoopDriver {
 public:
  // The loop of `config` for the session's rig and vehicle; gives the simulator the controller
  // of the response (the driver alone, or the driver plus automatic brakes).
  LoopDriver(const ScenarioSession& session, const loop::LoopConfig& config,
             sim::Simulator* simulator);

  // One step after the session wrote the frame at time_s into frame_dir, with the ground truth
  // it rendered (per rig sensor, empty for those not exposing).
  void Step(double time_s, const std::string& frame_dir,
            const std::vector<sensors::GroundTruthImages>& ground_truth);

  // The loop's part of events.json: the pipeline and its settings, per person the detection
  // and track outcome, the alerts, and the ego-motion drift of the odometry and of ICP.
  nlohmann::json EventsJson() const;
  // Measured wall times of the steps and of their ICP (loop_timing.json: the one output that
  // depends on the machine).
  nlohmann::json TimingJson() const;

 private:
  loop::LoopInput InputFor(double time_s) const;
  StepTruth TruthAt(double time_s, const std::vector<sensors::GroundTruthImages>& gt) const;
  void RaiseAlert(const loop::LoopStep& step);
  nlohmann::json EgoMotionJson() const;

  const ScenarioSession& session_;
  loop::LoopConfig config_;
  sim::Simulator* simulator_;
  std::unique_ptr<loop::ClosedLoop> loop_;
  loop::InterventionController* intervention_ = nullptr;  // owned by the simulator; null: warning
  sim::Odometer odometer_;
  loop::VehicleKnowledge vehicle_;
  detector::SafetyConfig safety_;                       // the loop's, for the truth's assessment
  int thermal_index_ = -1, depth_index_ = -1;           // rig sensor indices, -1: none
  core::Transform X_WO_ = core::Transform::Identity();  // the odometry frame in the world
  LoopOutcomeInput outcome_;
  detector::AlertLevel level_ = detector::AlertLevel::kNone;  // of the previous step
  std::vector<double> processing_s_;
  std::vector<double> icp_s_;  // the steps that matched a depth cloud
};

}  // namespace tofir::eval
