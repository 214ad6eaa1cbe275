#include "detector/range/logistic_regression.h"

#include <lbfgs.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace tofir::detector {

namespace {

struct Problem {
  const Eigen::MatrixXd* X;
  Eigen::VectorXd sign;  // 2 y - 1
  double lambda;
  int iterations = 0;
};

// log(1 + exp(-m)) without overflow.
double Softplus(double minus_m) {
  return std::max(minus_m, 0.0) + std::log1p(std::exp(-std::abs(minus_m)));
}

// L and its gradient at x = (w, b).
lbfgsfloatval_t Evaluate(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, const int n,
                         const lbfgsfloatval_t /*step*/) {
  const Problem& p = *static_cast<const Problem*>(instance);
  const int d = n - 1;
  const Eigen::Map<const Eigen::VectorXd> w(x, d);
  const double b = x[d];
  const Eigen::VectorXd margin = p.sign.cwiseProduct((*p.X * w).array().matrix() +
                                                     Eigen::VectorXd::Constant(p.sign.size(), b));
  double loss = 0.5 * p.lambda * w.squaredNorm();
  Eigen::VectorXd dm(margin.size());  // dL / d(w . x_i + b)
  for (Eigen::Index i = 0; i < margin.size(); ++i) {
    loss += Softplus(-margin(i));
    dm(i) = -p.sign(i) / (1.0 + std::exp(margin(i)));
  }
  Eigen::Map<Eigen::VectorXd> gw(g, d);
  gw = p.X->transpose() * dm + p.lambda * w;
  g[d] = dm.sum();
  return loss;
}

int Progress(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*, const lbfgsfloatval_t,
             const lbfgsfloatval_t, const lbfgsfloatval_t, const lbfgsfloatval_t, int, int k, int) {
  static_cast<Problem*>(instance)->iterations = k;
  return 0;
}

// liblbfgs stops with these near the optimum when the line search can no longer make progress
// in double precision; the point it returns is then the best found.
bool UsableStop(int status) {
  return status >= 0 || status == LBFGSERR_ROUNDING_ERROR || status == LBFGSERR_MINIMUMSTEP ||
         status == LBFGSERR_MAXIMUMLINESEARCH || status == LBFGSERR_MAXIMUMITERATION;
}

}  // namespace

FeatureScaler FeatureScaler::Fit(const Eigen::MatrixXd& X) {
  TOFIR_CHECK(X.rows() > 0);
  FeatureScaler s;
  s.mean = X.colwise().mean().transpose();
  s.scale =
      ((X.rowwise() - s.mean.transpose()).array().square().colwise().mean().sqrt()).transpose();
  for (Eigen::Index j = 0; j < s.scale.size(); ++j) {
    if (!(s.scale(j) > 1e-12)) s.scale(j) = 1.0;
  }
  return s;
}

Eigen::VectorXd FeatureScaler::Apply(const Eigen::VectorXd& x) const {
  return (x - mean).cwiseQuotient(scale);
}

Eigen::MatrixXd FeatureScaler::Apply(const Eigen::MatrixXd& X) const {
  return (X.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array();
}

double LogisticModel::Probability(const Eigen::VectorXd& x) const {
  return 1.0 / (1.0 + std::exp(-(weights.dot(x) + bias)));
}

LogisticFit TrainLogistic(const Eigen::MatrixXd& X, const Eigen::VectorXi& y,
                          const LogisticTraining& training) {
  if (X.rows() == 0) throw core::Error("logistic regression: no training examples");
  TOFIR_CHECK(y.size() == X.rows() && training.lambda >= 0);
  Problem problem{&X, (2 * y.cast<double>().array() - 1).matrix(), training.lambda};
  const int n = static_cast<int>(X.cols()) + 1;
  lbfgsfloatval_t* x = lbfgs_malloc(n);
  std::fill(x, x + n, 0.0);
  lbfgs_parameter_t param;
  lbfgs_parameter_init(&param);
  param.epsilon = training.epsilon;
  param.max_iterations = training.max_iterations;
  LogisticFit fit;
  lbfgsfloatval_t objective = 0;
  fit.status = lbfgs(n, x, &objective, Evaluate, Progress, &problem, &param);
  fit.objective = objective;
  fit.iterations = problem.iterations;
  fit.model.weights = Eigen::Map<const Eigen::VectorXd>(x, n - 1);
  fit.model.bias = x[n - 1];
  lbfgs_free(x);
  if (!UsableStop(fit.status)) {
    throw core::Error("logistic regression: L-BFGS failed with liblbfgs status " +
                      std::to_string(fit.status));
  }
  return fit;
}

}  // namespace tofir::detector
