#include "sensor_models/camera/ray_tables.h"

#include <cstddef>

namespace tofir::sensors {

std::vector<core::Vec3> PixelCentreDirections(const core::CameraIntrinsics& intrinsics,
                                              int margin_px) {
  const int m = margin_px;
  const int Wp = intrinsics.width + 2 * m, Hp = intrinsics.height + 2 * m;
  std::vector<core::Vec3> dir_C(static_cast<std::size_t>(Wp) * Hp);
  for (int j = 0; j < Hp; ++j) {
    for (int i = 0; i < Wp; ++i) {
      dir_C[static_cast<std::size_t>(j) * Wp + i] =
          intrinsics.RayDirection(core::Vec2(i - m, j - m));
    }
  }
  return dir_C;
}

std::vector<core::Vec3> FootprintCornerDirections(const core::CameraIntrinsics& intrinsics,
                                                  int margin_px) {
  const int m = margin_px;
  const int Wp = intrinsics.width + 2 * m, Hp = intrinsics.height + 2 * m;
  std::vector<core::Vec3> dir_C(static_cast<std::size_t>(Wp + 1) * (Hp + 1));
  for (int j = 0; j <= Hp; ++j) {
    for (int i = 0; i <= Wp; ++i) {
      dir_C[static_cast<std::size_t>(j) * (Wp + 1) + i] =
          intrinsics.RayDirection(core::Vec2(i - m - 0.5, j - m - 0.5));
    }
  }
  return dir_C;
}

}  // namespace tofir::sensors
