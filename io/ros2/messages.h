// The ROS 2 messages tofir exports, as plain structs with their CDR serialisation (field order
// and types of the Humble definitions in io/ros2/message_definitions.cc). Only what tofir fills
// is a member; the rest (CameraInfo's binning and ROI, Image's is_bigendian) is written as its
// default, zero.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tofir::io::ros2 {

struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  static Time FromNanoseconds(uint64_t ns);
};

struct Header {
  Time stamp;
  std::string frame_id;
};

struct Image {
  Header header;
  uint32_t height = 0, width = 0;
  std::string encoding;  // "16UC1", "mono8", "rgb8"
  uint32_t step = 0;     // bytes per row
  std::string data;      // little-endian rows
};

struct CameraInfo {
  Header header;
  uint32_t height = 0, width = 0;
  std::string distortion_model;  // "plumb_bob": d = k1 k2 p1 p2 k3
  std::vector<double> d;
  std::array<double, 9> k{}, r{};
  std::array<double, 12> p{};
};

struct PointField {
  enum Type : uint8_t { kInt8 = 1, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

struct PointCloud2 {
  Header header;
  uint32_t height = 1, width = 0;
  std::vector<PointField> fields;
  uint32_t point_step = 0, row_step = 0;
  std::string data;
  bool is_dense = false;  // true: no invalid (NaN) points
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};

struct TransformStamped {
  Header header;  // frame_id: the parent
  std::string child_frame_id;
  Vector3 translation;  // of the child's origin in the parent
  Quaternion rotation;  // child axes in the parent
};

struct TFMessage {
  std::vector<TransformStamped> transforms;
};

struct Odometry {
  Header header;  // frame_id: the fixed frame of the pose
  std::string child_frame_id;
  Vector3 position;
  Quaternion orientation;
  std::array<double, 36> pose_covariance{};
  Vector3 linear, angular;  // twist, in child_frame_id
  std::array<double, 36> twist_covariance{};
};

struct String {
  std::string data;
};

// CDR (io/mcap/cdr_writer.h) with its encapsulation header.
std::string Serialize(const Image& m);
std::string Serialize(const CameraInfo& m);
std::string Serialize(const PointCloud2& m);
std::string Serialize(const TFMessage& m);
std::string Serialize(const Odometry& m);
std::string Serialize(const String& m);

}  // namespace tofir::io::ros2
