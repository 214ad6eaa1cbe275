// 8-bit colour previews for people to look at (not data): colour-mapped depth and instance masks.
#pragma once

#include "core/image.h"

namespace tofir::eval {

// Depth in metres (NaN or <= 0 invalid, drawn black) mapped through OpenCV's TURBO colour map
// over [0, max_m], near = blue; max_m <= 0 picks the 95th percentile of the valid depths so that
// long drifts keep their contrast. RGB.
core::ImageU8 ColorizeDepth(const core::ImageF& depth_m, double max_m = 0);
// One stable colour per instance id (black for 0); ids of actors (people, vehicle) are drawn
// saturated, static objects dimmed so that people stand out. RGB.
core::ImageU8 ColorizeInstances(const core::ImageU16& instance);

}  // namespace tofir::eval
