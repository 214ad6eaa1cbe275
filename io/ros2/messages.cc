#include "io/ros2/messages.h"

#include <limits>

#include "core/error.h"
#include "io/mcap/cdr_writer.h"

namespace tofir::io::ros2 {
namespace {

using mcap::CdrWriter;

void Put(CdrWriter& w, const Header& h) {
  w.Int32(h.stamp.sec);
  w.UInt32(h.stamp.nanosec);
  w.String(h.frame_id);
}

void Put(CdrWriter& w, const Vector3& v) {
  w.Float64(v.x);
  w.Float64(v.y);
  w.Float64(v.z);
}

void Put(CdrWriter& w, const Quaternion& q) {
  w.Float64(q.x);
  w.Float64(q.y);
  w.Float64(q.z);
  w.Float64(q.w);
}

template <std::size_t N>
void Put(CdrWriter& w, const std::array<double, N>& a) {
  for (double v : a) w.Float64(v);
}

}  // namespace

Time Time::FromNanoseconds(uint64_t ns) {
  constexpr uint64_t kNsPerS = 1000000000;
  if (ns / kNsPerS > static_cast<uint64_t>(std::numeric_limits<int32_t>::max())) {
    throw core::Error("ROS 2 time: " + std::to_string(ns) + " ns is past int32 seconds");
  }
  return {static_cast<int32_t>(ns / kNsPerS), static_cast<uint32_t>(ns % kNsPerS)};
}

std::string Serialize(const Image& m) {
  CdrWriter w;
  Put(w, m.header);
  w.UInt32(m.height);
  w.UInt32(m.width);
  w.String(m.encoding);
  w.UInt8(0);  // is_bigendian
  w.UInt32(m.step);
  w.Bytes(m.data);
  return w.Take();
}

std::string Serialize(const CameraInfo& m) {
  CdrWriter w;
  Put(w, m.header);
  w.UInt32(m.height);
  w.UInt32(m.width);
  w.String(m.distortion_model);
  w.SequenceLength(m.d.size());
  for (double v : m.d) w.Float64(v);
  Put(w, m.k);
  Put(w, m.r);
  Put(w, m.p);
  w.UInt32(0);                              // binning_x
  w.UInt32(0);                              // binning_y
  for (int i = 0; i < 4; ++i) w.UInt32(0);  // roi: x_offset, y_offset, height, width
  w.Bool(false);                            // roi.do_rectify
  return w.Take();
}

std::string Serialize(const PointCloud2& m) {
  CdrWriter w;
  Put(w, m.header);
  w.UInt32(m.height);
  w.UInt32(m.width);
  w.SequenceLength(m.fields.size());
  for (const PointField& f : m.fields) {
    w.String(f.name);
    w.UInt32(f.offset);
    w.UInt8(f.datatype);
    w.UInt32(f.count);
  }
  w.Bool(false);  // is_bigendian
  w.UInt32(m.point_step);
  w.UInt32(m.row_step);
  w.Bytes(m.data);
  w.Bool(m.is_dense);
  return w.Take();
}

std::string Serialize(const TFMessage& m) {
  CdrWriter w;
  w.SequenceLength(m.transforms.size());
  for (const TransformStamped& t : m.transforms) {
    Put(w, t.header);
    w.String(t.child_frame_id);
    Put(w, t.translation);
    Put(w, t.rotation);
  }
  return w.Take();
}

std::string Serialize(const Odometry& m) {
  CdrWriter w;
  Put(w, m.header);
  w.String(m.child_frame_id);
  Put(w, m.position);
  Put(w, m.orientation);
  Put(w, m.pose_covariance);
  Put(w, m.linear);
  Put(w, m.angular);
  Put(w, m.twist_covariance);
  return w.Take();
}

std::string Serialize(const String& m) {
  CdrWriter w;
  w.String(m.data);
  return w.Take();
}

}  // namespace tofir::io::ros2
