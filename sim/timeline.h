// The time line of sensor exposures (docs/architecture.md): sensor s exposes at
// t_k = time_offset_s + k / rate_hz for k = 0, 1, ... while t_k < duration, and each exposure
// integrates over windows relative to t_k (ToF: four buckets, [k (t_int + t_ro), ... + t_int];
// thermal and structured light: the instant [0, 0]). The simulation must have reached an
// exposure's end before the exposure is rendered.
//
// Frames group the exposures that share a frame time k / rate_hz (sensors of one rate with
// different offsets land in one frame; each adds its offset), ordered by time: frame i of a run.
#pragma once

#include <string>
#include <vector>

namespace tofir::sim {

struct TimeWindow {
  double begin_s = 0, end_s = 0;
};

struct SensorTiming {
  std::string name;
  double rate_hz = 30;
  double time_offset_s = 0;
  std::vector<TimeWindow> windows = {TimeWindow{}};  // relative to the exposure start
};

struct Exposure {
  int sensor = 0;                   // index into the timings
  int64_t index = 0;                // k
  double start_s = 0;               // t_k (offset included)
  std::vector<TimeWindow> windows;  // absolute
  double end_s() const { return windows.empty() ? start_s : windows.back().end_s; }
};

struct TimelineFrame {
  double time_s = 0;                // the frame time k / rate (offsets not included)
  std::vector<Exposure> exposures;  // in sensor order
  double end_s() const;             // latest exposure end
};

// Every frame whose exposures start before duration_s. rate_hz must be > 0.
std::vector<TimelineFrame> MakeTimeline(const std::vector<SensorTiming>& sensors,
                                        double duration_s);

}  // namespace tofir::sim
