// coco_<sensor>.json against frames built here the way the dataset writer lays them out
// (frames/NNNNNN/ with the sensor's images and labels.json): images, annotations and the one
// category, bbox [x, y, w, h] and area checked against OpenCV's boundingRect and countNonZero of
// the person's pixels in an instance image, the segmentation RLE decoded back into that mask,
// the image chosen per sensor, and errors naming files.
#include "eval/dataset/coco_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/dataset/dataset_manifest.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The sensor's entry of labels.json for the pixels of `id` in an instance image: what
// eval/dataset/labels.cc writes (docs/dataset.md), computed here with OpenCV.
json SensorLabel(const cv::Mat& instance, uint16_t id, double visible_fraction) {
  cv::Mat mask = instance == id;
  const int visible = cv::countNonZero(mask);
  json s;
  s["visible_pixels"] = visible;
  s["visible_fraction"] = visible_fraction;
  if (visible == 0) {
    s["box_xywh_px"] = nullptr;
  } else {
    const cv::Rect r = cv::boundingRect(mask);
    s["box_xywh_px"] = json::array({r.x, r.y, r.width, r.height});
  }
  return s;
}

// A frame folder: `images` (name -> width x height) as 16-bit PNGs, labels.json holding
// `people`, and `instance` as the ground-truth instance image of the ToF and thermal camera;
// returns its record.
FrameRecord WriteFrame(const fs::path& dir, int64_t index,
                       const std::vector<std::pair<std::string, cv::Size>>& images,
                       const json& people, const cv::Mat& instance = cv::Mat()) {
  FrameRecord r;
  r.index = index;
  r.time_s = 0.2 * index;
  const fs::path frame = dir / FrameDirName(index);
  fs::create_directories(frame / "gt");
  for (const auto& [name, size] : images) {
    EXPECT_TRUE(cv::imwrite((frame / name).string(), cv::Mat(size, CV_16UC1, cv::Scalar(7))));
    r.files[name] = FileEntry{"0", 1};
  }
  for (const char* sensor : {"tof", "thermal"}) {
    if (instance.empty()) continue;
    const std::string name = std::string("gt/") + sensor + "_instance.png";
    EXPECT_TRUE(cv::imwrite((frame / name).string(), instance));
    r.files[name] = FileEntry{"0", 1};
  }
  json labels;
  labels["frame"] = index;
  labels["people"] = people;
  std::ofstream((frame / "labels.json").string()) << labels.dump(1);
  r.files["labels.json"] = FileEntry{"0", 1};
  return r;
}

// Two people in a 176 x 144 ToF instance image: a rectangle and an L shape (whose box is not
// its pixel count), and one person the ToF does not see.
struct Scene {
  cv::Mat instance = cv::Mat(144, 176, CV_16UC1, cv::Scalar(0));
  Scene() {
    instance(cv::Rect(10, 20, 30, 40)).setTo(3);   // person 3: x 10..39, y 20..59
    instance(cv::Rect(100, 50, 5, 60)).setTo(4);   // person 4: a vertical bar ...
    instance(cv::Rect(100, 105, 40, 5)).setTo(4);  // ... and a foot: x 100..139, y 50..109
    instance(cv::Rect(120, 10, 8, 8)).setTo(9);    // another sensor's instance id
  }
  json People() const {
    json a = {{"name", "alice"}, {"instance_id", 3}, {"range_m", 4.5}};
    a["sensors"]["tof"] = SensorLabel(instance, 3, 0.9);
    a["sensors"]["thermal"] = SensorLabel(instance, 3, 1.0);
    json b = {{"name", "bob"}, {"instance_id", 4}, {"range_m", 7.25}};
    b["sensors"]["tof"] = SensorLabel(instance, 4, 0.5);
    json c = {{"name", "carol"}, {"instance_id", 5}, {"range_m", 30.0}};
    c["sensors"]["tof"] = SensorLabel(instance, 5, 0.0);  // not visible: box null
    return json::array({a, b, c});
  }
};

