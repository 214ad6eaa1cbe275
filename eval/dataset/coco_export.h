// coco_<sensor>.json (docs/dataset.md): the 2D person boxes of one image sensor in COCO detection
// format, so that standard tools (pycocotools, detectron2, mmdetection) read a tofir dataset.
// Built from the frames' labels.json, whose boxes are the tight boxes of each person's pixels
// in gt/<sensor>_instance.png.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "eval/dataset/dataset_manifest.h"

namespace tofir::eval {

// COCO's uncompressed RLE of the pixels of `instance` (CV_16UC1) equal to `instance_id`:
// {"size": [height, width], "counts": [...]}, runs in column-major order, the first one of the
// pixels outside (pycocotools.mask.frPyObjects reads it).
nlohmann::json MaskRle(const cv::Mat& instance, uint16_t instance_id);

// The image a sensor's COCO entries point at, relative to a frame folder: its measurement
// (tof: _amplitude, thermal: _cK or _counts, structured light: _depth_mm) when the frame has
// one, else its ground-truth depth. Empty when the frame has neither.
std::string CocoImageFile(const FileTable& frame_files, const std::string& sensor);

// COCO for `sensor` over `frames` of the dataset in `dir`: image id = frame index + 1,
// annotation ids 1, 2, ... in frame then person order, one category "person" (id 1). Each
// annotation also carries tofir's `instance_id`, `visible_fraction` and `range_m`, and its
// `segmentation` (MaskRle of gt/<sensor>_instance.png).
nlohmann::json MakeCoco(const std::string& dir, const std::vector<FrameRecord>& frames,
                        const std::string& sensor, const std::string& tofir_version);

}  // namespace tofir::eval
