// Scoring a classifier on validation data while training (hyper-parameter choice): the area
// under the ROC curve by ranks (Mann-Whitney, ties counted half) and the threshold that
// maximises TPR - FPR (Youden's J).
#pragma once

#include <vector>

namespace tofir::detector {

// 0.5 when one class is missing.
double RankAuc(const std::vector<double>& scores, const std::vector<int>& labels);
// Midway between the two neighbouring distinct scores where TPR - FPR peaks.
double YoudenThreshold(const std::vector<double>& scores, const std::vector<int>& labels);

}  // namespace tofir::detector
