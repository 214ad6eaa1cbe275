// The ToF camera's response (docs/tof.md "Model"): the light per bucket and pixel in radiance
// units, the mean over each pixel's footprint of the LED's return and the medium's backscatter
// (mist), plus one diffuse bounce (multipath) and the lamps' unmodulated light.
#pragma once

#include <vector>

#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/tof/tof_bucket_poses.h"
#include "sensor_models/tof/tof_frame_renderer.h"

namespace tofir::sensors::internal {

// Sizes the frame's buffers (b->light, the corner grids; b->patch and b->lamp_amb cleared) and,
// for footprints of few rays, points R's footprint cache at b's (cleared).
void PrepareFrameBuffers(FrameRenderer* R, FrameBuffers* b);

// Bucket k's light into b->light[k]: R and `scene` posed for it, the pixels it traces (adaptive:
// b->dynamic of buckets 1-3) sampled, uniformly or adaptively, and their multipath added; in
// bucket 0 also the lamps' share of the ambient light (b->lamp_amb).
void LightBucket(const scenes::World& world, const BucketPoses& bp, int k, scenes::RayScene* scene,
                 FrameRenderer* R, FrameBuffers* b);

// Every traced pixel of bucket k supersampled over its footprint (scene posed blurred).
void SampleUniformly(const FrameRenderer& R, const BucketPoses& bp, int k, scenes::RayScene* scene,
                     FrameBuffers* b);

// One diffuse bounce added to the light of bucket k's traced pixels.
void AddMultipath(const FrameRenderer& R, int k, FrameBuffers* b);

// The lamps' unmodulated light on what each pixel sees at bucket 0 (LampAmbient), into
// b->lamp_amb; left 0 without lamps.
void ShadeLamps(const FrameRenderer& R, const scenes::World& world, const BucketPoses& bp,
                FrameBuffers* b);

// The lamps' light, the same in the four buckets, added to every bucket's ambient light.
void AddLampAmbient(FrameBuffers* b);

}  // namespace tofir::sensors::internal
