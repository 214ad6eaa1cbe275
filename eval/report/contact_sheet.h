// `tofir view`: a contact sheet of one dataset frame for people to look at — one row per sensor
// with its measurements colour-mapped (distance and Kinect depth: TURBO, thermal: INFERNO over the
// frame's 1st-99th percentile, amplitude: grey), its ground-truth instance and class masks, and
// the labelled person boxes drawn on every tile.
#pragma once

#include <cstdint>
#include <string>

namespace tofir::eval {

// Writes the sheet of frame `frame` of the dataset in `dir` to `out_png` (RGB PNG, atomically).
// core::Error when the frame or its files are missing.
void WriteContactSheet(const std::string& dir, int64_t frame, const std::string& out_png);

}  // namespace tofir::eval
