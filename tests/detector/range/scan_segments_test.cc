// Scan-line segments of a two-wall image by hand: cut at the z jump and at a dropped pixel,
// short pieces dropped.
#include "detector/range/scan_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tofir::detector {
namespace {

// 20 x 6 points: a wall at 3 m left of column 10, one at 5 m from it (no mixed pixels).
core::ImageF TwoWalls() {
  core::ImageF p(20, 6, 3);
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 20; ++x) {
      p.at(x, y, 0) = 0.02f * (x - 10);
      p.at(x, y, 1) = 0.02f * (y - 3);
      p.at(x, y, 2) = x < 10 ? 3.f : 5.f;
    }
  }
  return p;
}

TEST(ScanSegments, RowsCutAtTheJumpColumnsWhole) {
  const core::ImageF p = TwoWalls();
  const core::ImageU8 kept(20, 6, 1, 1);
  const std::vector<ScanSegment> s = ScanSegments(p, kept, ScanSegmentConfig{});
  // Rows first: two per row; then one per column.
  ASSERT_EQ(s.size(), 6u * 2 + 20u);
  for (int y = 0; y < 6; ++y) {
    EXPECT_EQ(s[2 * y].axis, ScanAxis::kRow);
    EXPECT_EQ(s[2 * y].line, y);
    EXPECT_EQ(s[2 * y].begin, 0);
    EXPECT_EQ(s[2 * y].end, 10);
    EXPECT_EQ(s[2 * y + 1].begin, 10);
    EXPECT_EQ(s[2 * y + 1].end, 20);
  }
  for (int x = 0; x < 20; ++x) {
    const ScanSegment& c = s[12 + x];
    EXPECT_EQ(c.axis, ScanAxis::kColumn);
    EXPECT_EQ(c.line, x);
    EXPECT_EQ(c.size(), 6);
    EXPECT_EQ(c.X(3), x);
    EXPECT_EQ(c.Y(3), 3);
  }
}

// A dropped pixel at (4, 2): row 2's left piece splits into [0, 4) (4 pixels, kept) and [5, 10);
// column 4 into [0, 2) and [3, 6), both shorter than min_pixels 4 and dropped.
TEST(ScanSegments, ADroppedPixelCutsAndShortPiecesGo) {
  const core::ImageF p = TwoWalls();
  core::ImageU8 kept(20, 6, 1, 1);
  kept.at(4, 2) = 0;
  const std::vector<ScanSegment> s = ScanSegments(p, kept, ScanSegmentConfig{});
  ASSERT_EQ(s.size(), 6u * 2 + 1 + 19u);
  EXPECT_EQ(s[4].line, 2);
  EXPECT_EQ(s[4].begin, 0);
  EXPECT_EQ(s[4].end, 4);
  EXPECT_EQ(s[5].begin, 5);
  EXPECT_EQ(s[5].end, 10);
  for (const ScanSegment& c : s) {
    if (c.axis == ScanAxis::kColumn) {
      EXPECT_NE(c.line, 4);
    }
  }
}

// A slope below max_jump_m stays one segment: 10 cm per pixel with the default 15 cm.
TEST(ScanSegments, GradualSlopeIsOneSegment) {
  core::ImageF p(12, 1, 3);
  for (int x = 0; x < 12; ++x) {
    p.at(x, 0, 0) = 0.f;
    p.at(x, 0, 1) = 0.f;
    p.at(x, 0, 2) = 2.f + 0.1f * x;
  }
  const std::vector<ScanSegment> s =
      ScanSegments(p, core::ImageU8(12, 1, 1, 1), ScanSegmentConfig{});
  ASSERT_EQ(s.size(), 1u);  // the one-pixel columns are too short
  EXPECT_EQ(s[0].size(), 12);
}

}  // namespace
}  // namespace tofir::detector
