// Occlusion by the projector-camera baseline: a surface point that the projector, b along the
// camera x axis, cannot see carries no pattern and has no depth. Its any-hit shadow ray is traced
// last, for the pixels that pass every other test (structured_light_response.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/depth_frame.h"
#include "sensor_models/structured_light/structured_light_rays.h"
#include "sensor_models/structured_light/structured_light_sample.h"

namespace tofir::sensors::structured_light {

// The shadow ray from sample s (a hit), lifted off the surface by 1e-4 max(1, r) along its
// normal, to the projector.
scenes::Ray ShadowRay(const Sample& s, const core::Vec3& projector_W);

// Traces the shadow rays of the W x H pixels whose reason is still kValid (neighbouring pixels'
// rays, converging on the projector, in one packet) and marks the blocked ones kShadow and
// invalid in `out`; returns the rays traced.
int64_t TraceProjectorShadows(const FrameRays& rays, const std::vector<Sample>& chosen, int W,
                              int H, std::vector<uint8_t>* reason, core::StructuredLightFrame* out);

}  // namespace tofir::sensors::structured_light
