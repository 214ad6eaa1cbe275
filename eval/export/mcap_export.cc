#include "eval/export/mcap_export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "core/paths.h"
#include "eval/dataset/calibration_file.h"
#include "eval/export/export_source.h"
#include "eval/export/rig_messages.h"
#include "eval/export/sensor_messages.h"
#include "io/atomic_file.h"
#include "io/mcap/mcap_writer.h"
#include "io/ros2/message_definitions.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;
namespace ros2 = io::ros2;

// A dataset's frames are independent draws (each its own world and time): they play in frame
// order, one every 100 ms of log time; header stamps keep each frame's simulation time.
constexpr uint64_t kDatasetFramePeriod_ns = 100'000'000;

uint64_t Nanoseconds(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) {
    throw core::Error("a negative or non-finite time cannot be a ROS stamp: " +
                      std::to_string(seconds));
  }
  return static_cast<uint64_t>(std::llround(seconds * 1e9));
}

struct Outgoing {
  std::string topic, type;
  uint64_t log_time_ns;
  std::string cdr;
};

// Channels and schemas by topic and type, created on first use.
class Topics {
 public:
  explicit Topics(io::mcap::McapWriter* writer) : writer_(writer) {}

  void Write(const Outgoing& m) {
    auto it = channels_.find(m.topic);
    if (it == channels_.end()) {
      it = channels_.emplace(m.topic, writer_->AddChannel({SchemaOf(m.type), m.topic, "cdr", {}}))
               .first;
    }
    writer_->AddMessage(it->second, m.log_time_ns, m.log_time_ns, m.cdr);
    ++counts_[m.topic];
  }
  const std::map<std::string, uint64_t>& counts() const { return counts_; }

 private:
  uint16_t SchemaOf(const std::string& type) {
    auto it = schemas_.find(type);
    if (it == schemas_.end()) {
      it = schemas_
               .emplace(type, writer_->AddSchema({ros2::SchemaName(type), "ros2msg",
                                                  ros2::ConcatenatedDefinition(type)}))
               .first;
    }
    return it->second;
  }

  io::mcap::McapWriter* writer_;
  std::map<std::string, uint16_t> schemas_, channels_;
  std::map<std::string, uint64_t> counts_;
};

// Everything one frame folder says, in one frame's messages.
class FrameExporter {
 public:
  FrameExporter(const ExportFrame& frame, uint64_t log_time_ns, bool playback_clock)
      : frame_(frame), frame_log_ns_(log_time_ns), playback_clock_(playback_clock) {}

  std::vector<Outgoing> Take() {
    std::stable_sort(out_.begin(), out_.end(), [](const Outgoing& a, const Outgoing& b) {
      return a.log_time_ns < b.log_time_ns;
    });
    return std::move(out_);
  }

  void Sensors(const core::RigCalibration& calibration, bool gt_images) {
    std::map<std::string, bool> seen;
    for (const SensorFile& f : ListSensorFiles(frame_.dir, calibration, gt_images)) {
      const ros2::Header header = SensorHeader(f.sensor);
      const std::string topic = "/" + f.sensor + "/" + f.product;
      if (f.point_cloud) {
        ros2::PointCloud2 cloud = ReadPointCloud(f.path);
        cloud.header = header;
        Add(topic, "sensor_msgs/PointCloud2", ros2::Serialize(cloud), f.sensor);
      } else {
        ros2::Image image = ReadImage(f.path, f.product);
        image.header = header;
        Add(topic, "sensor_msgs/Image", ros2::Serialize(image), f.sensor);
      }
      seen[f.sensor] = true;
    }
    for (const core::SensorCalibration& s : calibration.sensors) {
      if (!seen[s.name]) continue;
      ros2::CameraInfo info = CameraInfoOf(s);
      info.header = SensorHeader(s.name);
      Add("/" + s.name + "/camera_info", "sensor_msgs/CameraInfo", ros2::Serialize(info), s.name);
    }
  }

  void StaticTransforms(ros2::TFMessage tf) {
    for (ros2::TransformStamped& t : tf.transforms) t.header.stamp = FrameStamp();
    Add("/tf_static", "tf2_msgs/TFMessage", ros2::Serialize(tf), "");
  }

