// The closed loop's settings: the scenario's `detector:` section (docs/closed_loop.md), one
// schema per struct (core/config_schema.h). Every key is optional; without the section the
// pipeline is `none` (the open loop) and everything else takes its default. `tofir run
// --detector` and `--response` override `pipeline` and `response`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config_schema.h"
#include "core/scenario.h"
#include "detector/ego/scan_matching.h"
#include "detector/person_pipeline.h"
#include "detector/safety/collision_assessment.h"
#include "detector/tracking/person_tracker.h"
#include "sim/odometry.h"

namespace tofir::loop {

// Who answers an alert: the driver (after vehicle.reaction_s) or the machine's own brakes
// (after safety.t_actuate_s).
enum class Response { kWarning, kIntervention };
const std::vector<std::string>& ResponseNames();  // "warning" | "intervention"
Response ParseResponse(const std::string& name);
const char* ResponseName(Response response);

// Where the loop's vehicle pose comes from: the odometry's dead reckoning, or ICP of the depth
// sensor's clouds started from it (detector/ego/icp_odometry.h).
const std::vector<std::string>& EgoMotionNames();  // "odometry" | "icp"

struct LoopConfig {
  std::string pipeline = "none";
  std::string response = "intervention";
  std::string depth_sensor;    // empty: the rig's first ToF camera, else its first Kinect
  std::string thermal_sensor;  // empty: the rig's first thermal camera
  std::string classifier = "mlp";
  std::optional<double> latency_s;  // absent: the pipeline's measured per-frame time
  std::string ego_motion = "odometry";
  detector::FusionConfig fusion;
  detector::DepthClusterConfig depth_clusters;
  detector::GroundRangingConfig thermal_ranging;
  detector::TrackerConfig tracker;
  detector::SafetyConfig safety;
  sim::OdometryConfig odometry;
  detector::IcpConfig icp;
  detector::RangeSettings range;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Word("pipeline", &pipeline, detector::PipelineKindNames(),
            "the person detector that drives the loop (none: open loop)");
    v->Word("response", &response, ResponseNames(),
            "who answers the intervention-zone alert: the driver or the automatic brakes");
    v->Custom("depth_sensor", &depth_sensor, ReadSensorName, "—", "first ToF, else Kinect",
              "a rig sensor of type tof or structured_light",
              "the depth source of fusion and depth");
    v->Custom("thermal_sensor", &thermal_sensor, ReadSensorName, "—", "first thermal camera",
              "a rig sensor of type thermal", "the thermal source of fusion and thermal");
    v->Word("classifier", &classifier, detector::ClassifierNames(),
            "the thermal ROI classifier (assets/models/<name>.yml.gz)");
    v->Custom("latency_s", &latency_s, ReadLatency, "s", "`measured`", "`measured` or [0, 10]",
              "from a frame's exposure to its alert reaching the controller; measured: the "
              "pipeline's wall time on this machine, rounded up to 50 ms");
    v->Word("ego_motion", &ego_motion, EgoMotionNames(),
            "the vehicle pose the tracker uses: dead-reckoned odometry, or ICP of the depth "
            "sensor's clouds started from it");
    v->Custom("fusion", &fusion, ReadSection<detector::FusionConfig>, "—", "", "map",
              "fusion to 3D (table below)");
    v->Custom("depth_clusters", &depth_clusters, ReadSection<detector::DepthClusterConfig>, "—", "",
              "map", "the depth-only detector (table below)");
    v->Custom("thermal_ranging", &thermal_ranging, ReadSection<detector::GroundRangingConfig>, "—",
              "", "map", "the thermal-only foot-point ranging (table below)");
    v->Custom("tracker", &tracker, ReadSection<detector::TrackerConfig>, "—", "", "map",
              "the person tracker (table below)");
    v->Custom("safety", &safety, ReadSection<detector::SafetyConfig>, "—", "", "map",
              "the collision assessment (table below)");
    v->Custom("odometry", &odometry, ReadSection<sim::OdometryConfig>, "—", "", "map",
              "the simulated wheel-speed and yaw-rate sensor (table below)");
    v->Custom("icp", &icp, ReadSection<detector::IcpConfig>, "—", "", "map",
              "the scan matching of ego_motion icp (table below)");
    v->Custom("range", &range, ReadSection<detector::RangeSettings>, "—", "", "map",
              "the range pipelines' models and detections (table below)");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }

  static void ReadSensorName(const core::ConfigNode& node, const char* key, std::string* value);
  static void ReadLatency(const core::ConfigNode& node, const char* key,
                          std::optional<double>* value);
  template <typename Section>
  static void ReadSection(const core::ConfigNode& node, const char* key, Section* value) {
    if (!node.Has(key)) return;
    const core::ConfigNode section = node.Child(key);
    if (!section.IsMap()) section.Fail("must be a map");
    *value = core::ReadConfig<Section>(section);
    section.Finish();
  }
};

// The loop settings of a scenario: its detector section read strictly (core::Error at the
// key's file:line:col), or the defaults without one.
LoopConfig ReadLoopConfig(const core::Scenario& scenario);

}  // namespace tofir::loop
