// The logistic regression against scikit-learn's LogisticRegression (solver lbfgs, the same
// objective: C = 1 / lambda, intercept unregularised) on overlapping classes, and the scaler.
#include "detector/range/logistic_regression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

// 400 examples in 3 features, two overlapping Gaussian classes with different means and units.
void Data(Eigen::MatrixXd* X, Eigen::VectorXi* y) {
  core::Rng rng(17);
  *X = Eigen::MatrixXd(400, 3);
  *y = Eigen::VectorXi(400);
  for (int i = 0; i < 400; ++i) {
    const int label = i % 2;
    (*y)(i) = label;
    (*X)(i, 0) = (label ? 1.0 : 0.0) + rng.Normal();
    (*X)(i, 1) = (label ? 300.0 : 302.0) + 3.0 * rng.Normal();
    (*X)(i, 2) = 0.5 + 0.2 * rng.Normal();  // uninformative
  }
}

TEST(LogisticRegression, MatchesScikitLearn) {
  Eigen::MatrixXd X;
  Eigen::VectorXi y;
  Data(&X, &y);
  const FeatureScaler scaler = FeatureScaler::Fit(X);
  const Eigen::MatrixXd Xs = scaler.Apply(X);
  const std::filesystem::path dir = testing::TempDir("logistic_sklearn");
  {
    std::ofstream out(dir / "data.csv");
    out.precision(17);
    for (int i = 0; i < Xs.rows(); ++i)
      out << Xs(i, 0) << "," << Xs(i, 1) << "," << Xs(i, 2) << "," << y(i) << "\n";
  }
  for (const double lambda : {0.1, 1.0, 10.0}) {
    LogisticTraining training;
    training.lambda = lambda;
    training.epsilon = 1e-10;
    const LogisticFit fit = TrainLogistic(Xs, y, training);
    const std::string script =
        "import numpy as np, sys; from sklearn.linear_model import LogisticRegression; "
        "d = np.loadtxt(sys.argv[1], delimiter=','); "
        "m = LogisticRegression(C=1.0/float(sys.argv[2]), tol=1e-12, max_iter=100000).fit(d[:, "
        ":3], d[:, 3]); "
        "print(*m.coef_[0], m.intercept_[0])";
    std::string out;
    ASSERT_EQ(testing::RunCommand(std::string(TOFIR_PYTHON) + " -c \"" + script + "\" " +
                                      (dir / "data.csv").string() + " " + std::to_string(lambda),
                                  &out),
              0)
        << out;
    std::istringstream in(out);
    double w0, w1, w2, b;
    in >> w0 >> w1 >> w2 >> b;
    ASSERT_FALSE(in.fail()) << out;
    EXPECT_NEAR(fit.model.weights(0), w0, 1e-5) << "lambda " << lambda;
    EXPECT_NEAR(fit.model.weights(1), w1, 1e-5) << "lambda " << lambda;
    EXPECT_NEAR(fit.model.weights(2), w2, 1e-5) << "lambda " << lambda;
    EXPECT_NEAR(fit.model.bias, b, 1e-5) << "lambda " << lambda;
    EXPECT_GT(fit.iterations, 0);
  }
}

// Separable data with lambda > 0 stays finite; the probability is the logistic of w . x + b.
TEST(LogisticRegression, SeparableDataAndProbability) {
  Eigen::MatrixXd X(4, 1);
  X << -2, -1, 1, 2;
  Eigen::VectorXi y(4);
  y << 0, 0, 1, 1;
  const LogisticFit fit = TrainLogistic(X, y, LogisticTraining{});
  EXPECT_TRUE(std::isfinite(fit.model.weights(0)));
  EXPECT_GT(fit.model.weights(0), 0.5);
  EXPECT_NEAR(fit.model.bias, 0.0, 1e-6);  // symmetric data
  Eigen::VectorXd x(1);
  x << 1.5;
  EXPECT_NEAR(fit.model.Probability(x), 1 / (1 + std::exp(-1.5 * fit.model.weights(0))), 1e-12);
  EXPECT_THROW(TrainLogistic(Eigen::MatrixXd(0, 1), Eigen::VectorXi(0), {}), core::Error);
}

TEST(FeatureScaler, StandardisesAndKeepsConstants) {
  Eigen::MatrixXd X(3, 2);
  X << 1, 5, 2, 5, 3, 5;
  const FeatureScaler s = FeatureScaler::Fit(X);
  EXPECT_NEAR(s.mean(0), 2.0, 1e-12);
  EXPECT_NEAR(s.scale(0), std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_EQ(s.scale(1), 1.0);
  const Eigen::MatrixXd Z = s.Apply(X);
  EXPECT_NEAR(Z(2, 0), 1.0 / std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_EQ(Z(0, 1), 0.0);
}

}  // namespace
}  // namespace tofir::detector
