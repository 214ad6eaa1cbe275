#include "eval/testing/run_metrics.h"

#include <cmath>

#include "core/config_reader.h"

namespace tofir::eval {
namespace {

using nlohmann::json;

MetricValue Value(double v) { return {v, ""}; }
MetricValue Absent(const std::string& why) { return {std::nullopt, why}; }
// A JSON number, or absent with `why` when it is null or missing.
MetricValue NumberOr(const json& v, const std::string& why) {
  return v.is_number() ? Value(v.get<double>()) : Absent(why);
}

const json* ClosedLoop(const json& events) {
  const auto it = events.find("closed_loop");
  return it != events.end() && it->is_object() ? &*it : nullptr;
}

const json* Vehicle(const json& events) {
  const auto it = events.find("vehicle");
  return it != events.end() && it->is_object() ? &*it : nullptr;
}

// The entry of `list` named `person`, or null.
const json* Named(const json& owner, const char* list, const std::string& person) {
  const auto it = owner.find(list);
  if (it == owner.end() || !it->is_array()) return nullptr;
  for (const json& p : *it) {
    if (p.value("name", std::string()) == person) return &p;
  }
  return nullptr;
}

const json* FirstAlertAtLeast(const json& loop, const std::string& level) {
  for (const json& a : loop.at("alerts")) {
    const std::string l = a.at("level").get<std::string>();
    if (l == level || (level == "warning" && l == "intervention")) return &a;
  }
  return nullptr;
}

constexpr const char* kNoDetector = "no detector ran (open loop)";
constexpr const char* kNoVehicle = "the scenario has no vehicle";

MetricValue WarningTtc(const json& events) {
  const json* loop = ClosedLoop(events);
  if (loop == nullptr) return Absent(kNoDetector);
  const json* warning = FirstAlertAtLeast(*loop, "warning");
  if (warning == nullptr) return Absent("no warning was raised");
  return NumberOr(warning->at("true_ttc_s"),
                  "the first warning came when no contact was truly ahead");
}

MetricValue WarningBeforeIntervention(const json& events) {
  const json* loop = ClosedLoop(events);
  if (loop == nullptr) return Value(1);  // nothing intervened
  for (const json& a : loop->at("alerts")) {
    const std::string level = a.at("level").get<std::string>();
    if (level == "warning") return Value(1);
    if (level == "intervention") return Value(0);
  }
  return Value(1);
}

MetricValue CountAlerts(const json& events, const std::string& level) {
  const json* loop = ClosedLoop(events);
  if (loop == nullptr) return Value(0);
  int n = 0;
  for (const json& a : loop->at("alerts")) n += a.at("level").get<std::string>() == level;
  return Value(n);
}

MetricValue PersonCollision(const json& events, const std::string& person, bool speed) {
  for (const json& c : events.at("collisions")) {
    if (c.at("person").get<std::string>() == person) {
      return Value(speed ? c.at("vehicle_speed_mps").get<double>() : 1.0);
    }
  }
  return Value(0);
}

MetricValue TrackOutcome(const json& events, const std::string& metric,
                         const std::string& person) {
  const json* loop = ClosedLoop(events);
  if (loop == nullptr) return Absent(kNoDetector);
  const json* p = Named(*loop, "people", person);
  if (p == nullptr) return Absent("no person '" + person + "' in the run");
  if (metric == "range_at_first_detection_m") {
    const json& d = p->at("first_detection");
    return d.is_object() ? Value(d.at("range_m").get<double>()) : Absent("never detected");
  }
  if (metric == "range_at_confirmed_track_m") {
    const json& t = p->at("first_confirmed_track");
    return t.is_object() ? Value(t.at("range_m").get<double>())
                         : Absent("never confirmed as a track");
  }
  if (metric == "detection_latency_s") {
    return NumberOr(p->at("detection_latency_s"), "never both visible and confirmed");
  }
  if (metric == "id_switches") return Value(p->at("id_switches").get<double>());
  return NumberOr(p->at("track_rmse").at("position_m"), "never confirmed as a track");
}

}  // namespace

const std::vector<MetricInfo>& Metrics() {
  using K = MetricKind;
  using S = MetricScope;
  static const std::vector<MetricInfo> metrics = {
      {"collision", "", K::kBoolean, S::kRunOrPerson,
       "the vehicle touched a person (the run: anyone; per person: that person)"},
      {"impact_speed_mps", "m/s", K::kReal, S::kRunOrPerson,
       "the vehicle's forward speed at the first contact (with that person); 0 without contact"},
      {"min_distance_m", "m", K::kReal, S::kRunOrPerson,
       "the closest a person (that person) came to the vehicle's collision boxes; 0 when touched"},
      {"stop_margin_m", "m", K::kReal, S::kRun,
       "the nearest person's distance to the vehicle when it stopped; absent when it did not stop"},
      {"braked", "", K::kBoolean, S::kRun,
       "the vehicle braked to a stop (driver or automatic brakes)"},
      {"ttc_at_warning_s", "s", K::kReal, S::kRun,
       "the true time to collision when the loop's first warning (or intervention) reached the "
       "vehicle; absent without a warning or when no contact was truly ahead then"},
      {"warning_before_intervention", "", K::kBoolean, S::kRun,
       "no intervention came without an earlier warning (true when nothing intervened)"},
      {"interventions", "", K::kCount, S::kRun, "the loop's intervention alerts"},
      {"false_alerts", "", K::kCount, S::kRun,
       "warnings and interventions while nobody was truly in the vehicle's path or entering it "
       "within the safety horizon"},
      {"range_at_first_detection_m", "m", K::kReal, S::kPerson,
       "the person's horizontal distance from the rig at their first detection"},
      {"range_at_confirmed_track_m", "m", K::kReal, S::kPerson,
       "the person's horizontal distance from the rig when their track was first confirmed"},
      {"detection_latency_s", "s", K::kReal, S::kPerson,
       "from first visible in any sensor (ground truth) to the first confirmed track"},
      {"id_switches", "", K::kCount, S::kPerson,
       "how often the confirmed track nearest the person changed id"},
      {"track_position_rmse_m", "m", K::kReal, S::kPerson,
       "the position error of the person's confirmed track (odometry frame)"},
  };
  return metrics;
}

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  for (const MetricInfo& m : Metrics()) names.push_back(m.name);
  return names;
}

