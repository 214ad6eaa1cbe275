#include "eval/studies/thermal_roi_export.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "detector/thermal/pca_features.h"
#include "detector/thermal/thermal_roi.h"
#include "eval/studies/thermal_training.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace {

void WriteHeader(std::ostringstream& out) {
  out << "frame_dir,world,split,environment,category,label,box_x,box_y,box_w,box_h,area_px,"
         "patch_peak,feature_mean,feature_std,feature_aspect,feature_entropy,feature_fill";
  for (int i = 0; i < detector::PcaFeatures::kInputs; ++i) out << ",p" << i;
  out << "\n";
}

// %.9g keeps every float exact.
void WriteNumber(std::ostringstream& out, double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  out << ',' << text;
}

// RFC 4180: a field is quoted, with its quotes doubled.
std::string Quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void WriteRoi(std::ostringstream& out, const ThermalFrameData& frame, const std::string& world,
              Split split, RoiCategory category, const detector::RoiSample& roi) {
  out << Quoted(frame.dir) << ',' << Quoted(world) << ',' << SplitName(split) << ','
      << frame.Environment() << ',' << RoiCategoryName(category) << ','
      << (category == RoiCategory::kSinglePerson ? 1 : 0) << ',' << roi.box.x << ',' << roi.box.y
      << ',' << roi.box.width << ',' << roi.box.height << ',' << roi.area_px;
  float patch[detector::PcaFeatures::kInputs];
  detector::ResamplePatch(roi, detector::PcaFeatures::kWidth, detector::PcaFeatures::kHeight,
                          patch);
  float peak = 0;
  for (float v : patch) peak = std::max(peak, v);
  WriteNumber(out, peak);
  for (double f : detector::ComputeRoiFeatures(roi)) WriteNumber(out, f);
  detector::PcaFeatures::Input(roi, patch);
  for (float v : patch) WriteNumber(out, v);
  out << "\n";
}

}  // namespace

int ExportThermalRois(const std::vector<std::string>& data_dirs, const std::string& csv_path) {
  std::vector<std::string> dirs;
  std::vector<Split> split;
  std::vector<std::string> worlds;
  ReadSplit(data_dirs, &dirs, &split, &worlds);
  const detector::SegmentationConfig config;
  std::ostringstream out;
  WriteHeader(out);
  int count = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const ThermalFrameData frame = LoadThermalFrame(dirs[i]);
    const detector::ThermalIntensity intensity =
        detector::MakeIntensity(frame.image, frame.relative, config);
    for (const detector::Roi& roi : detector::Segment(intensity, config)) {
      WriteRoi(out, frame, worlds[i], split[i], LabelRoi(frame, roi).category,
               detector::MakeRoiSample(intensity, roi));
      ++count;
    }
  }
  io::WriteFileAtomic(csv_path, out.str());
  return count;
}

}  // namespace tofir::eval
