#include "eval/dataset/coco_export.h"

#include <cstdint>
#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/png_read.h"

namespace tofir::eval {

namespace fs = std::filesystem;

nlohmann::json MaskRle(const cv::Mat& instance, uint16_t instance_id) {
  CV_Assert(instance.type() == CV_16UC1);
  nlohmann::json counts = nlohmann::json::array();
  bool inside = false;  // COCO's runs start with the pixels outside the mask
  int64_t run = 0;
  for (int x = 0; x < instance.cols; ++x) {
    for (int y = 0; y < instance.rows; ++y) {
      if ((instance.at<uint16_t>(y, x) == instance_id) != inside) {
        counts.push_back(run);
        run = 0;
        inside = !inside;
      }
      ++run;
    }
  }
  counts.push_back(run);
  return {{"size", {instance.rows, instance.cols}}, {"counts", counts}};
}

std::string CocoImageFile(const FileTable& frame_files, const std::string& sensor) {
  for (const char* product : {"_amplitude.png", "_cK.png", "_counts.png", "_depth_mm.png"}) {
    const std::string name = sensor + product;
    if (frame_files.count(name)) return name;
  }
  const std::string gt = "gt/" + sensor + "_depth_mm.png";
  return frame_files.count(gt) ? gt : "";
}

nlohmann::json MakeCoco(const std::string& dir, const std::vector<FrameRecord>& frames,
                        const std::string& sensor, const std::string& tofir_version) {
  nlohmann::json images = nlohmann::json::array();
  nlohmann::json annotations = nlohmann::json::array();
  int64_t next_annotation = 1;
  for (const FrameRecord& frame : frames) {
    const std::string image = CocoImageFile(frame.files, sensor);
    if (image.empty()) continue;
    const fs::path frame_dir = fs::path(dir) / FrameDirName(frame.index);
    // The image size from the file's PNG header (IHDR), without decoding the image.
    int64_t width = 0, height = 0;
    const io::PngHeader png = io::ReadPngHeader((frame_dir / image).string());
    width = png.width;
    height = png.height;
    const int64_t image_id = frame.index + 1;
    images.push_back({{"id", image_id},
                      {"file_name", FrameDirName(frame.index) + "/" + image},
                      {"width", width},
                      {"height", height},
                      {"frame", frame.index},
                      {"time_s", frame.time_s}});

    const std::string labels_path = (frame_dir / "labels.json").string();
    const std::string labels_text = io::ReadFileText(labels_path);  // a bounded, regular file
    nlohmann::json labels;
    try {
      labels = nlohmann::json::parse(labels_text);
    } catch (const nlohmann::json::exception& e) {
      throw core::Error(core::Location{labels_path, 0, 0}, std::string("malformed: ") + e.what());
    }
    // The persons' masks: their pixels in the ground-truth instance image, as the boxes.
    const cv::Mat instance =
        io::ReadGreyPng((frame_dir / "gt" / (sensor + "_instance.png")).string(), 16);
    for (const nlohmann::json& person : labels.value("people", nlohmann::json::array())) {
      if (!person.contains("sensors") || !person["sensors"].contains(sensor)) continue;
      const nlohmann::json& s = person["sensors"][sensor];
      if (!s.contains("box_xywh_px") || s["box_xywh_px"].is_null()) continue;
      const nlohmann::json& box = s["box_xywh_px"];
      annotations.push_back(
          {{"id", next_annotation++},
           {"image_id", image_id},
           {"category_id", 1},
           {"bbox", box},
           {"area", s.value("visible_pixels", 0)},
           {"iscrowd", 0},
           {"segmentation", MaskRle(instance, person.value("instance_id", uint16_t{0}))},
           {"instance_id", person.value("instance_id", 0)},
           {"person", person.value("name", "")},
           {"visible_fraction", s.value("visible_fraction", 0.0)},
           {"range_m", person.value("range_m", 0.0)}});
    }
  }
  nlohmann::json coco;
  coco["info"] = {{"description", "tofir synthetic dataset, sensor " + sensor},
                  {"version", tofir_version},
                  {"image_bit_depth", 16},
                  {"image_format",
                   "16-bit single-channel PNG (uint16; read with cv2.IMREAD_UNCHANGED): "
                   "amplitude in DN (ToF), centi-Kelvin or counts (thermal), millimetres "
                   "(depth); 0 = invalid"}};
  coco["licenses"] = nlohmann::json::array();
  coco["categories"] = {{{"id", 1}, {"name", "person"}, {"supercategory", "person"}}};
  coco["images"] = images;
  coco["annotations"] = annotations;
  return coco;
}

}  // namespace tofir::eval
