#include "eval/report/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/report/previews.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "io/png_read.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kTileHeight = 240;

struct Tile {
  std::string sensor, title;
  cv::Mat bgr;  // CV_8UC3 at the sensor's resolution
};

cv::Mat ToMat(const core::ImageU8& rgb) {
  cv::Mat m(rgb.height(), rgb.width(), CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// The grey PNG of `bits` bits at `path` (io::ReadGreyPng checks its kind and size), or an empty
// image when there is no such file.
cv::Mat ReadPng(const fs::path& path, int bits) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return cv::Mat();
  return io::ReadGreyPng(path.string(), bits);
}

// Depth in mm (uint16, 0 invalid) through previews' TURBO map.
cv::Mat ColorDepth(const cv::Mat& mm) {
  core::ImageF depth_m(mm.cols, mm.rows);
  for (int y = 0; y < mm.rows; ++y) {
    for (int x = 0; x < mm.cols; ++x) {
      const uint16_t v = mm.at<uint16_t>(y, x);
      depth_m.at(x, y) = v == 0 ? 0.0f : static_cast<float>(v) * 1e-3f;
    }
  }
  return ToMat(ColorizeDepth(depth_m));
}

// A uint16 image scaled to 8 bits over the 1st..99th percentile of its non-zero values, then
// through an OpenCV colour map (or grey when map < 0).
cv::Mat ColorScaled(const cv::Mat& u16, int map) {
  std::vector<uint16_t> valid;
  for (int y = 0; y < u16.rows; ++y) {
    for (int x = 0; x < u16.cols; ++x) {
      if (u16.at<uint16_t>(y, x) != 0) valid.push_back(u16.at<uint16_t>(y, x));
    }
  }
  double lo = 0, hi = 1;
  if (!valid.empty()) {
    std::sort(valid.begin(), valid.end());
    lo = valid[valid.size() / 100];
    hi = std::max(lo + 1, static_cast<double>(valid[valid.size() * 99 / 100]));
  }
  cv::Mat grey(u16.rows, u16.cols, CV_8UC1);
  for (int y = 0; y < u16.rows; ++y) {
    for (int x = 0; x < u16.cols; ++x) {
      const uint16_t v = u16.at<uint16_t>(y, x);
      grey.at<uint8_t>(y, x) =
          v == 0 ? 0 : cv::saturate_cast<uint8_t>(255.0 * (v - lo) / (hi - lo));
    }
  }
  cv::Mat bgr;
  if (map < 0) {
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  } else {
    cv::applyColorMap(grey, bgr, map);
  }
  return bgr;
}

core::ImageU16 ToImage(const cv::Mat& u16) {
  core::ImageU16 image(u16.cols, u16.rows);
  for (int y = 0; y < u16.rows; ++y) {
    for (int x = 0; x < u16.cols; ++x) image.at(x, y) = u16.at<uint16_t>(y, x);
  }
  return image;
}

// The sensors of a frame: the manifest's order when there is one, else the ground-truth files'.
std::vector<std::string> FrameSensors(const fs::path& dir, const fs::path& frame_dir) {
  std::error_code ec;
  if (fs::exists(dir / "manifest.json", ec)) {
    const nlohmann::json manifest = ReadManifest(dir.string());
    try {
      return manifest.at("sensors").get<std::vector<std::string>>();
    } catch (const nlohmann::json::exception& e) {
      throw core::Error(core::Location{(dir / "manifest.json").string(), 0, 0},
                        std::string("malformed manifest: ") + e.what());
    }
  }
  std::vector<std::string> sensors;
  const std::string suffix = "_instance.png";
  for (fs::directory_iterator it(frame_dir / "gt", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      sensors.push_back(name.substr(0, name.size() - suffix.size()));
    }
  }
  std::sort(sensors.begin(), sensors.end());
  return sensors;
}

// The person boxes of `sensor` on a tile scaled by `scale` from the sensor's resolution; a
// malformed labels file (read from `labels_path`) is a core::Error naming it.
void DrawBoxes(const nlohmann::json& labels, const fs::path& labels_path, const std::string& sensor,
               double scale, cv::Mat* bgr) {
  try {
    for (const nlohmann::json& person : labels.value("people", nlohmann::json::array())) {
      if (!person.contains("sensors") || !person.at("sensors").contains(sensor)) continue;
      const nlohmann::json& box = person.at("sensors").at(sensor).at("box_xywh_px");
      if (box.is_null()) continue;
      // Clamped far outside any tile, so a huge box in a damaged file cannot overflow an int.
      const auto at = [&](int i) {
        return static_cast<int>(
            std::lround(std::clamp(box.at(i).get<double>() * scale, -1e6, 1e6)));
      };
      const cv::Rect r(at(0), at(1), std::max(1, at(2)), std::max(1, at(3)));
      cv::rectangle(*bgr, r, cv::Scalar(0, 255, 0), 1);
      cv::putText(*bgr, person.value("name", ""), cv::Point(r.x, std::max(8, r.y - 2)),
                  cv::FONT_HERSHEY_PLAIN, 0.7, cv::Scalar(0, 255, 0), 1);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{labels_path.string(), 0, 0},
                      std::string("malformed labels: ") + e.what());
  }
}

nlohmann::json ReadFrameLabels(const fs::path& frame_dir) {
  nlohmann::json labels;
  const std::string text = io::ReadFileText((frame_dir / "labels.json").string());
  try {
    labels = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{(frame_dir / "labels.json").string(), 0, 0},
                      std::string("cannot read labels: ") + e.what());
  }
  return labels;
}

