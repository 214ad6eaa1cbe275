#include "sensor_models/structured_light/structured_light_lateral_pixels.h"

#include <algorithm>
#include <cstddef>

#include "core/threading.h"

namespace tofir::sensors::structured_light {
namespace {

// Edge bits of a pixel: an edge to the right (bit 0) and below (bit 1); bit 2 (right) and 3
// (below) when the edge has a side that can be valid.
std::vector<uint8_t> DepthEdges(const std::vector<Sample>& centre,
                                const std::vector<uint8_t>& possible, int W, int H, int threads) {
  std::vector<uint8_t> edge(possible.size(), 0);
  core::ParallelFor(H, 8, threads, [&](int64_t b, int64_t e) {
    for (int64_t v = b; v < e; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * W + u;
        if (u + 1 < W && !SameSurface(centre[p], centre[p + 1])) {
          edge[p] |= (possible[p] || possible[p + 1]) ? 5 : 1;
        }
        if (v + 1 < H && !SameSurface(centre[p], centre[p + W])) {
          edge[p] |= (possible[p] || possible[p + W]) ? 10 : 2;
        }
      }
    }
  });
  return edge;
}

// The pixels on an edge (any, and with a possible side): a pixel's own edges and those its left
// and upper neighbours share with it.
void EdgePixels(const std::vector<uint8_t>& edge, int W, int H, int threads,
                std::vector<uint8_t>* near_edge, std::vector<uint8_t>* near_possible) {
  near_edge->assign(edge.size(), 0);
  near_possible->assign(edge.size(), 0);
  core::ParallelFor(H, 8, threads, [&](int64_t b, int64_t e) {
    for (int64_t v = b; v < e; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * W + u;
        const int left = u > 0 ? edge[p - 1] : 0, up = v > 0 ? edge[p - W] : 0;
        const int bits = edge[p] | (left & 5) | (up & 10);
        (*near_edge)[p] = (bits & 3) != 0;
        (*near_possible)[p] = (bits & 12) != 0;
      }
    }
  });
}

}  // namespace

LateralPixels ChooseLateralPixels(const std::vector<Sample>& centre, int W, int H,
                                  const core::Transform& X_CW, double z_bound_m, int R,
                                  int threads) {
  const std::size_t n_pix = centre.size();
  LateralPixels out;
  // A sample at a z-depth beyond the bound (or without a return) cannot give a valid depth,
  // whatever its noise and tests.
  out.possible.resize(n_pix);
  core::ParallelFor(static_cast<int64_t>(n_pix), 4096, threads, [&](int64_t b, int64_t e) {
    for (int64_t p = b; p < e; ++p) {
      out.possible[p] = centre[p].hit && (X_CW * centre[p].p_W).z() <= z_bound_m;
    }
  });
  const std::vector<uint8_t> edge = DepthEdges(centre, out.possible, W, H, threads);
  std::vector<uint8_t> near_possible;
  EdgePixels(edge, W, H, threads, &out.shifted, &near_possible);
  Dilate(&out.shifted, W, H, R + 1);
  Dilate(&near_possible, W, H, R + 1);
  for (std::size_t p = 0; p < n_pix; ++p) {
    out.shifted[p] = near_possible[p] || (out.shifted[p] && out.possible[p]);
  }
  return out;
}

LateralPixels EveryLateralPixel(std::size_t n_pix) {
  LateralPixels out;
  out.possible.assign(n_pix, 1);
  out.shifted.assign(n_pix, 1);
  return out;
}

void Dilate(std::vector<uint8_t>* mask, int W, int H, int r) {
  std::vector<uint8_t> tmp(mask->size(), 0);
  for (int v = 0; v < H; ++v) {
    const uint8_t* in = mask->data() + static_cast<std::size_t>(v) * W;
    uint8_t* out = tmp.data() + static_cast<std::size_t>(v) * W;
    int count = 0;
    for (int u = 0; u < std::min(r, W); ++u) count += in[u];
    for (int u = 0; u < W; ++u) {
      if (u + r < W) count += in[u + r];
      if (u - r - 1 >= 0) count -= in[u - r - 1];
      out[u] = count > 0;
    }
  }
  for (int u = 0; u < W; ++u) {
    int count = 0;
    for (int v = 0; v < std::min(r, H); ++v) count += tmp[static_cast<std::size_t>(v) * W + u];
    for (int v = 0; v < H; ++v) {
      if (v + r < H) count += tmp[static_cast<std::size_t>(v + r) * W + u];
      if (v - r - 1 >= 0) count -= tmp[static_cast<std::size_t>(v - r - 1) * W + u];
      (*mask)[static_cast<std::size_t>(v) * W + u] = count > 0;
    }
  }
}

}  // namespace tofir::sensors::structured_light
