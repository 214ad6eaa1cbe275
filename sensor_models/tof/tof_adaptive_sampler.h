// The ToF camera's adaptive sampler (docs/tof.md "Adaptive sampling rule"): in each bucket, which
// pixels are traced (all in bucket 0, the dynamic ones after), which take the mean of their four
// footprint corners, and which are supersampled: those the smooth rule rejects, and smooth ones
// that an edge sweeping over the bucket may reach.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scenes/world/ray_scene.h"
#include "sensor_models/tof/tof_bucket_poses.h"
#include "sensor_models/tof/tof_frame_renderer.h"

namespace tofir::sensors::internal {

// The pixels bucket k traces, into *traced: every pixel in bucket 0 or without adaptive sampling,
// else the dynamic ones (`dynamic`: H x W); the others keep bucket 0's light (light: [bucket],
// H x W, light[k] written for them).
void ListTracedPixels(int k, bool adaptive, const std::vector<uint8_t>& dynamic,
                      std::vector<Light>* light, std::vector<int>* traced);

// Marks in *need ((H + 1) x (W + 1), cleared here) the four footprint corners of each pixel of a
// W-wide image listed in `pixels`.
void MarkFootprintCorners(const std::vector<int>& pixels, int W, int H, std::vector<uint8_t>* need);

// The corners marked in `mark` (CH x CW) in 4 x 4 tiles, tile after tile, row by row within a
// tile, so that TraceCorners' batches are compact; returns *list.
const std::vector<int>& TileOrder(const std::vector<uint8_t>& mark, int CW, int CH,
                                  std::vector<int>* list);

// For each traced pixel of bucket k from its four corners (`corners`: (H + 1) x (W + 1)): the
// smooth rule (b->smooth, H x W, 1 elsewhere), in bucket 0 whether it is one patch (b->patch), the
// image sweep of its corners over a moving bucket where it is not smooth (b->sweep, px, 0
// elsewhere), and the corners' mean light (b->light[k]).
void ClassifyByCorners(const FrameRenderer& R, int k, bool motion_static,
                       const std::vector<int>& traced, const std::vector<Corner>& corners,
                       FrameBuffers* b);

// How far an edge seen by a supersampled pixel's corners reaches over the bucket, in rows and
// columns: ceil(sweep / 2) (sweep in px, capped at W + H).
inline int SweepReach_px(double sweep, int W, int H) {
  return static_cast<int>(std::ceil(std::min<double>(0.5 * sweep, W + H)));
}

// The supersampled traced pixels (not smooth, sweep > 0) whose reach covers each row y of an
// H-row image: (*row_reach)[(*row_first)[y] .. (*row_first)[y + 1]), in traced order, so that
// rows are tested in parallel, each by one thread (row_fill: work space).
void ListSweepReach(const std::vector<int>& traced, const std::vector<uint8_t>& smooth,
                    const std::vector<double>& sweep, int W, int H, std::vector<int>* row_first,
                    std::vector<int>* row_fill, std::vector<int>* row_reach);

// The sweep test of a moving bucket k. Within the bucket an edge moves by +-sweep/2 about where
// the mid-bucket corners saw it (sweep: the image motion of its corners over the bucket), into
// pixels whose corners do not see it: a smooth pixel within sweep/2 is supersampled (b->demote,
// H x W, set here) unless the edge's time-averaged share of its area (<= integral over t in
// [1/2, 1] of sweep (t - 1/2) = sweep / 8) times the spread of the edge's phasors from the pixel's
// mean stays within the noise bound kNoiseFraction sigma_phi |Z| (b->noise_bound, taken at the
// first visit: b->bound_ready). Pixels static in buckets 1-3 (not dynamic) are left alone.
// Needs ListSweepReach's lists in b.
void DemoteNearSweeps(const FrameRenderer& R, int k, const std::vector<Corner>& corners,
                      FrameBuffers* b);

// The traced pixels to supersample: not smooth, or demoted.
void ListSampledPixels(const std::vector<int>& traced, const std::vector<uint8_t>& smooth,
                       const std::vector<uint8_t>& demote, std::vector<int>* sampled);

// Bucket k's light of the pixels in b->traced (at least one), adaptively: their corners traced
// (bucket 0) or predicted from bucket 0's where they can (PredictCorners), the corner mean where
// the smooth rule and the sweep test allow, footprints elsewhere.
void SampleAdaptively(const FrameRenderer& R, const BucketPoses& bp, int k, scenes::RayScene* scene,
                      FrameBuffers* b);

}  // namespace tofir::sensors::internal
