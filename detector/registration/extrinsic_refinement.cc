#include "detector/registration/extrinsic_refinement.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <opencv2/core/optim.hpp>

#include "core/error.h"

namespace tofir::detector {
namespace {

constexpr double kCentimetre = 0.01;

// Parameters: rotation vector in degrees, then translation in cm, so that one unit of either
// moves edges by pixels of the same order; the first `count` of them given.
ExtrinsicCorrection CorrectionFrom(const double* x, int count) {
  double all[6] = {0, 0, 0, 0, 0, 0};
  std::copy(x, x + count, all);
  ExtrinsicCorrection c;
  c.rotation_deg = core::Vec3(all[0], all[1], all[2]);
  c.translation_m = core::Vec3(all[3], all[4], all[5]) * kCentimetre;
  return c;
}

class NegativeScore : public cv::MinProblemSolver::Function {
 public:
  NegativeScore(const EdgeAlignment& alignment, const core::Transform& X_TC,
                const ExtrinsicRefinementOptions& options)
      : alignment_(alignment), X_TC_(X_TC), options_(options) {}
  int getDims() const override { return ParameterCount(options_.parameters); }
  double calc(const double* x) const override {
    ++evaluations_;
    const ExtrinsicCorrection c = CorrectionFrom(x, getDims());
    // Outside the bounds: worse than any pose inside (a score is a mean of field values less
    // their mean, each in [-1, 1]).
    if (c.rotation_deg.norm() > options_.max_rotation_deg ||
        c.translation_m.norm() > options_.max_translation_m) {
      return 2;
    }
    return -alignment_.Score(c.Delta().inverse() * X_TC_);
  }
  int evaluations() const { return evaluations_; }

 private:
  const EdgeAlignment& alignment_;
  core::Transform X_TC_;
  const ExtrinsicRefinementOptions& options_;
  mutable int evaluations_ = 0;
};

cv::Mat InitialSteps(const ExtrinsicRefinementOptions& options, int level) {
  const double scale = std::pow(0.5, level);
  cv::Mat steps(1, ParameterCount(options.parameters), CV_64F);
  for (int i = 0; i < steps.cols; ++i) {
    steps.at<double>(0, i) =
        scale * (i < 3 ? options.rotation_step_deg : options.translation_step_m / kCentimetre);
  }
  return steps;
}

// One coarse-to-fine level: `restarts` simplex runs from *x, each from the best so far (OpenCV
// centres the first simplex on the start, so a run can end below it; the start is then kept).
RefinementLevel RunLevel(const EdgeAlignment& alignment, const core::Transform& X_TC,
                         const ExtrinsicRefinementOptions& options, int level, cv::Mat* x) {
  auto score = cv::makePtr<NegativeScore>(alignment, X_TC, options);
  RefinementLevel result;
  result.radius_px = options.radii_px[level];
  result.score_before = -score->calc(x->ptr<double>());
  const cv::Ptr<cv::DownhillSolver> solver = cv::DownhillSolver::create(
      score, InitialSteps(options, level),
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, options.max_iterations,
                       1e-6));
  double best = -result.score_before;
  for (int r = 0; r < options.restarts; ++r) {
    cv::Mat candidate = x->clone();
    const double value = solver->minimize(candidate);
    if (value < best) {
      best = value;
      candidate.copyTo(*x);
    }
  }
  result.score_after = -best;
  result.evaluations = score->evaluations();
  return result;
}

std::array<double, 6> Sensitivity(const EdgeAlignment& alignment, const core::Transform& X_TC) {
  std::array<double, 6> sensitivity{};
  const double centre = alignment.Score(X_TC);
  for (int i = 0; i < 6; ++i) {
    double sum = 0;
    for (double sign : {-1.0, 1.0}) {
      double x[6] = {0, 0, 0, 0, 0, 0};
      x[i] = sign * (i < 3 ? kSensitivityRotationDeg : kSensitivityTranslationM / kCentimetre);
      sum += alignment.Score(CorrectionFrom(x, 6).Delta().inverse() * X_TC);
    }
    sensitivity[i] = centre - sum / 2;
  }
  return sensitivity;
}

}  // namespace

int ParameterCount(RefinedParameters parameters) {
  switch (parameters) {
    case RefinedParameters::kRotation:
      return 3;
    case RefinedParameters::kRotationAndLateral:
      return 5;
    case RefinedParameters::kAll:
      break;
  }
  return 6;
}

const char* ParameterName(RefinedParameters parameters) {
  switch (parameters) {
    case RefinedParameters::kRotation:
      return "rotation";
    case RefinedParameters::kRotationAndLateral:
      return "rotation+xy";
    case RefinedParameters::kAll:
      break;
  }
  return "all";
}

core::Transform ExtrinsicCorrection::Delta() const {
  core::Transform delta = core::Transform::Identity();
  const double angle = core::DegToRad(rotation_deg.norm());
  if (angle > 0) {
    delta.linear() = Eigen::AngleAxisd(angle, rotation_deg.normalized()).toRotationMatrix();
  }
  delta.translation() = translation_m;
  return delta;
}

ExtrinsicRefinement RefineExtrinsics(const std::vector<RegistrationFrame>& frames,
                                     const core::CameraIntrinsics& thermal,
                                     const core::Transform& X_TC_believed,
                                     const ExtrinsicRefinementOptions& options,
                                     const std::function<void(const RefinementLevel&)>& on_level) {
  TOFIR_CHECK(!options.radii_px.empty());
  ExtrinsicRefinement result;
  const int count = ParameterCount(options.parameters);
  cv::Mat x = cv::Mat::zeros(1, count, CV_64F);
  for (std::size_t level = 0; level < options.radii_px.size(); ++level) {
    const EdgeAlignment alignment(frames, thermal, options.radii_px[level], options.threads);
    result.levels.push_back(
        RunLevel(alignment, X_TC_believed, options, static_cast<int>(level), &x));
    if (on_level) on_level(result.levels.back());
  }
  result.correction = CorrectionFrom(x.ptr<double>(), count);

  const EdgeAlignment alignment(frames, thermal, options.radii_px.back(), options.threads);
  result.score_before = alignment.Score(X_TC_believed);
  const core::Transform refined = result.correction.Delta().inverse() * X_TC_believed;
  result.score_after = alignment.Score(refined);
  result.improved = result.score_after > result.score_before;
  if (!result.improved) {
    result.correction = ExtrinsicCorrection{};
    result.score_after = result.score_before;
  }
  result.X_TC = result.correction.Delta().inverse() * X_TC_believed;
  result.sensitivity = Sensitivity(alignment, result.X_TC);
  return result;
}

}  // namespace tofir::detector
