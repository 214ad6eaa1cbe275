// ToF frames of a dataset folder for the range detector's training and evaluation: what the
// detector sees (the ToF point cloud through the believed intrinsics, the registered thermal
// image, the believed calibration) and, for labelling only, the ground truth (ToF instance image,
// people in labels.json). Reads the frames/NNNNNN layout of docs/dataset.md. The depth camera
// is a ToF camera or a Kinect (structured light): both write <sensor>_depth_mm.png and
// gt/<sensor>_instance.png, so either loads as the "tof" sensor below.
//
// Files of a frame folder DIR, for ToF sensor <tof> and thermal sensor <thermal>:
//   DIR/labels.json              frame index, scenario, time, people (box3d_rig)
//   DIR/calibration.yaml         the believed calibration (eval/dataset/calibration_file.h)
//   DIR/<tof>_depth_mm.png       measured z-depth, uint16 mm, 0 = invalid
//   DIR/<thermal>_cK.png         apparent temperature, uint16 centi-Kelvin, 0 = invalid
//                                (radiometric), or DIR/<thermal>_counts.png (relative)
//   DIR/gt/<tof>_instance.png    ground-truth instance ids, uint16
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/image.h"
#include "core/math.h"
#include "core/thermal_frame.h"
#include "eval/studies/dataset_frames.h"

namespace tofir::eval {

struct RangePersonTruth {
  int instance_id = 0;  // as in gt/<tof>_instance.png (1000 + index in the scenario's people)
  std::string name;
  std::string pose;      // labels.json "pose"
  std::string carrying;  // labels.json "carrying": none, tripod, toolbox
  // labels.json sensors.<depth sensor>: the visible share of the person's pixels (occlusion by
  // the scene and other people) and whether the box touches the image border (the view cuts
  // the person off, which the visible share does not count).
  double visible_fraction = 0;
  bool truncated = false;
  // labels.json box3d_rig.center_m: the centre of the box around the posed person (accessories
  // included), in the rig frame, m. The labeller writes it from the true rig pose; it is not
  // derived from the believed calibration.
  core::Vec3 position_R = core::Vec3::Zero();
};

// The frame keys (DatasetFrame: folder, frame index, scenario, world seed), the measurements
// and the ground truth of one frame.
struct RangeFrameData : DatasetFrame {
  double time_s = 0;                               // labels.json "time_s"
  core::SensorCalibration tof;                     // believed, from calibration.yaml
  std::optional<core::SensorCalibration> thermal;  // believed; when the frame has its image
  // ToF camera frame (OpenCV axes), m (H x W x 3), NaN where the depth is invalid: each depth
  // pixel z back-projected through the believed intrinsics, p = z d / d.z with
  // d = RayDirection(pixel centre) (distortion undone).
  core::ImageF points_C;
  // Only with `thermal`. Radiometric: temperature_K from <thermal>_cK.png (NaN where 0) and
  // `counts` left empty, since the file does not hold them (ThermalFrame::width() then reads the
  // size from temperature_K). Relative: counts from <thermal>_counts.png, temperature_K
  // empty. frame_index and time_s of the frame; adc_bits and range_*_K stay at their defaults.
  core::ThermalFrame thermal_frame;
  core::ImageU16 instance;  // gt/<tof>_instance.png (H x W)
  std::vector<RangePersonTruth> people;
};

// A depth image in mm (CV_16U, 0 = invalid) as points in the camera frame (H x W x 3, m, NaN
// where invalid): p = z d / d.z, d = RayDirection(pixel centre) of the intrinsics.
core::ImageF PointsFromDepth(const cv::Mat& depth_mm, const core::CameraIntrinsics& intrinsics);
// The believed calibration's sensor `name`, or core::Error "<path>: believed.<name>: missing".
core::SensorCalibration RequireSensor(const core::RigCalibration& believed, const std::string& path,
                                      const std::string& name);
// core::Error naming the image file when its size (w x h) is not `reference`'s width x height.
void RequireSize(int w, int h, const std::string& path, int width, int height,
                 const std::string& reference);
// c / (2 f) of the ToF preset the calibration names (a scenario's modulation override is not in
// the dataset's files).
double ToFUnambiguousRange_m(const core::SensorCalibration& tof);
// The thermal image of a frame folder into *frame, as RangeFrameData::thermal_frame describes
// (radiometric <sensor>_cK.png, else relative <sensor>_counts.png); returns the file read, ""
// when the frame has neither. core::Error naming an unreadable file.
std::string ReadThermalImage(const std::string& frame_dir, const std::string& sensor,
                             core::ThermalFrame* frame);

// The frame folders of a dataset (ListFrameDirs) that hold <tof_sensor>_depth_mm.png.
// core::Error naming DIR when there are none.
std::vector<std::string> ListRangeFrames(const std::string& dataset_dir,
                                         const std::string& tof_sensor = "tof");
// core::Error naming the file for a missing or unreadable one, a sensor the calibration lacks,
// an image whose size differs from the calibration's or the depth image's.
// `calibration`: the calibration.yaml whose believed section replaces the frame's own (e.g. one
// `tofir refine-calibration` wrote); empty: the frame's.
RangeFrameData LoadRangeFrame(const std::string& frame_dir, const std::string& tof_sensor = "tof",
                              const std::string& thermal_sensor = "thermal",
                              const std::string& calibration = "");

// A frame with its split and what training and scoring add: the rig's pose over the floor F
// (labels.json rig_in_world: its height, roll and pitch; F has the rig's position and heading on
// the floor as its origin and x axis: the mounting the vehicle's computer knows) and the person
// each pixel shows.
struct SplitRangeFrame {
  RangeFrameData data;
  Split split = Split::kTrain;
  core::Transform X_FR = core::Transform::Identity();
  core::Image<int> person;
};
// Whether every frame has the thermal camera's image (the shape+ir features need it).
bool AllHaveThermal(const std::vector<SplitRangeFrame>& frames);
// The frames of the datasets, split by world as ReadDatasetSplit splits them.
std::vector<SplitRangeFrame> LoadSplitRangeFrames(const std::vector<std::string>& data_dirs,
                                                  const std::string& tof_sensor,
                                                  const std::string& thermal_sensor, bool progress,
                                                  const std::string& calibration = "");

// The person each ToF pixel shows (H x W): the index into frame.people of the person whose
// instance id the pixel has in frame.instance, or -1 (no person: background, static objects,
// the vehicle).
core::Image<int> PersonOfPixel(const RangeFrameData& frame);

}  // namespace tofir::eval
