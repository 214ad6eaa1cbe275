// An MCAP file (https://mcap.dev/spec, major version 0) written in one piece: magic, Header, the
// data section (each Schema and Channel record before the first Message that uses it, then the
// Messages, unchunked and uncompressed), DataEnd with the CRC-32 of the data section, a summary
// section (every Schema and Channel again and one Statistics record), a summary offset section
// (one SummaryOffset per group of the summary), the Footer with the CRC-32 of the summary, and
// the closing magic. CRC-32 is zlib's (ISO-HDLC, the spec's). Readers that seek (`mcap info`,
// Foxglove) find the counts and time range in the summary; stream readers never need it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tofir::io::mcap {

struct Schema {
  std::string name;      // e.g. "sensor_msgs/msg/Image"
  std::string encoding;  // e.g. "ros2msg"
  std::string data;      // the definition text
};

struct Channel {
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

class McapWriter {
 public:
  // `profile` names the well-known profile ("ros2"), `library` what wrote the file.
  McapWriter(std::string_view profile, std::string_view library);

  // Ids start at 1 (schema id 0 means "no schema" in the spec).
  uint16_t AddSchema(const Schema& schema);
  uint16_t AddChannel(const Channel& channel);
  // Times in nanoseconds; the per-channel sequence number counts from 0.
  void AddMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                  std::string_view data);

  // Closes the file (summary, footer, magic) and writes it atomically, synced, parent folders
  // created; core::Error naming the path when it cannot be written. Returns the file's size.
  uint64_t WriteFile(const std::string& path);

 private:
  struct ChannelState {
    Channel channel;
    uint64_t messages = 0;
  };

  void RequireOpen() const;  // core::Error once the file is written
  void WriteSummary();

  std::string out_;
  std::vector<Schema> schemas_;         // id - 1
  std::vector<ChannelState> channels_;  // id - 1
  uint64_t message_count_ = 0;
  uint64_t start_time_ns_ = 0, end_time_ns_ = 0;
  bool closed_ = false;
};

}  // namespace tofir::io::mcap
