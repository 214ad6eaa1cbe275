#include "eval/dataset/coco_export.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace tofir::eval {

namespace fs = std::filesystem;

namespace {

// A PNG's width and height from its IHDR chunk alone (the first 24 bytes: the 8-byte signature,
// then the chunk length and type, then width and height, big-endian), without decoding it.
void ReadPngSize(const std::string& path, int64_t* width, int64_t* height) {
  std::array<unsigned char, 24> b{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  static constexpr std::array<unsigned char, 16> kStart = {
      0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  if (!in || !std::equal(kStart.begin(), kStart.end(), b.begin())) {
    throw core::Error(core::Location{path, 0, 0}, "cannot read image: not a PNG file");
  }
  auto be32 = [&](int at) {
    return (static_cast<int64_t>(b[at]) << 24) | (static_cast<int64_t>(b[at + 1]) << 16) |
           (static_cast<int64_t>(b[at + 2]) << 8) | static_cast<int64_t>(b[at + 3]);
  };
  *width = be32(16);
  *height = be32(20);
  if (*width <= 0 || *height <= 0) {
    throw core::Error(core::Location{path, 0, 0}, "cannot read image: PNG with a zero size");
  }
}

}  // namespace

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
    ReadPngSize((frame_dir / image).string(), &width, &height);
    const int64_t image_id = frame.index + 1;
    images.push_back({{"id", image_id},
                      {"file_name", FrameDirName(frame.index) + "/" + image},
                      {"width", width},
                      {"height", height},
                      {"frame", frame.index},
                      {"time_s", frame.time_s}});

    const std::string labels_path = (frame_dir / "labels.json").string();
    std::ifstream in(labels_path);
    nlohmann::json labels;
    try {
      labels = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw core::Error(core::Location{labels_path, 0, 0}, std::string("malformed: ") + e.what());
    }
    for (const nlohmann::json& person : labels.value("people", nlohmann::json::array())) {
      if (!person.contains("sensors") || !person["sensors"].contains(sensor)) continue;
      const nlohmann::json& s = person["sensors"][sensor];
      if (!s.contains("box_xywh_px") || s["box_xywh_px"].is_null()) continue;
      const nlohmann::json& box = s["box_xywh_px"];
      annotations.push_back({{"id", next_annotation++},
                             {"image_id", image_id},
                             {"category_id", 1},
                             {"bbox", box},
                             {"area", s.value("visible_pixels", 0)},
                             {"iscrowd", 0},
                             {"instance_id", person.value("instance_id", 0)},
                             {"person", person.value("name", "")},
                             {"visible_fraction", s.value("visible_fraction", 0.0)},
                             {"range_m", person.value("range_m", 0.0)}});
    }
  }
  nlohmann::json coco;
  coco["info"] = {{"description", "tofir synthetic dataset, sensor " + sensor},
                  {"version", tofir_version}};
  coco["licenses"] = nlohmann::json::array();
  coco["categories"] = {{{"id", 1}, {"name", "person"}, {"supercategory", "person"}}};
  coco["images"] = images;
  coco["annotations"] = annotations;
  return coco;
}

}  // namespace tofir::eval
