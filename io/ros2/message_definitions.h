// The ROS 2 message definitions tofir writes (Humble's .msg files, comments left out), as the
// MCAP "ros2msg" schema encoding wants them: the type's own definition, then every type it uses,
// each after a line of 80 '=' and "MSG: pkg/Type" (the rosbag2 convention), so that readers
// without a ROS installation (Foxglove, @foxglove/rosmsg) decode the messages.
#pragma once

#include <string>

namespace tofir::io::ros2 {

// "sensor_msgs/Image" -> its concatenated definition; core::Error for a type not in the table.
std::string ConcatenatedDefinition(const std::string& type);

// "sensor_msgs/Image" -> "sensor_msgs/msg/Image", the schema name rosbag2 writes.
std::string SchemaName(const std::string& type);

}  // namespace tofir::io::ros2
