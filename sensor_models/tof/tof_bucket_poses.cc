// The ToF camera's buckets in time: poses, stillness, dynamic pixels, and posing for a bucket.
#include "sensor_models/tof/tof_bucket_poses.h"

#include "sensor_models/tof/tof_bucket_reuse.h"

namespace tofir::sensors::internal {

BucketPoses PoseBuckets(const ToFParameters& params, const scenes::PoseSource& poses,
                        const CameraPoseFn& X_WC, double time_s) {
  BucketPoses bp;
  bp.world_b.resize(4);
  bp.world_e.resize(4);
  bp.cam_b.resize(4);
  bp.cam_e.resize(4);
  for (int k = 0; k < 4; ++k) {
    const double tb = time_s + ToFBucketOffset_s(params, k);
    bp.world_b[k] = poses.PoseAt(tb);
    bp.world_e[k] = poses.PoseAt(tb + params.integration_time_s);
    bp.cam_b[k] = X_WC(bp.world_b[k]);
    bp.cam_e[k] = X_WC(bp.world_e[k]);
  }
  FindStillness(&bp);
  return bp;
}

void FindStillness(BucketPoses* bp) {
  for (int k = 0; k < 4; ++k) {
    const scenes::WorldPose &b = bp->world_b[k], &e = bp->world_e[k];
    bp->motion_static[k] = SameTransform(bp->cam_b[k], bp->cam_e[k]);
    for (std::size_t a = 0; a < b.X_WP.size(); ++a) {
      for (std::size_t q = 0; q < b.X_WP[a].size(); ++q) {
        bp->motion_static[k] = bp->motion_static[k] && SameTransform(b.X_WP[a][q], e.X_WP[a][q]);
      }
    }
  }
  bp->camera_static = true;
  for (int k = 0; k < 4; ++k) {
    bp->camera_static = bp->camera_static && SameTransform(bp->cam_b[k], bp->cam_b[0]) &&
                        SameTransform(bp->cam_e[k], bp->cam_b[0]);
  }
}

void MarkDynamic(const scenes::World& world, const BucketPoses& bp, const ToFParameters& params,
                 std::vector<uint8_t>* dynamic) {
  const int n_pix = params.intrinsics.width * params.intrinsics.height;
  dynamic->assign(n_pix, bp.camera_static ? 0 : 1);
  if (params.sampling == ToFSampling::kAdaptive && bp.camera_static) {
    MarkDynamicPixels(world, bp.world_b, bp.world_e, bp.cam_b[0], params.intrinsics, dynamic);
  }
}

void PoseBucket(const scenes::World& world, const BucketPoses& bp, int k, FrameRenderer* R) {
  R->camera = BucketMotion(bp.cam_b[k], bp.cam_e[k]);
  R->parts.clear();
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    for (std::size_t q = 0; q < world.actors[a].parts.size(); ++q) {
      R->parts.emplace_back(bp.world_b[k].X_WP.at(a).at(q), bp.world_e[k].X_WP.at(a).at(q));
    }
  }
}

void TraceCornersStill(const FrameRenderer& R, const BucketPoses& bp, int k,
                       const std::vector<int>& list, scenes::RayScene* scene,
                       scenes::WorldPose* corner_pose, std::vector<Corner>* into) {
  *corner_pose = bp.world_b[k];
  for (std::size_t a = 0, i = 0; a < corner_pose->X_WP.size(); ++a) {
    for (std::size_t q = 0; q < corner_pose->X_WP[a].size(); ++q, ++i) {
      corner_pose->X_WP[a][q] = R.parts[i].AtCornerTime();
    }
  }
  scene->SetPose(*corner_pose);
  R.TraceCorners(list, into);
  scene->SetPose(bp.world_b[k], &bp.world_e[k]);
}

}  // namespace tofir::sensors::internal
