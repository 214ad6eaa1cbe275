#include "detector/safety/collision_assessment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace tofir::detector {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Predictions are sampled every kSampleStep_s and their events refined by bisection to
// kRefine_s: at walking and driving speeds (under 10 m/s relative) a step moves under 5 cm.
constexpr double kSampleStep_s = 0.005;
constexpr double kRefine_s = 1e-9;

void CheckRange(double value, double lo, double hi, bool open_lo, const char* name) {
  const bool above_lo = open_lo ? value > lo : value >= lo;
  if (!(above_lo && value <= hi)) {
    throw core::Error(std::string("detector.safety.") + name + " must be in " +
                      (open_lo ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + std::to_string(value));
  }
}

// A track's predicted position against the path at one time.
struct Sample {
  bool in_band = false;
  double ahead_m = 0;  // the path's ahead coordinate of the position (ground-fixed)
  double gap_m = 0;    // ahead_m less the vehicle's travel by then: the front's distance to it
};

// The earliest time in (a, b] at which pred holds, given !pred(a) and pred(b) (to kRefine_s).
template <typename Pred>
double FirstTime(double a, double b, const Pred& pred) {
  while (b - a > kRefine_s) {
    const double mid = 0.5 * (a + b);
    (pred(mid) ? b : a) = mid;
  }
  return b;
}

// The level a track's numbers set; slack_m is its along-path uncertainty (k sigma_s).
AlertLevel Level(const TrackAssessment& track, double slack_m, const SafetyConfig& config,
                 double intervention_m, double warning_m) {
  // The stop zone: within D0 ahead, whatever the motion (a standing machine must not start).
  if (track.in_path && track.ahead_m - slack_m <= config.safety_distance_m) {
    return AlertLevel::kIntervention;
  }
  if (std::isfinite(track.ttc_s)) {
    const double distance_m = std::max(0.0, track.distance_m - slack_m);
    if (distance_m <= intervention_m) return AlertLevel::kIntervention;
    if (distance_m <= warning_m) return AlertLevel::kWarning;
    return AlertLevel::kAwareness;
  }
  return std::isfinite(track.time_to_enter_s) ? AlertLevel::kAwareness : AlertLevel::kNone;
}

TrackAssessment AssessTrack(const SweptPath& path, double speed_mps, const SafetyConfig& config,
                            const VehicleTrack& track, double intervention_m, double warning_m) {
  // The position's uncertainty on the path's axes widens the band and shortens the distances.
  const Eigen::Matrix2d jacobian = path.Jacobian(track.position_m);
  const Eigen::Matrix2d covariance = jacobian * track.covariance_m2 * jacobian.transpose();
  const double slack_m = config.position_sigmas * std::sqrt(std::max(covariance(0, 0), 0.0));
  const double extra_m = config.position_sigmas * std::sqrt(std::max(covariance(1, 1), 0.0));

  const auto at = [&](double t_s) {
    const Eigen::Vector2d p = track.position_m + track.velocity_mps * t_s;
    const PathCoordinates c = path.Locate(p);
    return Sample{path.InBand(c, extra_m), c.ahead_m, c.ahead_m - speed_mps * t_s};
  };
  const auto in_path = [&](const Sample& s) {
    return s.in_band && s.gap_m >= 0 && s.ahead_m <= path.length_m();
  };

  TrackAssessment out;
  out.id = track.id;
  const Sample now = at(0);
  out.in_path = in_path(now);
  out.ahead_m = now.ahead_m;
  out.time_to_enter_s = out.in_path ? 0.0 : kInfinity;
  out.ttc_s = out.distance_m = kInfinity;

  // Walk the horizon: the first entry into the path, then the front reaching the person (the
  // gap closing while in the band, from inside the path).
  const int steps = static_cast<int>(std::ceil(config.horizon_s / kSampleStep_s));
  bool was_in = out.in_path;
  for (int k = 1; k <= steps; ++k) {
    const double t0_s = config.horizon_s * (k - 1) / steps;
    const double t1_s = config.horizon_s * k / steps;
    const Sample sample = at(t1_s);
    const bool is_in = in_path(sample);
    if (is_in && !std::isfinite(out.time_to_enter_s)) {
      out.time_to_enter_s = FirstTime(t0_s, t1_s, [&](double t) { return in_path(at(t)); });
    }
    if (was_in && !is_in && sample.in_band && sample.gap_m < 0) {
      out.ttc_s = FirstTime(t0_s, t1_s, [&](double t) { return at(t).gap_m < 0; });
      out.distance_m = speed_mps * out.ttc_s;
      break;
    }
    was_in = is_in;
  }
  out.level = Level(out, slack_m, config, intervention_m, warning_m);
  return out;
}

}  // namespace