TEST(CocoExport, ImagesAnnotationsAndCategoryFromTheLabels) {
  const fs::path dir = testing::TempDir("coco_export");
  const Scene scene;
  const std::vector<FrameRecord> frames = {
      WriteFrame(dir, 0, {{"tof_amplitude.png", {176, 144}}, {"gt/tof_depth_mm.png", {176, 144}}},
                 scene.People(), scene.instance),
      // No ToF image: no COCO image, nor annotations.
      WriteFrame(dir, 1, {{"thermal_cK.png", {320, 240}}}, scene.People(), scene.instance),
      WriteFrame(dir, 2, {{"tof_amplitude.png", {176, 144}}}, scene.People(), scene.instance),
  };
  const json coco = MakeCoco(dir.string(), frames, "tof", "1.2.3");

  ASSERT_EQ(coco["categories"].size(), 1u);
  EXPECT_EQ(coco["categories"][0]["id"], 1);
  EXPECT_EQ(coco["categories"][0]["name"], "person");
  EXPECT_TRUE(coco["licenses"].is_array());
  EXPECT_EQ(coco["info"]["version"], "1.2.3");

  // Image ids are frame index + 1; sizes from the PNG headers.
  ASSERT_EQ(coco["images"].size(), 2u);
  const json& image0 = coco["images"][0];
  EXPECT_EQ(image0["id"], 1);
  EXPECT_EQ(image0["file_name"], "frames/000000/tof_amplitude.png");
  EXPECT_EQ(image0["width"], 176);
  EXPECT_EQ(image0["height"], 144);
  EXPECT_EQ(coco["images"][1]["id"], 3);
  EXPECT_DOUBLE_EQ(coco["images"][1]["time_s"].get<double>(), 0.4);

  // Two visible people per image, ids 1, 2, ... in frame then person order.
  const json& annotations = coco["annotations"];
  ASSERT_EQ(annotations.size(), 4u);
  for (std::size_t i = 0; i < annotations.size(); ++i) {
    const json& a = annotations[i];
    EXPECT_EQ(a["id"], static_cast<int>(i) + 1);
    EXPECT_EQ(a["image_id"], i < 2 ? 1 : 3);
    EXPECT_EQ(a["category_id"], 1);
    EXPECT_EQ(a["iscrowd"], 0);
  }
  // bbox [x, y, w, h]: the tight box of the person's pixels; area: their count.
  EXPECT_EQ(annotations[0]["bbox"], json::array({10, 20, 30, 40}));
  EXPECT_EQ(annotations[0]["area"], 30 * 40);
  EXPECT_EQ(annotations[1]["bbox"], json::array({100, 50, 40, 60}));
  EXPECT_EQ(annotations[1]["area"], 5 * 60 + 35 * 5);
  EXPECT_EQ(annotations[0]["person"], "alice");
  EXPECT_EQ(annotations[1]["instance_id"], 4);
  EXPECT_DOUBLE_EQ(annotations[1]["visible_fraction"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(annotations[1]["range_m"].get<double>(), 7.25);
  // segmentation: the RLE of the person's pixels, decoded here back into its mask.
  for (const json& a : annotations) {
    EXPECT_EQ(a["segmentation"]["size"], json::array({144, 176}));
    cv::Mat decoded(176, 144, CV_8UC1, cv::Scalar(0));  // transposed: COCO runs go down columns
    std::size_t at = 0;
    bool inside = false;
    for (const json& run : a["segmentation"]["counts"]) {
      const std::size_t n = run.get<std::size_t>();
      if (inside) decoded.reshape(1, 1).colRange(at, at + n).setTo(1);
      at += n;
      inside = !inside;
    }
    EXPECT_EQ(at, 176u * 144u);
    const cv::Mat mask = scene.instance == a["instance_id"].get<uint16_t>();
    EXPECT_EQ(cv::countNonZero(decoded.t() != (mask / 255)), 0) << a["person"];
  }
  EXPECT_EQ(coco["info"]["image_bit_depth"], 16);
  // Every box lies inside its image.
  for (const json& a : annotations) {
    const std::vector<int> b = a["bbox"].get<std::vector<int>>();
    EXPECT_GE(b[0], 0);
    EXPECT_GE(b[1], 0);
    EXPECT_LE(b[0] + b[2], 176);
    EXPECT_LE(b[1] + b[3], 144);
  }

  // The thermal COCO: only frame 1 has a thermal image; one person with a thermal entry.
  const json thermal = MakeCoco(dir.string(), frames, "thermal", "1.2.3");
  ASSERT_EQ(thermal["images"].size(), 1u);
  EXPECT_EQ(thermal["images"][0]["width"], 320);
  EXPECT_EQ(thermal["images"][0]["file_name"], "frames/000001/thermal_cK.png");
  ASSERT_EQ(thermal["annotations"].size(), 1u);
  EXPECT_EQ(thermal["annotations"][0]["image_id"], 2);
}

TEST(CocoExport, MaskRleRunsGoDownColumnsStartingOutside) {
  // 3 rows x 2 columns; column-major order: (0,0) (1,0) (2,0) (0,1) (1,1) (2,1).
  cv::Mat instance = (cv::Mat_<uint16_t>(3, 2) << 5, 0, 5, 5, 0, 5);
  EXPECT_EQ(MaskRle(instance, 5), json({{"size", {3, 2}}, {"counts", {0, 2, 2, 2}}}));
  EXPECT_EQ(MaskRle(instance, 0), json({{"size", {3, 2}}, {"counts", {2, 2, 2}}}));
  EXPECT_EQ(MaskRle(instance, 7), json({{"size", {3, 2}}, {"counts", {6}}}));
}

TEST(CocoExport, ImageFileIsTheMeasurementElseTheGroundTruthDepth) {
  FileTable files;
  EXPECT_EQ(CocoImageFile(files, "tof"), "");
  files["gt/tof_depth_mm.png"] = {};
  EXPECT_EQ(CocoImageFile(files, "tof"), "gt/tof_depth_mm.png");
  files["tof_depth_mm.png"] = {};
  EXPECT_EQ(CocoImageFile(files, "tof"), "tof_depth_mm.png");
  files["tof_counts.png"] = {};
  EXPECT_EQ(CocoImageFile(files, "tof"), "tof_counts.png");
  files["tof_cK.png"] = {};
  EXPECT_EQ(CocoImageFile(files, "tof"), "tof_cK.png");
  files["tof_amplitude.png"] = {};
  EXPECT_EQ(CocoImageFile(files, "tof"), "tof_amplitude.png");
  EXPECT_EQ(CocoImageFile(files, "thermal"), "");
}

// MakeCoco over `frames` fails with a core::Error at `file` whose message holds `what`.
void ExpectCocoErrorAt(const fs::path& dir, const std::vector<FrameRecord>& frames,
                       const fs::path& file, const std::string& what) {
  try {
    MakeCoco(dir.string(), frames, "tof", "v");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().file, file.string());
    EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
  }
}

TEST(CocoExport, MalformedLabelsAndNonPngImagesAreErrorsNamingTheFile) {
  const fs::path dir = testing::TempDir("coco_export_errors");
  std::vector<FrameRecord> frames = {WriteFrame(dir, 0, {{"tof_amplitude.png", {8, 8}}}, {})};
  const fs::path labels = dir / FrameDirName(0) / "labels.json";
  std::ofstream(labels.string()) << "{\"people\": [";
  ExpectCocoErrorAt(dir, frames, labels, "malformed");
  const fs::path image = dir / FrameDirName(0) / "tof_amplitude.png";
  std::ofstream(image.string()) << "not a png at all, but long enough";
  ExpectCocoErrorAt(dir, frames, image, "not a PNG");
}

}  // namespace
}  // namespace tofir::eval
