// Small generated scenes for the thermal ROI detector (until `tofir dataset` specs cover it):
// short mine drifts and offices seen by one world-mounted FLIR A300, with 2-5 people standing,
// walking, crouching, bending or carrying tripods, in groups or alone, at 4-25 m, and the
// world's own warm objects (lamps, machines, PCs, radiators) as the negatives. Each world seed
// gives one scenario (name "<tunnel|office>_w<seed>"); frames are taken at several times while
// the people move. Scenarios are YAML text read by the strict scenario reader.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/scenario.h"

namespace tofir::eval {

struct ThermalSceneOptions {
  bool office = false;
  uint64_t world_seed = 1;
  // Overrides for the stress sweeps; drawn from the seed when absent.
  std::optional<double> rock_temperature_c;  // tunnel only
  std::optional<double> air_temperature_c;
  std::optional<double> mist_visibility_m;  // homogeneous mist
  bool relative = false;                    // the camera's relative (AGC) mode
};

core::Scenario MakeThermalScene(const ThermalSceneOptions& options);
// Frame times of a scene: 0, 0.8, 1.6, ... s.
constexpr double kThermalSceneFrameStep_s = 0.8;

// Renders frames_per_world frames of `worlds` scenes (alternately tunnel and office, world seeds
// first_seed, first_seed + 1, ...) into out_dir/frames/NNNNNN (docs/dataset.md), thermal only.
// Returns the number of frames written.
int WriteThermalSceneDataset(const std::string& out_dir, int worlds, int frames_per_world,
                             uint64_t first_seed, int threads);

}  // namespace tofir::eval
