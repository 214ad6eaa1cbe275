#include "loop/loop_config.h"

#include "core/error.h"

namespace tofir::loop {

const std::vector<std::string>& ResponseNames() {
  static const std::vector<std::string> names = {"warning", "intervention"};
  return names;
}

Response ParseResponse(const std::string& name) {
  return name == "warning" ? Response::kWarning : Response::kIntervention;
}

const char* ResponseName(Response response) {
  return ResponseNames()[static_cast<int>(response)].c_str();
}

const std::vector<std::string>& EgoMotionNames() {
  static const std::vector<std::string> names = {"odometry", "icp"};
  return names;
}

void LoopConfig::ReadSensorName(const core::ConfigNode& node, const char* key, std::string* value) {
  if (!node.Has(key)) return;
  *value = core::ReadIdentifier(node, key, "sensor name");
}

void LoopConfig::ReadLatency(const core::ConfigNode& node, const char* key,
                             std::optional<double>* value) {
  if (!node.Has(key)) return;
  const core::ConfigNode n = node.Child(key);
  if (n.IsScalar() && n.As<std::string>() == "measured") {
    value->reset();
    return;
  }
  try {
    n.As<double>();
  } catch (const core::Error&) {
    node.FailKey(key, "must be `measured` or a number of seconds in [0, 10], got '" +
                          (n.IsScalar() ? n.As<std::string>() : std::string("a map or list")) +
                          "'");
  }
  *value = node.GetDouble(key, core::Range::Closed(0, 10));
}

LoopConfig ReadLoopConfig(const core::Scenario& scenario) {
  if (!scenario.detector_section) return LoopConfig{};
  const core::ConfigNode& node = *scenario.detector_section;
  if (!node.IsMap()) node.Fail("must be a map of the closed loop's settings (docs/closed_loop.md)");
  LoopConfig config = core::ReadConfig<LoopConfig>(node);
  node.Finish();
  return config;
}

}  // namespace tofir::loop