const MetricInfo* FindMetric(const std::string& name) {
  for (const MetricInfo& m : Metrics()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

MetricValue RunMetric(const json& events, const std::string& metric) {
  if (metric == "collision") return Value(events.at("collisions").empty() ? 0 : 1);
  if (metric == "ttc_at_warning_s") return WarningTtc(events);
  if (metric == "warning_before_intervention") return WarningBeforeIntervention(events);
  if (metric == "interventions") return CountAlerts(events, "intervention");
  if (metric == "false_alerts") {
    const json* loop = ClosedLoop(events);
    return Value(loop == nullptr ? 0 : loop->at("false_alerts").get<double>());
  }
  const json* vehicle = Vehicle(events);
  if (vehicle == nullptr) return Absent(kNoVehicle);
  if (metric == "braked") return Value(vehicle->at("stop_s").is_null() ? 0 : 1);
  if (metric == "stop_margin_m") {
    return NumberOr(vehicle->at("stop_margin_m"), "the vehicle did not stop");
  }
  return NumberOr(vehicle->at(metric), "no person in the scenario");
}

MetricValue PersonMetric(const json& events, const std::string& metric,
                         const std::string& person) {
  if (metric == "collision") return PersonCollision(events, person, false);
  if (metric == "impact_speed_mps") return PersonCollision(events, person, true);
  if (metric == "min_distance_m") {
    const json* p = Named(events, "people", person);
    if (p == nullptr) return Absent("no person '" + person + "' in the run");
    return NumberOr(p->at("min_distance_m"), kNoVehicle);
  }
  return TrackOutcome(events, metric, person);
}

std::string FormatMetricValue(const MetricInfo& metric, double value) {
  switch (metric.kind) {
    case MetricKind::kBoolean: return value != 0 ? "true" : "false";
    case MetricKind::kCount: return core::FormatNumber(value);
    case MetricKind::kReal: break;
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %s", value, metric.unit.c_str());
  return text;
}

}  // namespace tofir::eval
