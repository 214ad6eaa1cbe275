#include "sensor_models/tof/tof_bucket_reuse.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/threading.h"

namespace tofir::sensors::internal {
namespace {

// Bucket reuse: buckets 1-3 predict a corner's return from bucket 0's corner mesh moved rigidly
// with its part, except within (relative flow + kReuseMargin_px) of a pixel that is not one
// continuous surface (occlusion can change only there: the occluding side moves against the
// other by their relative flow) and within kBorderBand_px of the image border (what enters from
// outside is unknown to bucket 0). The margin is for occluding contours of curved surfaces, whose
// rim slides over the surface and so moves by more than the flow of the points the corners hit.
constexpr double kReuseMargin_px = 0.25;
constexpr int kBorderBand_px = 2;

}  // namespace

void MarkDynamicPixels(const scenes::World& world, const std::vector<scenes::WorldPose>& pose_b,
                       const std::vector<scenes::WorldPose>& pose_e, const Transform& X_WC0,
                       const core::CameraIntrinsics& intrinsics,
                       std::vector<uint8_t>* dynamic_out) {
  const int W = intrinsics.width, H = intrinsics.height;
  std::vector<uint8_t>& dynamic = *dynamic_out;
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    scenes::Bounds box;
    bool moved = false;
    double disp = 0;
    const scenes::Actor& actor = world.actors[a];
    for (std::size_t p = 0; p < actor.parts.size(); ++p) {
      const scenes::Bounds lb = actor.parts[p].mesh.ComputeBounds();
      if (lb.Empty()) continue;
      const Transform& X0 = pose_b[0].X_WP.at(a).at(p);
      for (int k = 0; k < 4; ++k) {
        const Transform& Xb = pose_b[k].X_WP.at(a).at(p);
        const Transform& Xe = pose_e[k].X_WP.at(a).at(p);
        moved = moved || !SameTransform(Xb, X0) || !SameTransform(Xe, X0);
        for (int c = 0; c < 8; ++c) {
          const Vec3 corner((c & 1) ? lb.hi.x() : lb.lo.x(), (c & 2) ? lb.hi.y() : lb.lo.y(),
                            (c & 4) ? lb.hi.z() : lb.lo.z());
          box.Extend(Xb * corner);
          box.Extend(Xe * corner);
          disp = std::max(disp, (Xe * corner - Xb * corner).norm());
        }
      }
    }
    if (!moved || box.Empty()) continue;
    const double margin = 0.25 * disp + 0.01;
    box.lo -= Vec3::Constant(margin);
    box.hi += Vec3::Constant(margin);
    const Transform X_CW = X_WC0.inverse();
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p_W((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                     (c & 4) ? box.hi.z() : box.lo.z());
      const Vec3 p_C = X_CW * p_W;
      core::Vec2 px;
      if (p_C.z() < 0.05 || !intrinsics.Project(p_C, &px)) {
        behind = true;
        break;
      }
      u0 = std::min(u0, px.x());
      u1 = std::max(u1, px.x());
      v0 = std::min(v0, px.y());
      v1 = std::max(v1, px.y());
    }
    const int iu0 = behind ? 0 : std::max(0, static_cast<int>(std::floor(u0)) - 2);
    const int iu1 = behind ? W - 1 : std::min(W - 1, static_cast<int>(std::ceil(u1)) + 2);
    const int iv0 = behind ? 0 : std::max(0, static_cast<int>(std::floor(v0)) - 2);
    const int iv1 = behind ? H - 1 : std::min(H - 1, static_cast<int>(std::ceil(v1)) + 2);
    for (int v = iv0; v <= iv1; ++v) {
      for (int u = iu0; u <= iu1; ++u) dynamic[v * W + u] = 1;
    }
  }
}

