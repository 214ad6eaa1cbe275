// An MCAP file (https://mcap.dev/spec, major version 0): magic, Header, the
// data section (uncompressed Chunks of about `chunk_size` bytes holding the Schema and Channel
// records before the first Message that uses them and the Messages, each Chunk followed by one
// MessageIndex per channel), DataEnd with the CRC-32 of the data section, a summary section
// (every Schema and Channel again, one Statistics record and a ChunkIndex per Chunk), a summary
// offset section (one SummaryOffset per group of the summary), the Footer with the CRC-32 of the
// summary, and the closing magic. CRC-32 is zlib's (ISO-HDLC, the spec's); each Chunk carries
// the CRC of its records. Readers that seek (`mcap info`, Foxglove) find the counts, time range
// and the messages of a time window through the summary; stream readers never need it.
//
// The file streams to a temporary name beside `path` (io/atomic_file.h) chunk by chunk, so memory
// holds one chunk and the summary, not the file; Close() syncs it and renames it into place.
// A writer destroyed before Close() removes its temporary file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <utility>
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
  // `profile` names the well-known profile ("ros2"), `library` what wrote the file. The parent
  // folders of `path` are created; core::Error naming the path when the file cannot be opened.
  McapWriter(const std::string& path, std::string_view profile, std::string_view library,
             uint64_t chunk_size = uint64_t{4} << 20);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1 (schema id 0 means "no schema" in the spec).
  uint16_t AddSchema(const Schema& schema);
  uint16_t AddChannel(const Channel& channel);
  // Times in nanoseconds; the per-channel sequence number counts from 0.
  void AddMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                  std::string_view data);

  // Ends the file (summary, footer, magic), syncs it and renames it onto the path; core::Error
  // naming the path when it cannot be written. Returns the file's size.
  uint64_t Close();

 private:
  struct ChannelState {
    Channel channel;
    uint64_t messages = 0;
  };

  void RequireOpen() const;  // core::Error once the file is written
  // Appends to the file, counting its size and the running CRC.
  void Write(std::string_view bytes);
  void FlushChunk();  // the open chunk, its message indexes and its chunk index entry
  void WriteSummary();

  std::string path_, temp_path_;
  std::FILE* file_ = nullptr;
  uint64_t size_ = 0;                   // bytes written so far
  uint32_t data_crc_ = 0;               // CRC-32 of everything written (read once, for DataEnd)
  std::vector<Schema> schemas_;         // id - 1
  std::vector<ChannelState> channels_;  // id - 1
  uint64_t message_count_ = 0;
  uint64_t start_time_ns_ = 0, end_time_ns_ = 0;
  bool closed_ = false;

  uint64_t chunk_size_;
  std::string chunk_;  // the records of the open chunk
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // log time, offset
  uint64_t chunk_messages_ = 0, chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<std::string> chunk_indexes_;  // ChunkIndex record contents, one per chunk
};

}  // namespace tofir::io::mcap
