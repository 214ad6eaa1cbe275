// One frame folder's sensor files as ROS 2 messages (docs/ros.md): every <sensor>_<product>.png
// as a sensor_msgs/Image, <sensor>_points.ply as a sensor_msgs/PointCloud2, and the camera's
// sensor_msgs/CameraInfo from the frame's calibration.yaml; frame ids <sensor>_optical_frame.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"
#include "io/ros2/messages.h"

namespace tofir::eval {

// "<sensor>_optical_frame": the camera's OpenCV frame (x right, y down, z forward).
std::string OpticalFrame(const std::string& sensor);

// A frame file that becomes a message: which sensor it belongs to and the topic's product name
// ("distance_mm", "points", "gt/instance").
struct SensorFile {
  std::string path;
  std::string sensor;
  std::string product;
  bool point_cloud = false;
};

// The <sensor>_<product>.png and _points.ply files of a frame folder (and of its gt/ folder when
// `ground_truth_images`), sorted by path; a sensor is one of the calibration's (longest name
// first). core::Error naming the file for a PNG or PLY that belongs to no sensor.
std::vector<SensorFile> ListSensorFiles(const std::string& frame_dir,
                                        const core::RigCalibration& calibration,
                                        bool ground_truth_images);

// The PNG as an image: 16-bit grey is "16UC1" for millimetre products (*_mm, the REP 118 depth
// image convention) and "mono16" otherwise; 8-bit grey "mono8", 8-bit RGB "rgb8". core::Error
// naming the file for another kind of PNG or one that does not decode.
io::ros2::Image ReadImage(const std::string& path, const std::string& product);

// The PLY's vertex rows as they are, one PointField per property ("amplitude" named
// "intensity", the name ROS viewers colour by); is_dense when every x, y, z is finite.
io::ros2::PointCloud2 ReadPointCloud(const std::string& path);

// plumb_bob: d = k1 k2 p1 p2 k3, r = identity (no rectification), p = [K | 0].
io::ros2::CameraInfo CameraInfoOf(const core::SensorCalibration& sensor);

}  // namespace tofir::eval
