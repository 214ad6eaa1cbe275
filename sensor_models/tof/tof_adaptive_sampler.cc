// The ToF camera's adaptive sampler: traced pixels, corner rule, sweep test, supersampling.
#include "sensor_models/tof/tof_adaptive_sampler.h"

#include <algorithm>
#include <cmath>

#include "core/threading.h"
#include "sensor_models/tof/tof_bucket_reuse.h"

namespace tofir::sensors::internal {

void ListTracedPixels(int k, bool adaptive, const std::vector<uint8_t>& dynamic,
                      std::vector<Light>* light, std::vector<int>* traced) {
  const int n_pix = static_cast<int>(dynamic.size());
  traced->clear();
  if (k == 0 || !adaptive) {
    traced->resize(n_pix);
    for (int p = 0; p < n_pix; ++p) (*traced)[p] = p;
    return;
  }
  for (int p = 0; p < n_pix; ++p) {
    if (dynamic[p]) {
      traced->push_back(p);
    } else {
      light[k][p] = light[0][p];
    }
  }
}

void MarkFootprintCorners(const std::vector<int>& pixels, int W, int H,
                          std::vector<uint8_t>* need) {
  const int CW = W + 1;
  need->assign(CW * (H + 1), 0);
  for (int p : pixels) {
    const int u = p % W, v = p / W;
    (*need)[v * CW + u] = (*need)[v * CW + u + 1] = (*need)[(v + 1) * CW + u] =
        (*need)[(v + 1) * CW + u + 1] = 1;
  }
}

const std::vector<int>& TileOrder(const std::vector<uint8_t>& mark, int CW, int CH,
                                  std::vector<int>* list) {
  list->clear();
  for (int ty = 0; ty < CH; ty += 4) {
    for (int tx = 0; tx < CW; tx += 4) {
      for (int j = ty; j < std::min(CH, ty + 4); ++j) {
        for (int i = tx; i < std::min(CW, tx + 4); ++i) {
          if (mark[j * CW + i]) list->push_back(j * CW + i);
        }
      }
    }
  }
  return *list;
}

void ClassifyByCorners(const FrameRenderer& R, int k, bool motion_static,
                       const std::vector<int>& traced, const std::vector<Corner>& corners,
                       FrameBuffers* b) {
  const int W = R.W, n_pix = R.W * R.H, CW = W + 1;
  std::vector<uint8_t>& smooth = b->smooth;
  smooth.assign(n_pix, 1);
  std::vector<double>& sweep = b->sweep;
  sweep.assign(n_pix, 0);
  std::vector<uint8_t>& patch = b->patch;
  std::vector<Light>& light = b->light[k];
  core::ParallelFor(
      static_cast<int64_t>(traced.size()), 64, R.threads, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
          const int p = traced[i], u = p % W, v = p / W;
          const Corner* c[4] = {&corners[v * CW + u], &corners[v * CW + u + 1],
                                &corners[(v + 1) * CW + u], &corners[(v + 1) * CW + u + 1]};
          bool is_patch = false;
          smooth[p] = R.Smooth(p, c, &is_patch) ? 1 : 0;
          if (k == 0) patch[p] = is_patch ? 1 : 0;
          if (!smooth[p] && !motion_static) {
            for (const Corner* x : c) sweep[p] = std::max(sweep[p], R.SweepFlow(*x));
          }
          Light sum;
          for (const Corner* x : c) sum += x->light;
          light[p] = sum * 0.25;
        }
      });
}

void ListSweepReach(const std::vector<int>& traced, const std::vector<uint8_t>& smooth,
                    const std::vector<double>& sweep, int W, int H, std::vector<int>* row_first,
                    std::vector<int>* row_fill, std::vector<int>* row_reach) {
  // Count the pixels per row, then fill each row's range.
  row_first->assign(H + 1, 0);
  for (int p : traced) {
    if (smooth[p] || !(sweep[p] > 0)) continue;
    const int v = p / W, r = SweepReach_px(sweep[p], W, H);
    for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) ++(*row_first)[y + 1];
  }
  for (int y = 0; y < H; ++y) (*row_first)[y + 1] += (*row_first)[y];
  row_reach->resize((*row_first)[H]);
  row_fill->assign(row_first->begin(), row_first->end() - 1);
  for (int p : traced) {
    if (smooth[p] || !(sweep[p] > 0)) continue;
    const int v = p / W, r = SweepReach_px(sweep[p], W, H);
    for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) {
      (*row_reach)[(*row_fill)[y]++] = p;
    }
  }
}

