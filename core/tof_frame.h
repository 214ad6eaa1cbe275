// The frame a continuous-wave ToF camera delivers (docs/tof.md): what the
// SwissRanger gives the detector, no ground truth. Written by sensors::ToFCamera.
//
// Buckets are the four correlation samples C_k (k = 0..3 at phase offsets k pi/2) after shot
// noise, read noise, saturation and ADC quantisation, expressed in electrons (DN x gain).
// The derived images follow the textbook demodulation (Lange 2000):
//   phi = atan2(C3 - C1, C0 - C2) mod 2 pi,  A = 0.5 sqrt((C3 - C1)^2 + (C0 - C2)^2),
//   B = (C0 + C1 + C2 + C3) / 4,             d = c phi / (4 pi f)  (wraps at c / (2 f)).
#pragma once

#include <array>
#include <cstdint>

#include "core/image.h"

namespace tofir::core {

struct ToFFrame {
  int64_t frame_index = 0;
  double time_s = 0;                       // start of bucket 0's integration, s
  std::array<double, 4> bucket_start_s{};  // start of each bucket's integration, s
  double integration_time_s = 0;           // per bucket, s
  double modulation_mhz = 0;               // modulation frequency, MHz
  double unambiguous_range_m = 0;          // c / (2 f), m
  double conversion_gain_e_per_dn = 1;     // ADC gain: electrons per digital number

  std::array<ImageF, 4> bucket_e;  // raw bucket k in electrons, quantised (H x W); DN = e / gain
  ImageF distance_m;   // radial distance from the camera centre in m (H x W), NaN where invalid
  ImageF depth_m;      // z-depth along the optical axis in m (H x W), NaN where invalid
  ImageF amplitude_e;  // demodulated amplitude A in electrons (H x W), the NIR grey image
  ImageF offset_e;     // offset B in electrons (H x W): signal + ambient
  ImageF confidence;   // in [0, 1] (H x W), from the phase SNR; 0 where invalid
  ImageU8 saturated;   // 1 where any bucket reached the full well (H x W), else 0
  ImageF points_C;     // point per pixel in the camera frame (x right, y down, z forward), m
                       // (H x W x 3), NaN where invalid

  int width() const { return distance_m.width(); }
  int height() const { return distance_m.height(); }
};

}  // namespace tofir::core
