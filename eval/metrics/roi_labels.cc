#include "eval/metrics/roi_labels.h"

#include <algorithm>
#include <map>

namespace tofir::eval {
namespace {

constexpr double kMinPersonCover = 0.30;
constexpr double kGroupShare = 0.20;
constexpr double kMinPersonCaptured = 0.60;
constexpr double kMinVisibleFraction = 0.70;

}  // namespace

const char* RoiCategoryName(RoiCategory category) {
  switch (category) {
    case RoiCategory::kSinglePerson:
      return "single person";
    case RoiCategory::kGroup:
      return "group";
    case RoiCategory::kPartialPerson:
      return "partial person";
    case RoiCategory::kNotPerson:
      return "not a person";
  }
  return "?";
}

RoiTruth LabelRoi(const ThermalFrameData& frame, const detector::Roi& roi) {
  std::map<int, int> index_of;  // instance id -> person index
  for (std::size_t i = 0; i < frame.people.size(); ++i) {
    index_of[frame.people[i].instance_id] = static_cast<int>(i);
  }
  std::vector<int> pixels(frame.people.size(), 0);
  int person_pixels = 0;
  for (int y = 0; y < roi.box.height; ++y) {
    const uint16_t* id = frame.instance.ptr<uint16_t>(roi.box.y + y) + roi.box.x;
    const uint8_t* m = roi.mask.ptr<uint8_t>(y);
    for (int x = 0; x < roi.box.width; ++x) {
      if (m[x] == 0) continue;
      const auto it = index_of.find(id[x]);
      if (it == index_of.end()) continue;
      ++pixels[it->second];
      ++person_pixels;
    }
  }
  RoiTruth truth;
  if (person_pixels < kMinPersonCover * roi.area_px) return truth;
  std::vector<int> order(pixels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return pixels[a] > pixels[b]; });
  truth.person = order[0];
  if (order.size() > 1 && pixels[order[1]] >= kGroupShare * person_pixels) {
    truth.category = RoiCategory::kGroup;
    return truth;
  }
  const ThermalPersonLabel& p = frame.people[order[0]];
  const bool captured = pixels[order[0]] >= kMinPersonCaptured * std::max(1, p.visible_pixels);
  truth.category = captured && p.visible_fraction >= kMinVisibleFraction
                       ? RoiCategory::kSinglePerson
                       : RoiCategory::kPartialPerson;
  return truth;
}

}  // namespace tofir::eval
