// The adaptive choice of the structured-light pixels that get a lateral-noise ray. The sample
// point of a pixel moves by sigma_L N(0, I) px (clamped to the lateral radius R); only where the
// shifted point can reach another surface does it change the result, so shifted rays go to the
// pixels within R + 1 px of a depth edge between neighbouring centre samples; elsewhere the
// centre sample stands. Of those, a pixel whose centre cannot be valid needs its shifted ray only
// near an edge with a side that can be valid: near edges between samples beyond the depth bound
// every surface it can move onto lies beyond it too, and the pixel is invalid whichever sample
// wins. (Both rules take the centre samples to resolve every surface; a surface between them that
// no centre ray hits is missed alike.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "sensor_models/structured_light/structured_light_sample.h"

namespace tofir::sensors::structured_light {

struct LateralPixels {
  // 1 where the centre sample can be valid: a return with a z-depth within the depth bound
  // (W x H, row-major).
  std::vector<uint8_t> possible;
  // 1 where the pixel gets a shifted ray (W x H, row-major).
  std::vector<uint8_t> shifted;
};

// The pixels of the W x H centre samples that get a shifted ray for lateral radius R px; X_CW
// takes the samples' points to the camera frame, whose z-depth is compared with z_bound_m
// (StructuredLightCamera::valid_depth_bound_m()).
LateralPixels ChooseLateralPixels(const std::vector<Sample>& centre, int W, int H,
                                  const core::Transform& X_CW, double z_bound_m, int R,
                                  int threads);

// Every one of n_pix pixels shifted and possible, so that each shifted ray that finds nothing
// before the depth bound goes on to max_range_m: full tracing (the reference of the choice).
LateralPixels EveryLateralPixel(std::size_t n_pix);

// Separable binary dilation of a W x H mask by a (2 r + 1)^2 box (running counts).
void Dilate(std::vector<uint8_t>* mask, int W, int H, int r);

}  // namespace tofir::sensors::structured_light
