#include "eval/metrics/loop_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace tofir::eval {
namespace {

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The person (index) nearest to a ground position within the association radius, or -1.
int NearestPerson(const Eigen::Vector2d& p_O, const StepTruth& truth) {
  int best = -1;
  double best_m = kAssociationRadius_m;
  for (std::size_t i = 0; i < truth.people.size(); ++i) {
    const double d = (truth.people[i].position_O - p_O).norm();
    if (d <= best_m) best = static_cast<int>(i), best_m = d;
  }
  return best;
}

// What one person's track history adds up to.
struct PersonScore {
  std::optional<std::pair<double, double>> first_detection;  // time, range
  std::optional<std::pair<double, double>> first_confirmed;
  int first_track_id = -1;
  int id_switches = 0;
  double position_se = 0, velocity_se = 0;
  int samples = 0;
};

PersonScore ScorePerson(std::size_t person, const LoopOutcomeInput& input) {
  PersonScore score;
  int last_id = -1;
  for (std::size_t s = 0; s < input.steps.size(); ++s) {
    const loop::LoopStep& step = input.steps[s];
    const StepTruth& truth = input.truth[s];
    const PersonTruth& p = truth.people[person];
    for (const detector::GroundDetection& d : step.detections_O) {
      if (!score.first_detection &&
          NearestPerson(d.position_m, truth) == static_cast<int>(person)) {
        score.first_detection = {{step.detection_time_s, p.range_m}};
      }
    }
    // The person's confirmed track this step: the nearest confirmed one associated to them.
    const loop::LoopTrack* mine = nullptr;
    double mine_m = std::numeric_limits<double>::infinity();
    for (const loop::LoopTrack& t : step.tracks) {
      if (!t.track.confirmed) continue;
      const Eigen::Vector2d pos = t.track.state.head<2>();
      if (NearestPerson(pos, truth) != static_cast<int>(person)) continue;
      const double d = (pos - p.position_O).norm();
      if (d < mine_m) mine = &t, mine_m = d;
    }
    if (mine == nullptr) continue;
    if (!score.first_confirmed) {
      score.first_confirmed = {{step.detection_time_s, p.range_m}};
      score.first_track_id = mine->track.id;
    }
    if (last_id >= 0 && mine->track.id != last_id) ++score.id_switches;
    last_id = mine->track.id;
    score.position_se += (mine->track.state.head<2>() - p.position_O).squaredNorm();
    score.velocity_se += (mine->track.state.tail<2>() - p.velocity_O).squaredNorm();
    ++score.samples;
  }
  return score;
}

nlohmann::json TimeRange(const std::optional<std::pair<double, double>>& v) {
  if (!v) return nullptr;
  return {{"time_s", v->first}, {"range_m", v->second}};
}

}  // namespace

nlohmann::json PeopleOutcomeJson(const LoopOutcomeInput& input) {
  nlohmann::json people = nlohmann::json::array();
  for (std::size_t i = 0; i < input.people.size(); ++i) {
    // First visible time per sensor, from ground truth.
    nlohmann::json visible = nlohmann::json::object();
    double first_visible = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < input.sensors.size(); ++k) {
      double first = std::numeric_limits<double>::infinity();
      for (const StepTruth& t : input.truth) {
        if (t.people[i].visible[k]) {
          first = t.time_s;
          break;
        }
      }
      visible[input.sensors[k]] = Finite(first);
      first_visible = std::min(first_visible, first);
    }
    const PersonScore s = ScorePerson(i, input);
    nlohmann::json confirmed = TimeRange(s.first_confirmed);
    if (s.first_confirmed) confirmed["track_id"] = s.first_track_id;
    const double latency = s.first_confirmed ? s.first_confirmed->first - first_visible
                                             : std::numeric_limits<double>::infinity();
    people.push_back(
        {{"name", input.people[i]},
         {"first_visible_s", visible},
         {"first_detection", TimeRange(s.first_detection)},
         {"first_confirmed_track", confirmed},
         {"detection_latency_s", Finite(latency)},
         {"id_switches", s.id_switches},
         {"track_rmse",
          {{"position_m", s.samples ? Finite(std::sqrt(s.position_se / s.samples)) : nullptr},
           {"velocity_mps", s.samples ? Finite(std::sqrt(s.velocity_se / s.samples)) : nullptr},
           {"samples", s.samples}}}});
  }
  return people;
}

nlohmann::json AlertsJson(const LoopOutcomeInput& input) {
  nlohmann::json alerts = nlohmann::json::array();
  int false_alerts = 0;
  for (const AlertEvent& a : input.alerts) {
    // From the truth at the alert's detection time: false when nobody is in the path or
    // entering it within the horizon; the true TTC when the alert reaches the vehicle is the
    // truth's less the latency (nothing brakes before the alert arrives).
    bool someone = false;
    double true_ttc_s = std::numeric_limits<double>::infinity();
    for (const StepTruth& t : input.truth) {
      if (t.time_s != a.detection_time_s) continue;
      for (const PersonTruth& p : t.people) {
        someone = someone || p.in_path_within_horizon;
        true_ttc_s = std::min(true_ttc_s, p.ttc_s - (a.time_s - a.detection_time_s));
      }
    }
    const bool counts = a.level >= detector::AlertLevel::kWarning;
    if (counts && !someone) ++false_alerts;
    alerts.push_back({{"time_s", a.time_s},
                      {"detection_time_s", a.detection_time_s},
                      {"level", detector::AlertLevelName(a.level)},
                      {"track_id", a.track_id},
                      {"ttc_s", Finite(a.ttc_s)},
                      {"distance_m", Finite(a.distance_m)},
                      {"true_ttc_s", Finite(std::max(0.0, true_ttc_s))},
                      {"false_alert", counts && !someone}});
  }
  return {{"alerts", alerts}, {"false_alerts", false_alerts}};
}

}  // namespace tofir::eval
