// Step 2 of the range detector (docs/range_detector.md): every pixel row and every pixel column
// of the kept ToF pixels (flying_pixels.h) is cut into segments, object cross-sections, at the
// depth discontinuities: a dropped pixel (invalid or flying), or a jump in z between
// neighbouring pixels larger than max_jump_m. Segments of fewer than min_pixels pixels are
// dropped (too short for the shape features of segment_features.h).
#pragma once

#include <optional>
#include <vector>

#include "core/config_schema.h"
#include "core/image.h"
#include "core/math.h"

namespace tofir::detector {

struct ScanSegmentConfig {
  double max_jump_m = 0.15;
  int min_pixels = 4;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("max_jump_m", &max_jump_m, "m", core::Range{0, 10, true, false},
              "a larger z step between neighbouring pixels cuts a segment");
    v->Integer("min_pixels", &min_pixels, 2, 1000, "shorter segments are dropped");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

enum class ScanAxis { kRow, kColumn };

// Pixels [begin, end) along pixel row (kRow) or column (kColumn) `line`.
struct ScanSegment {
  ScanAxis axis = ScanAxis::kRow;
  int line = 0;
  int begin = 0, end = 0;
  int size() const { return end - begin; }
  // The image coordinates of the segment's k-th pixel.
  int X(int k) const { return axis == ScanAxis::kRow ? begin + k : line; }
  int Y(int k) const { return axis == ScanAxis::kRow ? line : begin + k; }
};

// The mean of a segment's points (camera frame) in points_C (H x W x 3).
core::Vec3 SegmentCentroid(const core::ImageF& points_C, const ScanSegment& segment);

// All rows' segments (top to bottom, left to right), then all columns' (left to right, top to
// bottom). points_C: H x W x 3 (NaN invalid); kept: H x W (1 kept).
std::vector<ScanSegment> ScanSegments(const core::ImageF& points_C, const core::ImageU8& kept,
                                      const ScanSegmentConfig& config);

}  // namespace tofir::detector
