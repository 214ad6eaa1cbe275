#include "tests/detector/registration/synthetic_boards.h"

#include <cmath>
#include <limits>

#include "core/rng.h"
#include "detector/registration/thermal_edges.h"

namespace tofir::detector {
namespace {

constexpr double kBackground_K = 293.15;

// The nearest board the ray o + t d hits (t > 0), or nullptr; *t_hit its parameter.
const Board* Hit(const std::vector<Board>& boards, const core::Vec3& o, const core::Vec3& d,
                 double* t_hit) {
  const Board* nearest = nullptr;
  *t_hit = std::numeric_limits<double>::infinity();
  for (const Board& b : boards) {
    const double t = (b.z_m - o.z()) / d.z();
    if (!(t > 0) || t >= *t_hit) continue;
    const core::Vec3 p = o + t * d;
    if (std::abs(p.x() - b.x_m) <= b.half_w_m && std::abs(p.y() - b.y_m) <= b.half_h_m) {
      nearest = &b;
      *t_hit = t;
    }
  }
  return nearest;
}

}  // namespace

core::CameraIntrinsics ToFIntrinsics() {
  return core::CameraIntrinsics::FromFov(176, 144, 43.6, 34.6);
}
core::CameraIntrinsics ThermalIntrinsics() {
  return core::CameraIntrinsics::FromFov(320, 240, 25, 18.8);
}

std::vector<Board> RandomBoards(uint64_t seed, int frame) {
  std::vector<Board> boards;
  for (uint64_t i = 0; i < 6; ++i) {
    const auto u = [&](uint64_t dim, double lo, double hi) {
      return lo + (hi - lo) * core::UniformAt({seed, static_cast<uint64_t>(frame), i, dim});
    };
    Board b;
    b.z_m = u(0, 1.5, 4.5);
    // Centres within the thermal camera's field of view (25 x 18.8 degrees) at that depth.
    b.x_m = u(1, -0.2, 0.2) * b.z_m;
    b.y_m = u(2, -0.15, 0.15) * b.z_m;
    b.half_w_m = u(3, 0.1, 0.4);
    b.half_h_m = u(4, 0.1, 0.6);
    b.temperature_K = u(5, 300, 310);
    boards.push_back(b);
  }
  return boards;
}

ToFMeasurements RenderToF(const std::vector<Board>& boards) {
  ToFMeasurements tof;
  tof.intrinsics = ToFIntrinsics();
  const int w = tof.intrinsics.width, h = tof.intrinsics.height;
  tof.points_C = core::ImageF(w, h, 3, std::numeric_limits<float>::quiet_NaN());
  tof.amplitude = core::ImageF(w, h);
  tof.confidence = core::ImageF(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const core::Vec3 d = tof.intrinsics.RayDirection(core::Vec2(x, y));
      double t = 0;
      if (Hit(boards, core::Vec3::Zero(), d, &t) == nullptr) continue;
      const core::Vec3 p = t * d;
      for (int c = 0; c < 3; ++c) tof.points_C.at(x, y, c) = static_cast<float>(p[c]);
      tof.amplitude.at(x, y) = static_cast<float>(1000 / (t * t));  // one reflectance
      tof.confidence.at(x, y) = 1;
    }
  }
  return tof;
}

core::ImageF RenderThermal(const std::vector<Board>& boards, const core::Transform& X_CT) {
  const core::CameraIntrinsics k = ThermalIntrinsics();
  core::ImageF image(k.width, k.height);
  constexpr int kRays = 4;
  const core::Vec3 o = X_CT.translation();
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      double sum = 0;
      for (int j = 0; j < kRays; ++j) {
        for (int i = 0; i < kRays; ++i) {
          const core::Vec2 pixel(x - 0.5 + (i + 0.5) / kRays, y - 0.5 + (j + 0.5) / kRays);
          const core::Vec3 d = X_CT.linear() * k.RayDirection(pixel);
          double t = 0;
          const Board* b = Hit(boards, o, d, &t);
          sum += b != nullptr ? b->temperature_K : kBackground_K;
        }
      }
      image.at(x, y) = static_cast<float>(sum / (kRays * kRays));
    }
  }
  return image;
}

std::vector<RegistrationFrame> SyntheticFrames(int count, const core::Transform& X_CT) {
  std::vector<RegistrationFrame> frames;
  for (int f = 0; f < count; ++f) {
    const std::vector<Board> boards = RandomBoards(17, f);
    RegistrationFrame frame;
    frame.tof_edges = ToFEdgePoints(RenderToF(boards), ToFEdgeOptions{});
    frame.thermal_edges = ThermalEdgeMap(RenderThermal(boards, X_CT));
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace tofir::detector
