// Thermal frames of a dataset folder for the ROI detector's training and evaluation: what the
// detector sees (the thermal image) and, for labelling only, the ground truth (instance image,
// people in labels.json). Reads the frames/NNNNNN layout of docs/dataset.md.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/studies/dataset_frames.h"

namespace tofir::eval {

struct ThermalPersonLabel {
  int instance_id = 0;
  std::string name;
  std::string pose;
  double visible_fraction = 0;  // in the thermal camera
  int visible_pixels = 0;
};

// The frame keys (DatasetFrame: folder, frame index, scenario, world seed) and the images.
struct ThermalFrameData : DatasetFrame {
  std::string sensor;  // thermal sensor name (file prefix)
  bool relative = false;
  cv::Mat image;     // CV_32F (H x W): apparent temperature in C, or counts; NaN invalid
  cv::Mat instance;  // CV_16U ground-truth instance ids
  std::vector<ThermalPersonLabel> people;
  // "office" when the scenario name contains it, else "tunnel" (for the segmentation table).
  std::string Environment() const;
};

// The frame folders of a dataset (DIR/frames/*, sorted), or DIR itself when it is one frame.
// core::Error naming DIR when there are none, or none with a thermal image
// (<sensor>_cK.png or <sensor>_counts.png).
std::vector<std::string> ListThermalFrames(const std::string& dataset_dir);
// core::Error naming the file for a missing or unreadable one. Without `images` only
// labels.json is read.
ThermalFrameData LoadThermalFrame(const std::string& frame_dir, bool images = true);

}  // namespace tofir::eval
