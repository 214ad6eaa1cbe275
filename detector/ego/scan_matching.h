// Scan matching (docs/closed_loop.md "Ego-motion"): the vehicle's planar motion between two
// depth clouds by point-to-plane ICP against the static background, with OpenCV's
// surface_matching module (cv::ppf_match_3d::ICP: Picky ICP with a median + k·MAD rejection of
// far correspondences, Low's linearised point-to-plane step, a coarse-to-fine pyramid over the
// model's points; normals by cv::ppf_match_3d::computeNormalsPC3d, a plane fit to each point's
// k nearest neighbours). Both clouds are taken to the vehicle frame through the rig's mounting
// X_VR; ICP starts from the odometry's increment and gives the 6-DoF transform X_{V_a V_b} (the
// later vehicle frame in the earlier), projected to the plane: x, y and the yaw about z.
//
// What belongs to the static background, as far as the detector knows without ground truth:
//   1. points within max_range_m of the sensor (far points are noisy and sparse);
//   2. a ToF camera's points only where they cannot have wrapped: their ray meets the floor
//      (z = 0 in the vehicle frame, the flat floor the foot-point ranging assumes too) nearer
//      than the unambiguous range, so the surface it hit is nearer still. A wrapped surface
//      (read at r − k R_u) is a distorted copy that moves with the sensor: in a corridor it
//      looks the same from every pose and pins ICP to no motion;
//   3. no points within person_clearance_m (horizontally) of the step's person detections;
//   4. one point per voxel_m voxel (their mean): near surfaces, sampled densely, do not
//      outweigh far ones, and the cost stays bounded;
//   5. ICP's own rejection: correspondences farther than median + rejection_scale · 1.4826 MAD
//      are dropped each iteration (an undetected walking person while a minority).
// Degeneracy (Zhang, Kaess & Singh, ICRA 2016, "solution remapping"): the planar information
// H = Σ J Jᵀ of the inlier correspondences, J = (n_x, n_y, (p × n)_z / ρ) with n the scene
// normal (none from normals within 25° of vertical: a floor's tilt is its noise), p the moved
// point and ρ the points' RMS horizontal radius (the yaw as the displacement it gives there),
// divided by the number N of points. ICP's correction to the odometry is kept along an
// eigenvector of H whose eigenvalue λ is at least min_constraint (a direction the scene's shape
// constrains: a floor constrains none of x, y, yaw, a straight corridor's walls not x) and whose
// standard error residual / √(N λ) is at most max_sigma_m (the default 3 mm: half of what the
// default odometry's 1 % scale error gives over a 0.2 s frame at 3 m/s); the odometry's
// increment stays along the others.
// The match is refused, and the caller falls back to the odometry, when a cloud has fewer than
// kMinScanPoints points, when after ICP fewer than min_inlier_fraction of the model's points lie
// within match_distance_m of the scene, when the inliers' RMS point-to-plane distance exceeds
// max_residual_m, when no planar direction is constrained, or when the kept correction exceeds
// max_correction_m or max_correction_deg (no drift is that large over one frame: ICP converged
// elsewhere).
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/config_schema.h"
#include "core/math.h"
#include "detector/detection.h"
#include "detector/ego/dead_reckoning.h"
#include "detector/fusion/depth_cloud.h"

namespace tofir::detector {

// The scenario's detector.icp section (core/config_schema.h).
struct IcpConfig {
  double max_range_m = 10;
  double person_clearance_m = 0.8;
  double voxel_m = 0.1;
  int normal_neighbours = 12;
  int iterations = 100;
  double tolerance = 0.005;
  double rejection_scale = 2.5;
  int levels = 4;
  double match_distance_m = 0.2;
  double min_inlier_fraction = 0.5;
  double max_residual_m = 0.05;
  double min_constraint = 0.005;
  double max_sigma_m = 0.003;
  double max_correction_m = 0.1;
  double max_correction_deg = 1;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("max_range_m", &max_range_m, "m", core::Range{0, 100, true, false},
              "points farther from the depth sensor are dropped");
    v->Number("person_clearance_m", &person_clearance_m, "m", core::Range::Closed(0, 5),
              "points this near a person detection (horizontally) are dropped");
    v->Number("voxel_m", &voxel_m, "m", core::Range::Closed(0.01, 1),
              "the clouds keep one point (the mean) per voxel of this size");
    v->Integer("normal_neighbours", &normal_neighbours, 3, 50,
               "k: a point's normal is the plane fitted to its k nearest neighbours");
    v->Integer("iterations", &iterations, 1, 10000,
               "ICP iterations at the finest level (level l gets iterations / (l + 1))");
    v->Number("tolerance", &tolerance, "—", core::Range{0, 1, true, false},
              "ICP stops a level when its error changes by less than this share");
    v->Number("rejection_scale", &rejection_scale, "—", core::Range::Closed(0, 10),
              "correspondences beyond median + this × 1.4826 MAD are rejected (0: none)");
    v->Integer("levels", &levels, 1, 10, "ICP pyramid levels over the model's points");
    v->Number("match_distance_m", &match_distance_m, "m", core::Range{0, 10, true, false},
              "after ICP, a model point within this of the scene is an inlier");
    v->Number("min_inlier_fraction", &min_inlier_fraction, "—", core::Range::Closed(0, 1),
              "fewer inliers: the match is refused");
    v->Number("max_residual_m", &max_residual_m, "m", core::Range{0, 10, true, false},
              "a larger RMS point-to-plane distance of the inliers: the match is refused");
    v->Number("min_constraint", &min_constraint, "—", core::Range{0, 1, true, false},
              "a planar direction whose information per point is below this keeps the "
              "odometry's increment ...");
    v->Number("max_sigma_m", &max_sigma_m, "m", core::Range{0, 1, true, false},
              "... and so does one whose standard error exceeds this");
    v->Number("max_correction_m", &max_correction_m, "m", core::Range{0, 100, true, false},
              "ICP moving the odometry's increment farther than this: the match is refused");
    v->Number("max_correction_deg", &max_correction_deg, "°", core::Range{0, 180, true, false},
              "... or turning it by more than this");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

// A depth cloud prepared for matching: its kept points with their normals in the vehicle
// frame.
struct BackgroundScan {
  double time_s = 0;
  cv::Mat points_normals_V;  // N x 6 CV_32F: x, y, z (m), unit normal towards the sensor
};

// Fewer points: no match (the 6 × 6 point-to-plane system wants well over 6 correspondences).
constexpr int kMinScanPoints = 60;

// Steps 1 to 4 above, then the normals. `people`: the person detections of the cloud's frame.
BackgroundScan PrepareScan(const DepthCloud& cloud, const std::vector<Detection>& people,
                           const core::Transform& X_VR, const IcpConfig& config);

struct ScanMatch {
  bool accepted = false;
  std::string refusal;  // why not (empty when accepted)
  Pose2 motion;         // the later vehicle frame in the earlier (planar), when accepted
  double inlier_fraction = 0;
  double residual_m = 0;  // RMS point-to-plane distance of the inliers
  int constrained = 0;    // planar directions kept from ICP (0 to 3)
};

// The motion from `earlier` to `later`, ICP starting from `initial` (the odometry's increment).
ScanMatch MatchScans(const BackgroundScan& earlier, const BackgroundScan& later,
                     const Pose2& initial, const IcpConfig& config);

}  // namespace tofir::detector