void DemoteNearSweeps(const FrameRenderer& R, int k, const std::vector<Corner>& corners,
                      FrameBuffers* b) {
  const int W = R.W, H = R.H, n_pix = W * H, CW = W + 1;
  b->demote.assign(n_pix, 0);
  b->noise_bound.resize(n_pix);
  b->bound_ready.assign(n_pix, 0);
  const std::vector<uint8_t>&smooth = b->smooth, &dynamic = b->dynamic;
  const std::vector<double>& sweep = b->sweep;
  const std::vector<int>&row_first = b->row_first, &row_reach = b->row_reach;
  const std::vector<Light>& light = b->light[k];
  std::vector<uint8_t>&demote = b->demote, &bound_ready = b->bound_ready;
  std::vector<double>& noise_bound = b->noise_bound;
  core::ParallelFor(H, 4, R.threads, [&](int64_t y0, int64_t y1) {
    for (int y = static_cast<int>(y0); y < y1; ++y) {
      for (int i = row_first[y]; i < row_first[y + 1]; ++i) {
        const int p = row_reach[i], u = p % W, v = p / W, r = SweepReach_px(sweep[p], W, H);
        const int q[4] = {v * CW + u, v * CW + u + 1, (v + 1) * CW + u, (v + 1) * CW + u + 1};
        const double share = std::min(1.0, sweep[p] / 8);
        for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x) {
          const int n = y * W + x;
          if (!smooth[n] || demote[n] || (dynamic[n] == 0 && k > 0)) continue;
          if (!bound_ready[n]) {
            const double z = Modulus(light[n].z);
            noise_bound[n] = kNoiseFraction * R.PhaseSigma(n, light[n], z) * z;
            bound_ready[n] = 1;
          }
          // share x the largest |z_a - mean| above the bound: one corner above it.
          for (int a : q) {
            if (AbsAbove(corners[a].light.z - light[n].z, share, noise_bound[n])) {
              demote[n] = 1;
              break;
            }
          }
        }
      }
    }
  });
}

void ListSampledPixels(const std::vector<int>& traced, const std::vector<uint8_t>& smooth,
                       const std::vector<uint8_t>& demote, std::vector<int>* sampled) {
  sampled->clear();
  for (int p : traced) {
    if (!smooth[p] || demote[p]) sampled->push_back(p);
  }
}

void SampleAdaptively(const FrameRenderer& R, const BucketPoses& bp, int k, scenes::RayScene* scene,
                      FrameBuffers* b) {
  const int CW = R.W + 1, CH = R.H + 1;
  // The corners of the pixels to trace: bucket 0 traces them, later buckets predict what they
  // can from bucket 0's and trace the rest.
  MarkFootprintCorners(b->traced, R.W, R.H, &b->need);
  std::vector<Corner>& corners = k == 0 ? b->corners0 : b->corners;
  if (k == 0) {
    TraceCornersStill(R, bp, k, TileOrder(b->need, CW, CH, &b->tiled), scene, &b->corner_pose,
                      &b->corners0);
  } else {
    PredictCorners(R, b->corners0, b->patch, b->need, b, &b->corners);
    TraceCornersStill(R, bp, k, TileOrder(b->trace, CW, CH, &b->tiled), scene, &b->corner_pose,
                      &b->corners);
  }
  // Smooth pixels take the mean of their corners; the others are supersampled, and so are the
  // smooth ones an edge may sweep into over a moving bucket.
  ClassifyByCorners(R, k, bp.motion_static[k], b->traced, corners, b);
  if (bp.motion_static[k]) {
    b->demote.assign(R.W * R.H, 0);
  } else {
    ListSweepReach(b->traced, b->smooth, b->sweep, R.W, R.H, &b->row_first, &b->row_fill,
                   &b->row_reach);
    DemoteNearSweeps(R, k, corners, b);
  }
  ListSampledPixels(b->traced, b->smooth, b->demote, &b->sampled);
  const std::vector<int>& sampled = b->sampled;
  std::vector<Light>& light = b->light[k];
  core::ParallelFor(static_cast<int64_t>(sampled.size()), 16, R.threads,
                    [&](int64_t i0, int64_t i1) {
                      for (int64_t i = i0; i < i1; ++i)
                        light[sampled[i]] = R.Footprint(sampled[i], k);
                    });
  R.edges += static_cast<int64_t>(sampled.size());
  R.primary += static_cast<int64_t>(sampled.size()) * R.P.samples_per_pixel;
}

}  // namespace tofir::sensors::internal
