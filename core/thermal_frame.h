// The frame a thermal (LWIR microbolometer) camera delivers (docs/thermal.md
// A300)"): what the camera gives the detector, no ground truth. Written by
// sensors::ThermalCamera (docs/thermal.md).
//
// Two output modes:
//   radiometric  the camera's own calibration turns counts into apparent temperature: the
//                temperature of a blackbody (emissivity 1, no atmosphere) that would give the
//                same in-band radiance. A surface of emissivity < 1 reads colder than it is.
//   relative     automatic gain/offset (AGC) of the raw counts with a slow drift, no absolute
//                scale (the Stanford group's camera): only the order of temperatures is kept.
#pragma once

#include <cstdint>

#include "core/image.h"

namespace tofir::core {

enum class ThermalMode : uint8_t { kRadiometric, kRelative };

struct ThermalFrame {
  int64_t frame_index = 0;
  double time_s = 0;  // readout time of the frame, s
  ThermalMode mode = ThermalMode::kRadiometric;
  int adc_bits = 14;       // counts are in [0, 2^adc_bits - 1]
  double range_min_K = 0;  // radiometric: calibrated range, K (counts 0 and counts_max)
  double range_max_K = 0;

  // Apparent (blackbody-equivalent) temperature in K (H x W), NaN where the detector left its
  // calibrated range (counts at 0 or at the maximum). Radiometric mode only: empty (0 x 0) in
  // relative mode, which has no absolute scale.
  ImageF temperature_K;
  // 14-bit counts (H x W). Radiometric: the raw detector counts (linear in detector radiance,
  // vignetting and fixed-pattern noise included). Relative: the AGC output.
  ImageU16 counts;

  // The image size: the counts', or the temperatures' when a frame read back from a file has no
  // counts (eval/studies/range_data.h).
  int width() const { return counts.empty() ? temperature_K.width() : counts.width(); }
  int height() const { return counts.empty() ? temperature_K.height() : counts.height(); }
  uint16_t counts_max() const { return static_cast<uint16_t>((1u << adc_bits) - 1); }
};

}  // namespace tofir::core
