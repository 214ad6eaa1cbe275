// The lateral-noise rays of a structured-light frame (Nguyen 2012: the sample point of a pixel
// moves by sigma_L N(0, I) px, clamped to the lateral radius R) for the pixels that
// ChooseLateralPixels picked. A shifted sample replaces the centre sample in place when it sees
// another surface (each pixel reads only its own centre once the pixels are chosen).
// A shifted ray ends at the depth bound: when it finds nothing nearer and the centre sample
// cannot be valid either, the pixel is invalid whichever sample wins and the centre stands; when
// the centre can be valid, the ray is traced again to max_range_m so that the choice is exactly
// that of a full-range ray.
#pragma once

#include <cstdint>
#include <vector>

#include "sensor_models/sensor.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/structured_light/structured_light_lateral_pixels.h"
#include "sensor_models/structured_light/structured_light_rays.h"
#include "sensor_models/structured_light/structured_light_sample.h"

namespace tofir::sensors::structured_light {

// The shift (du, dv) in px of pixel `pixel`'s sample point: sigma_px times the pixel's normal
// pair, scaled back onto the circle of radius R px when longer.
void LateralShift_px(const Exposure& exposure, uint64_t pixel, double sigma_px, int R, double* du,
                     double* dv);

// Traces the shifted rays of `pixels.shifted` and replaces the samples of `centre` (W x H) that
// they move onto another surface; returns the rays traced (re-traces included).
int64_t TraceLateralSamples(const StructuredLightCamera& camera, const FrameRays& rays,
                            const Exposure& exposure, const LateralPixels& pixels,
                            std::vector<Sample>* centre);

}  // namespace tofir::sensors::structured_light
