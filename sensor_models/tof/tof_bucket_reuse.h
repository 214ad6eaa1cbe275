// Bucket reuse of the ToF camera (docs/tof.md "Adaptive sampling rule" 4): which pixels buckets
// 1-3 redo, and the corner returns they predict from bucket 0's corners moved rigidly with the
// parts they hit instead of tracing them.
#pragma once

#include <cstdint>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"
#include "scenes/world/world.h"
#include "sensor_models/tof/tof_frame_renderer.h"

namespace tofir::sensors::internal {

// Static camera: marks in `dynamic` (H x W, set to 0 or 1 by the caller) the pixels that may see a
// moving actor in some bucket: the image rectangle of each moving actor's world box swept over
// all four buckets (pose_b/pose_e: the world at each bucket's start and end; grown by a quarter of
// the in-bucket displacement + 1 cm for the arc of rotations), plus 2 px for lens distortion, as
// seen from X_WC0 (bucket 0's camera).
void MarkDynamicPixels(const scenes::World& world, const std::vector<scenes::WorldPose>& pose_b,
                       const std::vector<scenes::WorldPose>& pose_e, const Transform& X_WC0,
                       const core::CameraIntrinsics& intrinsics, std::vector<uint8_t>* dynamic);

// Buckets 1-3: predicts this bucket's corners marked in `need` ((H + 1) x (W + 1)) from bucket 0's
// `corners0` and `patch` (Smooth's, H x W) where it can, into `corners`, and marks in
// buffers->trace those left to trace (buffers->flow, flow_ok, usable are its work space).
void PredictCorners(const FrameRenderer& R, const std::vector<Corner>& corners0,
                    const std::vector<uint8_t>& patch, const std::vector<uint8_t>& need,
                    FrameBuffers* buffers, std::vector<Corner>* corners);

}  // namespace tofir::sensors::internal