// The class image in false colour, class 0 (nothing) black.
cv::Mat ColorClasses(const cv::Mat& m) {
  cv::Mat scaled;
  m.convertTo(scaled, CV_8UC1, 12.0);
  cv::Mat bgr;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_JET);
  bgr.setTo(cv::Scalar(0, 0, 0), m == 0);
  return bgr;
}

// The tiles of one sensor: range (distance, else depth), amplitude, temperature, counts, then
// its ground-truth instances and classes; images the frame does not hold are left out.
std::vector<Tile> SensorTiles(const fs::path& frame_dir, const std::string& s) {
  std::vector<Tile> row;
  const auto add = [&](const std::string& title, cv::Mat bgr) {
    if (!bgr.empty()) row.push_back({s, s + " " + title, std::move(bgr)});
  };
  const auto file = [&](const std::string& name, int bits = 16) {
    return ReadPng(frame_dir / name, bits);
  };
  cv::Mat m;
  if (!(m = file(s + "_distance_mm.png")).empty()) {
    add("distance", ColorDepth(m));
  } else if (!(m = file(s + "_depth_mm.png")).empty()) {
    add("depth", ColorDepth(m));
  }
  if (!(m = file(s + "_amplitude.png")).empty()) add("amplitude", ColorScaled(m, -1));
  if (!(m = file(s + "_cK.png")).empty()) add("temperature", ColorScaled(m, cv::COLORMAP_INFERNO));
  if (!(m = file(s + "_counts.png")).empty()) {
    add("counts", ColorScaled(m, cv::COLORMAP_INFERNO));
  }
  if (!(m = file("gt/" + s + "_instance.png")).empty()) {
    add("instances", ToMat(ColorizeInstances(ToImage(m))));
  }
  if (!(m = file("gt/" + s + "_class.png", 8)).empty()) add("classes", ColorClasses(m));
  return row;
}

// One row of tiles scaled to one height, each with its boxes and title, side by side. Boxes are
// drawn after scaling so that they stay one pixel wide.
cv::Mat JoinRow(const std::vector<Tile>& row, const nlohmann::json& labels,
                const fs::path& frame_dir) {
  std::vector<cv::Mat> scaled;
  for (const Tile& t : row) {
    cv::Mat s;
    const int w = std::max(1, t.bgr.cols * kTileHeight / t.bgr.rows);
    cv::resize(t.bgr, s, cv::Size(w, kTileHeight), 0, 0, cv::INTER_NEAREST);
    DrawBoxes(labels, frame_dir / "labels.json", t.sensor,
              static_cast<double>(kTileHeight) / t.bgr.rows, &s);
    cv::putText(s, t.title, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1);
    cv::copyMakeBorder(s, s, 2, 2, 2, 2, cv::BORDER_CONSTANT, cv::Scalar(40, 40, 40));
    scaled.push_back(s);
  }
  cv::Mat joined;
  cv::hconcat(scaled, joined);
  return joined;
}

// Rows stacked and padded to the widest, as an RGB image.
core::ImageU8 StackRows(std::vector<cv::Mat> row_images) {
  int width = 0;
  for (const cv::Mat& r : row_images) width = std::max(width, r.cols);
  for (cv::Mat& r : row_images) {
    cv::copyMakeBorder(r, r, 0, 0, 0, width - r.cols, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  }
  cv::Mat sheet;
  cv::vconcat(row_images, sheet);
  cv::Mat rgb;
  cv::cvtColor(sheet, rgb, cv::COLOR_BGR2RGB);
  core::ImageU8 image(rgb.cols, rgb.rows, 3);
  std::copy(rgb.data, rgb.data + rgb.total() * 3, image.data());
  return image;
}

}  // namespace

void WriteContactSheet(const std::string& dataset_dir, int64_t frame, const std::string& out_png) {
  // The frame and its labels.
  const fs::path dir(dataset_dir);
  const fs::path frame_dir = dir / FrameDirName(frame);
  std::error_code ec;
  if (!fs::is_directory(frame_dir, ec)) {
    throw core::Error(core::Location{frame_dir.string(), 0, 0}, "no such frame in the dataset");
  }
  const nlohmann::json labels = ReadFrameLabels(frame_dir);

  // A row of tiles per sensor that has images.
  std::vector<std::vector<Tile>> rows;
  for (const std::string& s : FrameSensors(dir, frame_dir)) {
    std::vector<Tile> row = SensorTiles(frame_dir, s);
    if (!row.empty()) rows.push_back(std::move(row));
  }
  if (rows.empty()) {
    throw core::Error(core::Location{frame_dir.string(), 0, 0}, "has no sensor images to show");
  }

  // Tiles scaled to one height, rows stacked and padded to the widest.
  std::vector<cv::Mat> row_images;
  for (const std::vector<Tile>& row : rows) row_images.push_back(JoinRow(row, labels, frame_dir));
  io::WritePng8(out_png, StackRows(std::move(row_images)));
}

}  // namespace tofir::eval