void PredictCorners(const FrameRenderer& R, const std::vector<Corner>& corners0,
                    const std::vector<uint8_t>& patch, const std::vector<uint8_t>& need,
                    FrameBuffers* buffers_out, std::vector<Corner>* corners_out) {
  FrameBuffers& buffers = *buffers_out;
  std::vector<Corner>& corners = *corners_out;
  const int W = R.W, H = R.H, CW = W + 1, n_pix = W * H, n_corners = CW * (H + 1);
  const int threads = R.threads;
  // Later buckets: the flow of each corner's bucket-0 hit, px.
  std::vector<core::Vec2>& flow = buffers.flow;
  flow.assign(n_corners, core::Vec2::Zero());
  std::vector<uint8_t>& flow_ok = buffers.flow_ok;
  flow_ok.assign(n_corners, 1);
  core::ParallelFor(n_corners, 1024, threads, [&](int64_t b, int64_t e) {
    for (int64_t c = b; c < e; ++c) {
      if (need[c]) flow_ok[c] = R.Flow(corners0[c], static_cast<int>(c), &flow[c]);
    }
  });
  // Occlusion changes only where bucket 0 saw no continuous surface, and moves there by
  // the flow of the nearer side relative to the farther one: the pixels within that
  // relative flow (+ kReuseMargin_px) of such a pixel are not used for prediction (the
  // flow of a miss is unknown: the hits' own flow then).
  std::vector<uint8_t>& usable = buffers.usable;
  usable = patch;
  for (int p = 0; p < n_pix; ++p) {
    if (patch[p]) continue;
    const int u = p % W, v = p / W;
    const int q[4] = {v * CW + u, v * CW + u + 1, (v + 1) * CW + u, (v + 1) * CW + u + 1};
    if (!corners0[q[0]].hit && !corners0[q[1]].hit && !corners0[q[2]].hit && !corners0[q[3]].hit) {
      continue;  // nothing to occlude
    }
    double relative = 0;
    bool all = true;
    for (int a = 0; a < 4; ++a) {
      all = all && corners0[q[a]].hit && flow_ok[q[a]];
      for (int b = a + 1; b < 4; ++b) {
        relative = std::max(relative, (flow[q[a]] - flow[q[b]]).norm());
      }
    }
    if (!all) {
      for (int a : q) relative = std::max(relative, flow_ok[a] ? flow[a].norm() : W + H);
    }
    const int r = static_cast<int>(std::ceil(std::min<double>(relative + kReuseMargin_px, W + H)));
    for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) {
      for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x) usable[y * W + x] = 0;
    }
  }
  // Predict the corners off the border band (objects entering the view from outside are
  // unknown to bucket 0); what cannot be predicted is traced.
  std::vector<uint8_t>& trace = buffers.trace;
  trace.assign(n_corners, 0);
  core::ParallelFor(n_corners, 256, threads, [&](int64_t b, int64_t e) {
    int64_t predicted_hits = 0;
    for (int64_t c = b; c < e; ++c) {
      if (!need[c]) continue;
      const int i = static_cast<int>(c % CW), j = static_cast<int>(c / CW);
      const bool border = std::min({i, j, W - i, H - j}) < kBorderBand_px;
      if (border || !flow_ok[c] ||
          !R.Predict(corners0, usable, flow[c], static_cast<int>(c), &corners[c])) {
        trace[c] = 1;
      } else if (corners0[c].hit) {
        ++predicted_hits;
      }
    }
    R.predicted += predicted_hits;
  });
}

bool FrameRenderer::Flow(const Corner& c0, int c, core::Vec2* flow) const {
  *flow = core::Vec2::Zero();
  if (!c0.hit) return true;
  const Vec3 p_W = PartAtCornerTime(c0.part) * c0.p_S;
  const Transform& X = camera.AtCornerTime();
  const Vec3 p_C = X.linear().transpose() * (p_W - X.translation());
  core::Vec2 px;
  if (p_C.z() <= 0 || !P.intrinsics.Project(p_C, &px)) return false;
  *flow = px - core::Vec2(c % (W + 1) - 0.5, c / (W + 1) - 0.5);
  return true;
}

double FrameRenderer::SweepFlow(const Corner& c) const {
  if (!c.hit) return 0;
  core::Vec2 px[2];
  for (int t = 0; t < 2; ++t) {
    const Transform X = camera.At(static_cast<double>(t));
    const Vec3 p_C =
        X.linear().transpose() * (PartAt(c.part, static_cast<float>(t)) * c.p_S - X.translation());
    if (p_C.z() <= 0 || !P.intrinsics.Project(p_C, &px[t])) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return (px[1] - px[0]).norm();
}

bool FrameRenderer::Predict(const std::vector<Corner>& c0, const std::vector<uint8_t>& usable,
                            const core::Vec2& flow, int c, Corner* out) const {
  const scenes::Ray ray = CornerRay(c);
  scenes::RayHit h;
  if (!c0[c].hit) {
    SetCorner(c, ray, h, -1, out);
    return true;
  }
  const core::Vec2 source = core::Vec2(c % (W + 1), c / (W + 1)) - flow;
  const int qu = static_cast<int>(std::floor(source.x())),
            qv = static_cast<int>(std::floor(source.y()));
  const Vec3 o = ray.origin_W.cast<double>(), d = ray.direction_W.cast<double>();
  const Transform& X = PartAtCornerTime(c0[c].part);
  static constexpr int kOrder[9][2] = {{0, 0},   {-1, 0}, {1, 0},  {0, -1}, {0, 1},
                                       {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  for (const auto& step : kOrder) {
    const int u = qu + step[0], v = qv + step[1];
    if (u < 0 || v < 0 || u >= W || v >= H || !usable[v * W + u]) continue;
    const int q[4] = {v * (W + 1) + u, v * (W + 1) + u + 1, (v + 1) * (W + 1) + u,
                      (v + 1) * (W + 1) + u + 1};
    if (c0[q[0]].part != c0[c].part) continue;
    static constexpr int kTriangles[2][3] = {{0, 1, 3}, {0, 3, 2}};
    for (const auto& tri : kTriangles) {
      const Vec3 a = X * c0[q[tri[0]]].p_S, b = X * c0[q[tri[1]]].p_S, e = X * c0[q[tri[2]]].p_S;
      double t, bu, bv;
      if (!core::IntersectLineTriangle(o, d, a, b, e, 1e-14, &t, &bu, &bv)) continue;
      if (!(t > 0 && t < ray.t_far)) continue;
      // The normal of the triangle corner nearest the hit (the facet the hit most likely lies
      // on).
      const double bw = 1 - bu - bv;
      const int nearest = bw >= bu && bw >= bv ? tri[0] : bu >= bv ? tri[1] : tri[2];
      const Corner& n = c0[q[nearest]];
      h.distance_m = static_cast<float>(t);
      h.normal_W = (X.linear() * n.n_S).cast<float>();
      h.material = n.material;
      h.instance_id = n.instance;
      SetCorner(c, ray, h, c0[c].part, out);
      return true;
    }
  }
  return false;
}

}  // namespace tofir::sensors::internal