const char* AlertLevelName(AlertLevel level) {
  static const char* const kNames[] = {"none", "awareness", "warning", "intervention"};
  const int index = static_cast<int>(level);
  TOFIR_CHECK(index >= 0 && index < 4);
  return kNames[index];
}

void SafetyConfig::Validate() const {
  core::ValidateConfigOrThrow(*this, "detector.safety");
  CheckRange(detect_latency_s, 0, 5, false, "detect_latency_s");
  CheckRange(driver_reaction_s, 0, 10, false, "driver_reaction_s");
  CheckRange(brake_decel_mps2, 0, 15, true, "brake_decel_mps2");
}

double RequiredStoppingDistance(double speed_mps, double delay_s, double decel_mps2,
                                double safety_distance_m) {
  TOFIR_CHECK(speed_mps >= 0 && delay_s >= 0 && decel_mps2 > 0);
  return speed_mps * delay_s + speed_mps * speed_mps / (2 * decel_mps2) + safety_distance_m;
}

double InterventionDistance(const SafetyConfig& config, double speed_mps) {
  return RequiredStoppingDistance(
      speed_mps, config.detect_latency_s + config.decide_latency_s + config.actuate_latency_s,
      config.brake_decel_mps2, config.safety_distance_m);
}

double WarningDistance(const SafetyConfig& config, double speed_mps) {
  return RequiredStoppingDistance(
      speed_mps, config.detect_latency_s + config.decide_latency_s + config.driver_reaction_s,
      config.brake_decel_mps2, config.safety_distance_m);
}

CollisionAssessment AssessCollisions(const VehicleMotion& motion, const VehicleGeometry& geometry,
                                     const SafetyConfig& config,
                                     const std::vector<VehicleTrack>& tracks) {
  // Everything in the travel frame, where a reversing vehicle drives forward.
  const TravelFrame travel = TravelFrameOf(motion, geometry);
  const double speed_mps = travel.motion.speed_mps;
  CollisionAssessment out;
  out.intervention_distance_m = InterventionDistance(config, speed_mps);
  out.warning_distance_m = WarningDistance(config, speed_mps);
  // The path covers the horizon's travel and D0 beyond it.
  const SweptPath path(travel.motion, travel.geometry, config.lateral_margin_m,
                       speed_mps * config.horizon_s + config.safety_distance_m);

  double set_ttc_s = kInfinity;
  for (const VehicleTrack& track : tracks) {
    if (!track.confirmed) continue;
    VehicleTrack in_travel = track;  // a half turn keeps the covariance
    in_travel.position_m = travel.FromVehicle(track.position_m);
    in_travel.velocity_mps = travel.FromVehicle(track.velocity_mps);
    out.tracks.push_back(AssessTrack(path, speed_mps, config, in_travel,
                                     out.intervention_distance_m, out.warning_distance_m));
    // The highest level sets the frame's; among equals the earliest contact, then input order.
    const TrackAssessment& a = out.tracks.back();
    if (a.level > out.level ||
        (a.level == out.level && a.level != AlertLevel::kNone && a.ttc_s < set_ttc_s)) {
      out.level = a.level;
      out.track_id = a.id;
      set_ttc_s = a.ttc_s;
    }
  }
  return out;
}

}  // namespace tofir::detector
