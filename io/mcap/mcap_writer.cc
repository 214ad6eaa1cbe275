#include "io/mcap/mcap_writer.h"

#include <zlib.h>

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tofir::io::mcap {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "MCAP integers are little-endian");

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchemaOp = 0x03,
  kChannelOp = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Record contents, little-endian as the spec's primitive types.
class Record {
 public:
  template <typename T>
  void Put(T v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Bytes(std::string_view b) { bytes_.append(b); }
  // string and bytes fields with a uint32 length prefix.
  void Prefixed(std::string_view b) {
    Put(static_cast<uint32_t>(b.size()));
    Bytes(b);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

void Append(std::string* out, Opcode op, const Record& record) {
  out->push_back(static_cast<char>(op));
  const uint64_t length = record.bytes().size();
  out->append(reinterpret_cast<const char*>(&length), sizeof length);
  out->append(record.bytes());
}

uint32_t Crc32(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib's crc32 takes at most a uInt per call.
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

Record SchemaRecord(uint16_t id, const Schema& s) {
  Record r;
  r.Put(id);
  r.Prefixed(s.name);
  r.Prefixed(s.encoding);
  r.Prefixed(s.data);
  return r;
}

Record ChannelRecord(uint16_t id, const Channel& c) {
  Record map;
  for (const auto& [key, value] : c.metadata) {
    map.Prefixed(key);
    map.Prefixed(value);
  }
  Record r;
  r.Put(id);
  r.Put(c.schema_id);
  r.Prefixed(c.topic);
  r.Prefixed(c.message_encoding);
  r.Prefixed(map.bytes());
  return r;
}

}  // namespace

McapWriter::McapWriter(std::string_view profile, std::string_view library, uint64_t chunk_size)
    : chunk_size_(chunk_size) {
  out_.append(kMagic);
  Record header;
  header.Prefixed(profile);
  header.Prefixed(library);
  Append(&out_, kHeader, header);
}

void McapWriter::RequireOpen() const {
  if (closed_) throw core::Error("MCAP: the file is already written");
}

uint16_t McapWriter::AddSchema(const Schema& schema) {
  RequireOpen();
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw core::Error("MCAP: more than 65535 schemas");
  }
  schemas_.push_back(schema);
  const auto id = static_cast<uint16_t>(schemas_.size());
  Append(&chunk_, kSchemaOp, SchemaRecord(id, schema));
  return id;
}

uint16_t McapWriter::AddChannel(const Channel& channel) {
  RequireOpen();
  if (channels_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw core::Error("MCAP: more than 65535 channels");
  }
  if (channel.schema_id == 0 || channel.schema_id > schemas_.size()) {
    throw core::Error("MCAP: channel " + channel.topic + " names an unknown schema");
  }
  channels_.push_back({channel, 0});
  const auto id = static_cast<uint16_t>(channels_.size());
  Append(&chunk_, kChannelOp, ChannelRecord(id, channel));
  return id;
}

void McapWriter::AddMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                            std::string_view data) {
  RequireOpen();
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw core::Error("MCAP: message on an unknown channel");
  }
  ChannelState& state = channels_[channel_id - 1];
  Record r;
  r.Put(channel_id);
  r.Put(static_cast<uint32_t>(state.messages));
  r.Put(log_time_ns);
  r.Put(publish_time_ns);
  r.Bytes(data);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Append(&chunk_, kMessage, r);
  ++state.messages;
  start_time_ns_ = message_count_ == 0 ? log_time_ns : std::min(start_time_ns_, log_time_ns);
  end_time_ns_ = message_count_ == 0 ? log_time_ns : std::max(end_time_ns_, log_time_ns);
  ++message_count_;
  chunk_start_ns_ = chunk_messages_ == 0 ? log_time_ns : std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = chunk_messages_ == 0 ? log_time_ns : std::max(chunk_end_ns_, log_time_ns);
  ++chunk_messages_;
  if (chunk_.size() >= chunk_size_) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_.empty()) return;
  const uint64_t chunk_start = out_.size();
  Record chunk;
  chunk.Put(chunk_start_ns_);
  chunk.Put(chunk_end_ns_);
  chunk.Put(static_cast<uint64_t>(chunk_.size()));  // uncompressed_size
  chunk.Put(Crc32(chunk_));                         // uncompressed_crc
  chunk.Prefixed("");                               // compression: none
  chunk.Put(static_cast<uint64_t>(chunk_.size()));
  chunk.Bytes(chunk_);
  Append(&out_, kChunk, chunk);
  const uint64_t chunk_length = out_.size() - chunk_start;

  // One MessageIndex per channel of the chunk, by channel id, entries by log time.
  Record offsets;
  const uint64_t indexes_start = out_.size();
  for (auto& [channel_id, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Record list;
    for (const auto& [time, offset] : entries) {
      list.Put(time);
      list.Put(offset);
    }
    Record index;
    index.Put(channel_id);
    index.Prefixed(list.bytes());
    offsets.Put(channel_id);
    offsets.Put(static_cast<uint64_t>(out_.size()));
    Append(&out_, kMessageIndex, index);
  }

  Record chunk_index;
  chunk_index.Put(chunk_start_ns_);
  chunk_index.Put(chunk_end_ns_);
  chunk_index.Put(chunk_start);
  chunk_index.Put(chunk_length);
  chunk_index.Prefixed(offsets.bytes());
  chunk_index.Put(static_cast<uint64_t>(out_.size() - indexes_start));
  chunk_index.Prefixed("");
  chunk_index.Put(static_cast<uint64_t>(chunk_.size()));  // compressed_size
  chunk_index.Put(static_cast<uint64_t>(chunk_.size()));  // uncompressed_size
  chunk_indexes_.push_back(chunk_index.bytes());

  chunk_.clear();
  chunk_index_.clear();
  chunk_messages_ = 0;
  chunk_start_ns_ = chunk_end_ns_ = 0;
}

