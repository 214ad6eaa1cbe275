// 3D person-detection scoring (docs/range_detector.md "Evaluation"): detections are matched to
// the people of their frame on the ground plane, and the matches give the precision-recall
// curve, its average precision, the log-average miss rate and the localisation error.
//
// Matching rule: per frame, detections by descending score (ties: input order) each take the
// nearest still unmatched person whose ground position lies within match_radius_m (0.5 m: the
// issue's rule) of the detection's; a detection with none is a false positive, a person never
// taken a miss. Positions are on the floor plane (x, y), metres. People marked ignored (the
// "ignore regions" of Dollar et al. 2012: people outside the category under evaluation) are
// neither found nor missed: a detection that finds no counted person but lies within the radius
// of an ignored one is dropped from the curve (any number of detections may fall on one).
//
// Average precision: the area under the all-point interpolated precision-recall curve (PASCAL
// VOC since 2010): precision made monotone from the right, summed over the recall steps.
// Log-average miss rate (Dollar et al. 2012, "Pedestrian detection: an evaluation of the state
// of the art"): the miss rate at nine false-positives-per-frame values evenly spaced in log
// space over [1e-2, 1e0], each the miss rate at the largest FPPF not above it (1 where the curve
// does not reach it), averaged geometrically; NaN, like the average precision, without people.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace tofir::eval {

struct ScoredDetection {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double score = 0;
};

struct FrameDetections {
  std::vector<ScoredDetection> detections;
  std::vector<Eigen::Vector2d> people_m;  // ground positions of the people
  std::vector<double> people_range_m;     // each person's range (for bins), e.g. from the rig
  std::vector<bool> people_ignored;       // empty: none ignored; else one per person
};

struct DetectionMatch {
  double score = 0;
  bool true_positive = false;
  double error_m = 0;  // ground distance to the matched person (true positives)
  double range_m = 0;  // the matched person's range (true positives)
};

struct DetectionCurve {
  std::vector<double> recall, precision, threshold;  // one point per detection, by score
  std::vector<double> fppf;                          // false positives per frame at each point
  int people = 0, frames = 0;                        // people counted (not ignored)
  std::vector<DetectionMatch> matches;               // every detection, by descending score
};

// core::Error when a frame's people, ranges and (non-empty) ignore flags differ in size or
// match_radius_m <= 0.
DetectionCurve MatchDetections(const std::vector<FrameDetections>& frames, double match_radius_m);
double AveragePrecision(const DetectionCurve& curve);
double LogAverageMissRate(const DetectionCurve& curve);
// The precision at the first point reaching `recall` (0 when the curve never does).
double PrecisionAtRecall(const DetectionCurve& curve, double recall);

}  // namespace tofir::eval
