#include "io/ros2/message_definitions.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace tofir::io::ros2 {
namespace {

struct Definition {
  std::string text;               // one field or constant a line, '\n' terminated
  std::vector<std::string> uses;  // the complex types of its fields, in field order
};

// Field types are fully qualified (pkg/Type) so that no reader has to resolve package-relative
// names.
const std::map<std::string, Definition>& Table() {
  static const std::map<std::string, Definition> table = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"sensor_msgs/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
        "uint8 is_bigendian\nuint32 step\nuint8[] data\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/RegionOfInterest",
       {"uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n", {}}},
      {"sensor_msgs/CameraInfo",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
        "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
        "uint32 binning_y\nsensor_msgs/RegionOfInterest roi\n",
        {"std_msgs/Header", "sensor_msgs/RegionOfInterest"}}},
      {"sensor_msgs/PointField",
       {"uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\nuint8 INT32 = 5\n"
        "uint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
        "string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
        {}}},
      {"sensor_msgs/PointCloud2",
       {"std_msgs/Header header\nuint32 height\nuint32 width\n"
        "sensor_msgs/PointField[] fields\nbool is_bigendian\nuint32 point_step\n"
        "uint32 row_step\nuint8[] data\nbool is_dense\n",
        {"std_msgs/Header", "sensor_msgs/PointField"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"tf2_msgs/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseWithCovariance",
       {"geometry_msgs/Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
        {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance",
       {"geometry_msgs/Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"nav_msgs/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\n"
        "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance",
         "geometry_msgs/TwistWithCovariance"}}},
  };
  return table;
}

const Definition& Find(const std::string& type) {
  const auto it = Table().find(type);
  if (it == Table().end()) throw core::Error("no ROS 2 message definition for " + type);
  return it->second;
}

// The types `type` uses, depth first in field order, each once.
void CollectUses(const std::string& type, std::set<std::string>* seen,
                 std::vector<std::string>* order) {
  for (const std::string& used : Find(type).uses) {
    if (!seen->insert(used).second) continue;
    order->push_back(used);
    CollectUses(used, seen, order);
  }
}

}  // namespace

std::string ConcatenatedDefinition(const std::string& type) {
  std::ostringstream out;
  out << Find(type).text;
  std::set<std::string> seen{type};
  std::vector<std::string> order;
  CollectUses(type, &seen, &order);
  for (const std::string& used : order) {
    out << std::string(80, '=') << "\nMSG: " << used << "\n" << Find(used).text;
  }
  return out.str();
}

std::string SchemaName(const std::string& type) {
  const std::size_t slash = type.find('/');
  if (slash == std::string::npos) throw core::Error("not a pkg/Type name: " + type);
  return type.substr(0, slash) + "/msg" + type.substr(slash);
}

}  // namespace tofir::io::ros2