  void RigPose(const core::Transform& X_WR) {
    ros2::TFMessage tf{{TransformOf(X_WR, kWorldFrame, kRigFrame)}};
    tf.transforms[0].header.stamp = FrameStamp();
    Add("/tf", "tf2_msgs/TFMessage", ros2::Serialize(tf), "");
  }

  void Odometry(ros2::Odometry odom) {
    odom.header.stamp = FrameStamp();
    Add("/odom", "nav_msgs/Odometry", ros2::Serialize(odom), "");
  }

  // A JSON file of the frame folder, verbatim, as a std_msgs/String; nothing when absent.
  void JsonFile(const std::string& name, const std::string& topic) {
    const fs::path path = fs::path(frame_.dir) / name;
    if (!fs::exists(path)) return;
    Add(topic, "std_msgs/String", ros2::Serialize(ros2::String{io::ReadFileText(path.string())}),
        "");
  }

 private:
  ros2::Time FrameStamp() const { return ros2::Time::FromNanoseconds(Nanoseconds(frame_.time_s)); }

  // Stamped with the start of the sensor's exposure when the time line has it.
  ros2::Header SensorHeader(const std::string& sensor) const {
    const auto it = frame_.exposure_start_s.find(sensor);
    const double t = it == frame_.exposure_start_s.end() ? frame_.time_s : it->second;
    return {ros2::Time::FromNanoseconds(Nanoseconds(t)), OpticalFrame(sensor)};
  }

  void Add(const std::string& topic, const std::string& type, std::string cdr,
           const std::string& sensor) {
    uint64_t log_ns = frame_log_ns_;
    if (!playback_clock_ && !sensor.empty()) {
      const ros2::Time t = SensorHeader(sensor).stamp;
      log_ns = static_cast<uint64_t>(t.sec) * 1000000000u + t.nanosec;
    }
    out_.push_back({topic, type, log_ns, std::move(cdr)});
  }

  const ExportFrame& frame_;
  uint64_t frame_log_ns_;
  bool playback_clock_;
  std::vector<Outgoing> out_;
};

}  // namespace

McapExportSummary ExportMcap(const std::string& dir, const std::string& out,
                             const McapExportOptions& options) {
  const ExportSource source = ReadExportSource(dir);
  const bool dataset = source.kind == ExportSource::Kind::kDataset;

  std::vector<core::Transform> X_WR;
  std::vector<double> times;
  for (const ExportFrame& f : source.frames) {
    X_WR.push_back(RigInWorld(f.dir));
    times.push_back(f.time_s);
  }

  io::mcap::McapWriter writer(out, "ros2", std::string("tofir ") + core::Version());
  Topics topics(&writer);
  std::string last_static;
  for (std::size_t i = 0; i < source.frames.size(); ++i) {
    const ExportFrame& frame = source.frames[i];
    const core::RigCalibration calibration =
        ReadCalibrationFile((fs::path(frame.dir) / "calibration.yaml").string(), "true");
    const uint64_t log_ns = dataset ? i * kDatasetFramePeriod_ns : Nanoseconds(frame.time_s);
    FrameExporter e(frame, log_ns, dataset);
    // /tf_static again only when the rig's cameras moved (a dataset spec may draw them).
    const ros2::TFMessage rig = RigTransforms(calibration);
    if (std::string key = ros2::Serialize(rig); key != last_static) {
      last_static = std::move(key);
      e.StaticTransforms(rig);
    }
    e.RigPose(X_WR[i]);
    if (!dataset && X_WR.size() >= 2) e.Odometry(RigOdometry(X_WR, times, i));
    e.Sensors(calibration, options.ground_truth_images);
    e.JsonFile("labels.json", "/ground_truth/labels");
    e.JsonFile("detections.json", "/detector/detections");
    for (const Outgoing& m : e.Take()) topics.Write(m);
  }

  McapExportSummary summary;
  summary.kind = dataset ? "dataset" : "run";
  summary.frames = static_cast<int64_t>(source.frames.size());
  summary.messages = topics.counts();
  summary.bytes = writer.Close();
  return summary;
}

}  // namespace tofir::eval
