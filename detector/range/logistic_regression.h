// The range detector's classifier (docs/range_detector.md): L2-regularised logistic regression,
// trained with L-BFGS (liblbfgs, the C port of Nocedal's code the Stanford detector used). The
// objective over n examples (x_i, y_i in {0, 1}) is
//   L(w, b) = sum_i log(1 + exp(-(2 y_i - 1)(w . x_i + b))) + (lambda / 2) |w|^2,
// the intercept b unregularised: scikit-learn's LogisticRegression(C = 1 / lambda,
// solver="lbfgs") minimises the same. Features are standardised first (FeatureScaler) so that
// one lambda suits features of any unit.
#pragma once

#include <string>

#include <Eigen/Core>

namespace tofir::detector {

// x' = (x - mean) / scale, from training data (scale 1 for a constant feature).
struct FeatureScaler {
  Eigen::VectorXd mean, scale;
  static FeatureScaler Fit(const Eigen::MatrixXd& X);  // rows are examples
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& X) const;
};

struct LogisticModel {
  Eigen::VectorXd weights;
  double bias = 0;
  double Probability(const Eigen::VectorXd& x) const;  // P(y = 1 | x)
};

struct LogisticTraining {
  double lambda = 1.0;    // L2 weight (scikit-learn's 1 / C)
  double epsilon = 1e-8;  // stop when |grad| < epsilon max(1, |w|)
  int max_iterations = 1000;
};

struct LogisticFit {
  LogisticModel model;
  double objective = 0;  // L at the solution
  int iterations = 0;
  int status = 0;  // liblbfgs's return code (0: converged)
};

// X: n x d examples (rows), y: n labels in {0, 1}. Throws core::Error when there are no
// examples or a liblbfgs error other than a rounding-limited stop leaves no usable solution.
LogisticFit TrainLogistic(const Eigen::MatrixXd& X, const Eigen::VectorXi& y,
                          const LogisticTraining& training);

}  // namespace tofir::detector
