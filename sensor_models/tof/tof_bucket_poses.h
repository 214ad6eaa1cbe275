// The ToF camera's four buckets in time (docs/tof.md "Buckets"): the world and the camera at the
// ends of each bucket's integration, which buckets are still, the pixels that may see a moving
// actor, and the frame renderer and scene posed for one bucket.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/sensor.h"
#include "sensor_models/tof/tof_camera.h"
#include "sensor_models/tof/tof_frame_renderer.h"

namespace tofir::sensors::internal {

// The world and the camera at the start (ray time 0) and the end (ray time 1) of each bucket's
// integration, and what stands still.
struct BucketPoses {
  std::vector<scenes::WorldPose> world_b, world_e;  // [bucket]
  std::vector<Transform> cam_b, cam_e;              // [bucket]: X_WC
  bool motion_static[4] = {};  // nothing moves over bucket k (camera and every actor part)
  bool camera_static = true;   // the camera stays at bucket 0's start pose over all four buckets
};

// The poses of the four buckets of the exposure starting at time_s, and their stillness.
BucketPoses PoseBuckets(const ToFParameters& params, const scenes::PoseSource& poses,
                        const CameraPoseFn& X_WC, double time_s);

// Fills motion_static and camera_static from the poses.
void FindStillness(BucketPoses* bp);

// The pixels (H x W, 0 or 1, resized here) that may see a moving actor in some bucket: all when
// the camera moves (buckets 1-3 then predict what they can from bucket 0's corners), none without
// adaptive sampling while it stands still (every bucket is traced), else MarkDynamicPixels'.
void MarkDynamic(const scenes::World& world, const BucketPoses& bp, const ToFParameters& params,
                 std::vector<uint8_t>* dynamic);

// Sets R's camera and actor part motions to bucket k's.
void PoseBucket(const scenes::World& world, const BucketPoses& bp, int k, FrameRenderer* R);

// Traces the corners listed (TraceCorners) in the world at the corners' ray time kCornerTime of
// bucket k, without motion blur: the corner rays all have that time, so they go as coherent
// packets through the still scene (1.6x faster than single rays in the blurred one, with the same
// hits: docs/tof.md step 1). Then the scene is posed blurred over the bucket for everything else.
// `corner_pose` is work space.
void TraceCornersStill(const FrameRenderer& R, const BucketPoses& bp, int k,
                       const std::vector<int>& list, scenes::RayScene* scene,
                       scenes::WorldPose* corner_pose, std::vector<Corner>* into);

}  // namespace tofir::sensors::internal
