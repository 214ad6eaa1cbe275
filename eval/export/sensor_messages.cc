#include "eval/export/sensor_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/ply_read.h"
#include "io/png_read.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;
using io::ros2::PointField;

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw core::Error(core::Location{path, 0, 0}, why);
}

// The sensor whose name + '_' starts `stem`, longest name first ("tof_front" before "tof").
const core::SensorCalibration* OwnerOf(const std::string& stem,
                                       const core::RigCalibration& calibration) {
  const core::SensorCalibration* owner = nullptr;
  for (const core::SensorCalibration& s : calibration.sensors) {
    if (stem.rfind(s.name + "_", 0) == 0 && (!owner || s.name.size() > owner->name.size())) {
      owner = &s;
    }
  }
  return owner;
}

void AddFilesOf(const fs::path& folder, const std::string& product_prefix,
                const core::RigCalibration& calibration, std::vector<SensorFile>* files) {
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".png" && ext != ".ply")) continue;
    const std::string stem = e.path().stem().string();
    const core::SensorCalibration* owner = OwnerOf(stem, calibration);
    if (!owner) Fail(e.path().string(), "belongs to no sensor of calibration.yaml");
    const std::string product = stem.substr(owner->name.size() + 1);
    const bool cloud = ext == ".ply";
    if (cloud && (product != "points" || !product_prefix.empty())) {
      Fail(e.path().string(), "a PLY file other than <sensor>_points.ply");
    }
    files->push_back({e.path().string(), owner->name, product_prefix + product, cloud});
  }
}

cv::Mat ReadRgbPng(const std::string& path) {
  const io::PngHeader h = io::ReadPngHeader(path);
  if (h.width > io::kMaxPngPixels / h.height) Fail(path, "too many pixels");
  cv::Mat bgr = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != h.width || bgr.rows != h.height) {
    Fail(path, "cannot decode the PNG (truncated or damaged)");
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat DecodePng(const std::string& path, std::string* encoding, const std::string& product) {
  const io::PngHeader h = io::ReadPngHeader(path);
  const bool millimetres =
      product.size() >= 3 && product.compare(product.size() - 3, 3, "_mm") == 0;
  if (h.color_type == 0 && h.bit_depth == 16) {
    *encoding = millimetres ? "16UC1" : "mono16";
    return io::ReadGreyPng(path, 16);
  }
  if (h.color_type == 0 && h.bit_depth == 8) {
    *encoding = "mono8";
    return io::ReadGreyPng(path, 8);
  }
  if (h.color_type == 2 && h.bit_depth == 8) {
    *encoding = "rgb8";
    return ReadRgbPng(path);
  }
  Fail(path, "a PNG of " + std::to_string(h.bit_depth) + "-bit colour type " +
                 std::to_string(h.color_type) + " (only 8/16-bit grey and 8-bit RGB are exported)");
}

uint8_t FieldType(const std::string& ply_type) {
  static const std::pair<const char*, uint8_t> kTypes[] = {
      {"int8", PointField::kInt8},       {"uint8", PointField::kUInt8},
      {"int16", PointField::kInt16},     {"uint16", PointField::kUInt16},
      {"int32", PointField::kInt32},     {"uint32", PointField::kUInt32},
      {"float32", PointField::kFloat32}, {"float64", PointField::kFloat64}};
  for (const auto& [name, type] : kTypes) {
    if (ply_type == name) return type;
  }
  throw core::Error("PLY type " + ply_type + " has no PointField type");
}

// True when the float32 x, y and z of every row are finite.
bool AllFinite(const io::PlyVertices& v) {
  std::vector<uint32_t> offsets;
  for (const io::PlyProperty& p : v.properties) {
    if ((p.name == "x" || p.name == "y" || p.name == "z") && p.type == "float32") {
      offsets.push_back(p.offset);
    }
  }
  if (offsets.size() != 3) return false;
  for (uint64_t i = 0; i < v.count; ++i) {
    for (uint32_t offset : offsets) {
      float f;
      std::memcpy(&f, v.rows.data() + i * v.stride + offset, sizeof f);
      if (!std::isfinite(f)) return false;
    }
  }
  return true;
}

}  // namespace

std::string OpticalFrame(const std::string& sensor) { return sensor + "_optical_frame"; }

std::vector<SensorFile> ListSensorFiles(const std::string& frame_dir,
                                        const core::RigCalibration& calibration,
                                        bool ground_truth_images) {
  std::vector<SensorFile> files;
  AddFilesOf(frame_dir, "", calibration, &files);
  const fs::path gt = fs::path(frame_dir) / "gt";
  if (ground_truth_images && fs::is_directory(gt)) AddFilesOf(gt, "gt/", calibration, &files);
  std::sort(files.begin(), files.end(),
            [](const SensorFile& a, const SensorFile& b) { return a.path < b.path; });
  return files;
}

io::ros2::Image ReadImage(const std::string& path, const std::string& product) {
  io::ros2::Image image;
  const cv::Mat m = DecodePng(path, &image.encoding, product);
  image.height = static_cast<uint32_t>(m.rows);
  image.width = static_cast<uint32_t>(m.cols);
  image.step = static_cast<uint32_t>(m.cols * m.elemSize());
  image.data.reserve(static_cast<std::size_t>(image.step) * image.height);
  for (int r = 0; r < m.rows; ++r) {
    image.data.append(m.ptr<char>(r), image.step);  // OpenCV holds 16-bit samples little-endian
  }
  return image;
}

io::ros2::PointCloud2 ReadPointCloud(const std::string& path) {
  io::PlyVertices v = io::ReadPlyVertices(path);
  io::ros2::PointCloud2 cloud;
  for (const io::PlyProperty& p : v.properties) {
    cloud.fields.push_back(
        {p.name == "amplitude" ? "intensity" : p.name, p.offset, FieldType(p.type), 1});
  }
  cloud.width = static_cast<uint32_t>(v.count);
  cloud.point_step = v.stride;
  cloud.row_step = static_cast<uint32_t>(v.count * v.stride);
  cloud.is_dense = AllFinite(v);
  cloud.data = std::move(v.rows);
  return cloud;
}

io::ros2::CameraInfo CameraInfoOf(const core::SensorCalibration& sensor) {
  const core::CameraIntrinsics& in = sensor.intrinsics;
  io::ros2::CameraInfo info;
  info.header.frame_id = OpticalFrame(sensor.name);
  info.width = static_cast<uint32_t>(in.width);
  info.height = static_cast<uint32_t>(in.height);
  info.distortion_model = "plumb_bob";
  info.d.assign(in.distortion.begin(), in.distortion.end());
  info.k = {in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {in.fx, 0, in.cx, 0, 0, in.fy, in.cy, 0, 0, 0, 1, 0};
  return info;
}

}  // namespace tofir::eval
