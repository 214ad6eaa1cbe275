// Budgets on what an input may make tofir allocate (docs/scenario.md "Limits on what is read and
// echoed"): every count and size product an input controls is checked against one of these
// before anything is allocated for it, with one located error line that names the limit.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/config_reader.h"

namespace tofir::core {

// People of a scenario (each is an articulated mesh in the world, the ray scene and MuJoCo).
inline constexpr int64_t kMaxPeople = 1000;
// Sensors of a rig (each holds its own ray tables, images and ground truth per frame).
inline constexpr int64_t kMaxRigSensors = 64;
// Objects of a `world.type: primitives` world.
inline constexpr int64_t kMaxPrimitiveObjects = 10000;
// Pixels of one sensor (width_px x height_px): 4 Mpx, e.g. 2048 x 2048 (the largest preset has
// 640 x 480).
inline constexpr int64_t kMaxSensorPixels = int64_t{1} << 22;
// Pixels of all the sensors of a rig together: 8 Mpx (the default rig has 0.4 Mpx).
inline constexpr int64_t kMaxRigPixels = int64_t{1} << 23;
// Sensor pixels a run or dataset writes in all (frames x pixels of the sensors written): 2^40,
// about a terabyte of 16-bit PNGs before compression.
inline constexpr int64_t kMaxOutputPixels = int64_t{1} << 40;
// The recorded motion of a run (sim::PoseTrack: every actor part at every simulation step), which
// the previews and events are made from after the simulation: 4 GiB.
inline constexpr int64_t kMaxPoseTrackBytes = int64_t{4} << 30;
// Frames of a run's time line (timeline.json lists them all).
inline constexpr int64_t kMaxRunFrames = 1000000;

// The items of the list `key` of `parent`, at most `max_items` of them; core::Error at the list
// ("lists 1200 people, more than the limit of 1000") otherwise, before any item is read.
std::vector<ConfigNode> ItemsWithin(const ConfigNode& parent, std::string_view key,
                                    int64_t max_items, const std::string& what);

// "2.5 GiB", "12.0 MiB": a byte count for an error line.
std::string BytesText(double bytes);

}  // namespace tofir::core
