// Steps 4-5 of the range detector (docs/range_detector.md): from segment probabilities to 3D
// person detections through person-sized prisms, the Stanford detector's second layer.
//   4. Point probabilities: each kept pixel takes the mean probability of the row and the column
//      segment through it (either alone where only one covers it).
//   5. Prisms: upright boxes of footprint prism_width_m square and height prism_height_m above
//      the floor (vehicle frame), one centred on each floor cell of prism_step_m that holds a
//      point of probability >= candidate_probability. A prism's features summarise the
//      probabilities of the points inside it:
//        paper     log(1 + n), mean, max, standard deviation, fraction >= 0.5, 5-bin histogram
//                  (edges 0.2, 0.4, 0.6, 0.8): the distribution alone, as the paper did;
//        layered   the paper's, plus per height layer (0-0.5, 0.5-1, 1-1.5, 1.5 m-top) the mean
//                  probability and the share of the prism's points in it: the fix the paper
//                  suggests for its second layer ("the features we extract from the prism
//                  discard too much information") keeps the probability map's vertical layout.
//      A prism's score is a logistic regression over its features (trained by tofir
//      train-range) or, for the first layer alone, the mean probability of its points.
//   6. Non-maximum suppression: prisms by descending score; one within nms_radius_m (ground
//      plane) of a kept one is dropped. The kept prisms scoring >= min_score are the detections
//      (range_detector.h), placed at the probability-weighted mean of their points.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/config_schema.h"
#include "core/image.h"
#include "core/math.h"
#include "detector/range/scan_segments.h"

namespace tofir::detector {

struct PrismConfig {
  double prism_width_m = 0.8;
  double prism_height_m = 2.2;
  double prism_step_m = 0.2;
  double candidate_probability = 0.3;
  double nms_radius_m = 0.5;
  double min_score = 0.5;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("prism_width_m", &prism_width_m, "m", core::Range{0, 5, true, false},
              "a prism's square footprint");
    v->Number("prism_height_m", &prism_height_m, "m", core::Range{0, 5, true, false},
              "a prism's height above the floor");
    v->Number("prism_step_m", &prism_step_m, "m", core::Range{0, 2, true, false},
              "floor grid of the prism centres");
    v->Number("candidate_probability", &candidate_probability, "—", core::Range::Closed(0, 1),
              "a point this likely a person's seeds a prism");
    v->Number("nms_radius_m", &nms_radius_m, "m", core::Range::Closed(0, 10),
              "a weaker prism this close to a kept one is dropped");
    v->Number("min_score", &min_score, "—", core::Range::Closed(0, 1),
              "prisms scoring at least this are detections");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

enum class PrismFeatureSet { kPaper, kLayered };
std::vector<std::string> PrismFeatureNames(PrismFeatureSet set);

// Step 4: H x W, NaN where no segment covers the pixel.
core::ImageF PointProbabilities(int width, int height, const std::vector<ScanSegment>& segments,
                                const std::vector<double>& probabilities);

// The points of a frame the prisms work on: rig and vehicle frame positions with their
// probability (pixels with a probability only).
struct ScoredPoints {
  std::vector<core::Vec3> points_R, points_V;
  std::vector<double> probability;
};
// Into `out`, whose buffers a sequence of frames reuses.
void ScorePoints(const core::ImageF& points_C, const core::ImageF& probabilities,
                 const core::Transform& X_RC, const core::Transform& X_VR, ScoredPoints* out);

struct Prism {
  Eigen::Vector2d centre_V = Eigen::Vector2d::Zero();  // floor position, vehicle frame
  std::vector<int> points;                             // indices into ScoredPoints
  Eigen::VectorXd features;
  double score = 0;
};

// Step 5: the candidate prisms with their features (score unset), ordered by floor cell.
std::vector<Prism> CandidatePrisms(const ScoredPoints& points, const PrismConfig& config,
                                   PrismFeatureSet set);
// The first layer's prism score: the mean probability of its points.
double MeanProbability(const Prism& prism, const ScoredPoints& points);

// Step 6: the kept prisms (scores set), by descending score (ties: input order); no threshold,
// so that an evaluation sees every score.
std::vector<Prism> SuppressNonMaxima(const std::vector<Prism>& prisms, const PrismConfig& config);

}  // namespace tofir::detector
