// Step 1 of the range detector (docs/range_detector.md; the Stanford range + IR detector's
// first stage): a ToF pixel that straddles a depth discontinuity integrates the near and the
// far surface and reads a distance between them, a "flying pixel" that belongs to neither. A
// valid pixel is dropped when the variance of z (camera frame, along the optical axis) over the
// valid pixels of its 3x3 neighbourhood exceeds max_z_variance_m2, a threshold chosen on
// validation data (tofir train-range).
#pragma once

#include <optional>

#include "core/config_schema.h"
#include "core/image.h"

namespace tofir::detector {

struct FlyingPixelConfig {
  double max_z_variance_m2 = 0.01;  // (10 cm)²
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("max_z_variance_m2", &max_z_variance_m2, "m²", core::Range{0, 100, true, false},
              "a pixel whose 3×3 neighbourhood's z varies more is a flying pixel");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

// The variance of z over the valid pixels of each valid pixel's 3x3 neighbourhood (itself
// included; population variance), NaN at invalid pixels. points_C: H x W x 3, NaN invalid.
core::ImageF NeighbourhoodZVariance(const core::ImageF& points_C);

// 1 where a pixel is valid and not a flying pixel, else 0 (H x W).
core::ImageU8 KeptPixels(const core::ImageF& points_C, const FlyingPixelConfig& config);

}  // namespace tofir::detector
