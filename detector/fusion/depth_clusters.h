// The depth-only path (`--detector depth`, and `fusion` outside the thermal camera's view;
// docs/closed_loop.md): person-sized clusters above the floor in a depth cloud. A rule, not a
// classifier, so it also finds pillars of a person's size and cannot tell a person from them.
//   1. points to the vehicle frame through the rig's mounting X_VR; keep those above
//      floor_clearance_m (the floor) and below ceiling_cut_m (the roof), within max_range_m
//      ahead or behind (a rig may face backwards) and to each side;
//   2. an occupancy grid on the floor plane in cells of cell_m; a cell with >= min_cell_points
//      points is occupied; per cell the lowest and highest point;
//   3. 8-connected components of occupied cells (OpenCV connectedComponentsWithStats);
//   4. a person: footprint between min_extent_m and max_extent_m on both axes, top in
//      [min_height_m, max_height_m] (anything reaching above is a support, a machine or a wall
//      up to the roof), lowest point below max_bottom_m (it stands on the floor), at least
//      min_points points.
// Position and covariance as the fusion's (thermal_depth_fusion.h): the mean and sample
// covariance of the cluster's points, in the rig frame. Score: 1 (the rule's decision).
#pragma once

#include <optional>
#include <vector>

#include "core/config_schema.h"
#include "core/math.h"
#include "detector/detection.h"
#include "detector/fusion/depth_cloud.h"

namespace tofir::detector {

// The scenario's detector.depth_clusters section (core/config_schema.h).
struct DepthClusterConfig {
  double cell_m = 0.1;
  double floor_clearance_m = 0.15;
  double ceiling_cut_m = 2.6;
  double max_range_m = 30;
  int min_cell_points = 2;
  double min_extent_m = 0.2;
  double max_extent_m = 1.2;
  double min_height_m = 1.0;
  double max_height_m = 2.1;
  double max_bottom_m = 0.8;
  int min_points = 15;
  double floor_sigma_m = 0.05;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("cell_m", &cell_m, "m", core::Range::Closed(0.02, 1), "occupancy grid cell");
    v->Number("floor_clearance_m", &floor_clearance_m, "m", core::Range::Closed(0, 1),
              "points lower than this are floor");
    v->Number("ceiling_cut_m", &ceiling_cut_m, "m", core::Range{0, 20, true, false},
              "points higher than this are roof");
    v->Number("max_range_m", &max_range_m, "m", core::Range{0, 100, true, false},
              "the grid reaches this far ahead, behind and to each side");
    v->Integer("min_cell_points", &min_cell_points, 1, 10000, "points that make a cell occupied");
    v->Number("min_extent_m", &min_extent_m, "m", core::Range::Closed(0, 10),
              "a person's footprint is at least this long and wide");
    v->Number("max_extent_m", &max_extent_m, "m", core::Range{0, 10, true, false},
              "... and at most this long and wide");
    v->Number("min_height_m", &min_height_m, "m", core::Range::Closed(0, 20),
              "a person's highest point is at least this high");
    v->Number("max_height_m", &max_height_m, "m", core::Range{0, 20, true, false},
              "... and at most this high (taller: a support, a machine, a wall)");
    v->Number("max_bottom_m", &max_bottom_m, "m", core::Range{0, 20, true, false},
              "a person's lowest point is below this (stands on the floor)");
    v->Integer("min_points", &min_points, 1, 1000000, "fewer points: not a person");
    v->Number("floor_sigma_m", &floor_sigma_m, "m", core::Range::Closed(0, 1),
              "added in quadrature to each axis of the points' spread");
  }
  // Rules across keys: the height window inside the kept slab, extents ordered.
  std::optional<core::ConfigProblem> CrossKeyProblem() const;
  void Validate() const;
};

std::vector<Detection> DetectDepthClusters(const DepthCloud& cloud, const core::Transform& X_VR,
                                           const DepthClusterConfig& config);

}  // namespace tofir::detector
