#include "detector/range/scan_segments.h"

#include <cmath>

namespace tofir::detector {

namespace {

// The segments of one pixel row or column, `length` pixels long.
void CutLine(const core::ImageF& points_C, const core::ImageU8& kept,
             const ScanSegmentConfig& config, ScanAxis axis, int line, int length,
             std::vector<ScanSegment>* out) {
  const bool row = axis == ScanAxis::kRow;
  const auto kept_at = [&](int k) { return kept.at(row ? k : line, row ? line : k) != 0; };
  const auto z_at = [&](int k) { return points_C.at(row ? k : line, row ? line : k, 2); };
  int k = 0;
  while (k < length) {
    if (!kept_at(k)) {
      ++k;
      continue;
    }
    int end = k + 1;
    while (end < length && kept_at(end) &&
           std::abs(z_at(end) - z_at(end - 1)) <= config.max_jump_m) {
      ++end;
    }
    if (end - k >= config.min_pixels) out->push_back({axis, line, k, end});
    k = end;
  }
}

}  // namespace

core::Vec3 SegmentCentroid(const core::ImageF& points_C, const ScanSegment& segment) {
  core::Vec3 sum = core::Vec3::Zero();
  for (int k = 0; k < segment.size(); ++k) {
    for (int c = 0; c < 3; ++c) sum(c) += points_C.at(segment.X(k), segment.Y(k), c);
  }
  return sum / segment.size();
}

std::vector<ScanSegment> ScanSegments(const core::ImageF& points_C, const core::ImageU8& kept,
                                      const ScanSegmentConfig& config) {
  TOFIR_CHECK(points_C.channels() == 3 && kept.width() == points_C.width() &&
              kept.height() == points_C.height());
  std::vector<ScanSegment> segments;
  for (int y = 0; y < points_C.height(); ++y) {
    CutLine(points_C, kept, config, ScanAxis::kRow, y, points_C.width(), &segments);
  }
  for (int x = 0; x < points_C.width(); ++x) {
    CutLine(points_C, kept, config, ScanAxis::kColumn, x, points_C.height(), &segments);
  }
  return segments;
}

}  // namespace tofir::detector
