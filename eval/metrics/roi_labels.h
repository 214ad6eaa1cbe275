// Labels of thermal ROIs against ground truth, with the categories of Dickens et al.'s hand
// labelling: a single standing person, a group (several overlapping people), a partial person,
// not a person. The binary classifiers learn "single person" against the other three.
//
// From the ground-truth instance image under the ROI's mask:
//   not a person  people cover < 30 % of the ROI;
//   group         a second person covers >= 20 % of the ROI's person pixels;
//   partial       one person, but the ROI holds < 60 % of that person's visible pixels, or the
//                 person is < 70 % visible in the camera (occluded or cut by the image edge);
//   single        otherwise (any pose: the synthetic people also sit, crouch and bend).
#pragma once

#include <vector>

#include "detector/thermal/thermal_segmentation.h"
#include "eval/studies/thermal_data.h"

namespace tofir::eval {

enum class RoiCategory { kSinglePerson, kGroup, kPartialPerson, kNotPerson };
constexpr int kRoiCategoryCount = 4;
const char* RoiCategoryName(RoiCategory category);

struct RoiTruth {
  RoiCategory category = RoiCategory::kNotPerson;
  int person = -1;  // index in frame.people of the main person, -1 none
};

RoiTruth LabelRoi(const ThermalFrameData& frame, const detector::Roi& roi);

}  // namespace tofir::eval