void McapWriter::WriteSummary() {
  FlushChunk();
  Record data_end;
  data_end.Put(Crc32(out_));
  Append(&out_, kDataEnd, data_end);

  const uint64_t summary_start = out_.size();
  std::vector<Record> offsets;
  auto group = [&](Opcode op, uint64_t begin) {
    Record r;
    r.Put(static_cast<uint8_t>(op));
    r.Put(begin);
    r.Put(static_cast<uint64_t>(out_.size() - begin));
    offsets.push_back(r);
  };
  uint64_t begin = out_.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    Append(&out_, kSchemaOp, SchemaRecord(static_cast<uint16_t>(i + 1), schemas_[i]));
  }
  group(kSchemaOp, begin);
  begin = out_.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Append(&out_, kChannelOp, ChannelRecord(static_cast<uint16_t>(i + 1), channels_[i].channel));
  }
  group(kChannelOp, begin);

  begin = out_.size();
  Record counts;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    counts.Put(static_cast<uint16_t>(i + 1));
    counts.Put(channels_[i].messages);
  }
  Record stats;
  stats.Put(message_count_);
  stats.Put(static_cast<uint16_t>(schemas_.size()));
  stats.Put(static_cast<uint32_t>(channels_.size()));
  stats.Put(uint32_t{0});  // attachments
  stats.Put(uint32_t{0});  // metadata
  stats.Put(static_cast<uint32_t>(chunk_indexes_.size()));
  stats.Put(start_time_ns_);
  stats.Put(end_time_ns_);
  stats.Prefixed(counts.bytes());
  Append(&out_, kStatistics, stats);
  group(kStatistics, begin);
  begin = out_.size();
  for (const std::string& bytes : chunk_indexes_) {
    Record r;
    r.Bytes(bytes);
    Append(&out_, kChunkIndex, r);
  }
  group(kChunkIndex, begin);

  const uint64_t summary_offset_start = out_.size();
  for (const Record& r : offsets) Append(&out_, kSummaryOffset, r);

  // The footer's CRC covers the summary and summary offset sections and the footer up to its
  // last field: opcode, length, summary_start and summary_offset_start.
  Record footer;
  footer.Put(summary_start);
  footer.Put(summary_offset_start);
  footer.Put(uint32_t{0});  // placeholder for the CRC, overwritten below
  Append(&out_, kFooter, footer);
  out_.resize(out_.size() - sizeof(uint32_t));
  const uint32_t crc = Crc32(std::string_view(out_).substr(summary_start));
  out_.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  out_.append(kMagic);
}

uint64_t McapWriter::WriteFile(const std::string& path) {
  if (!closed_) WriteSummary();
  closed_ = true;  // the summary is in out_; a second call writes the same bytes again
  AtomicWriteOptions options;
  options.create_folders = true;
  options.sync = true;
  WriteBytesAtomic(path, {out_}, options);
  return out_.size();
}

}  // namespace tofir::io::mcap
