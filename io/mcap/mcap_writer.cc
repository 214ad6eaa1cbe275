#include "io/mcap/mcap_writer.h"

#include <zlib.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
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

// CRC-32 of `bytes`, continuing `crc` (the CRC of the bytes before them; 0 to start).
uint32_t Crc32(std::string_view bytes, uint32_t crc_before = 0) {
  uLong crc = crc_before;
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

McapWriter::McapWriter(const std::string& path, std::string_view profile, std::string_view library,
                       uint64_t chunk_size)
    : path_(path), temp_path_(TempPathFor(path)), chunk_size_(chunk_size) {
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (!file_) {
    throw core::Error(core::Location{path, 0, 0},
                      std::string("cannot write file: ") + std::strerror(errno));
  }
  std::string start(kMagic);
  Record header;
  header.Prefixed(profile);
  header.Prefixed(library);
  Append(&start, kHeader, header);
  Write(start);
}

McapWriter::~McapWriter() {
  if (!file_) return;
  std::fclose(file_);
  std::remove(temp_path_.c_str());
}

void McapWriter::Write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw core::Error(core::Location{path_, 0, 0},
                      std::string("cannot write file: ") + std::strerror(errno));
  }
  size_ += bytes.size();
  data_crc_ = Crc32(bytes, data_crc_);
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
  const uint64_t chunk_start = size_;
  std::string out;
  Record chunk;
  chunk.Put(chunk_start_ns_);
  chunk.Put(chunk_end_ns_);
  chunk.Put(static_cast<uint64_t>(chunk_.size()));  // uncompressed_size
  chunk.Put(Crc32(chunk_));                         // uncompressed_crc
  chunk.Prefixed("");                               // compression: none
  chunk.Put(static_cast<uint64_t>(chunk_.size()));
  chunk.Bytes(chunk_);
  Append(&out, kChunk, chunk);
  const uint64_t chunk_length = (chunk_start + out.size()) - chunk_start;

  // One MessageIndex per channel of the chunk, by channel id, entries by log time.
  Record offsets;
  const uint64_t indexes_start = (chunk_start + out.size());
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
    offsets.Put(static_cast<uint64_t>((chunk_start + out.size())));
    Append(&out, kMessageIndex, index);
  }

  Record chunk_index;
  chunk_index.Put(chunk_start_ns_);
  chunk_index.Put(chunk_end_ns_);
  chunk_index.Put(chunk_start);
  chunk_index.Put(chunk_length);
  chunk_index.Prefixed(offsets.bytes());
  chunk_index.Put(static_cast<uint64_t>((chunk_start + out.size()) - indexes_start));
  chunk_index.Prefixed("");
  chunk_index.Put(static_cast<uint64_t>(chunk_.size()));  // compressed_size
  chunk_index.Put(static_cast<uint64_t>(chunk_.size()));  // uncompressed_size
  chunk_indexes_.push_back(chunk_index.bytes());
  Write(out);

  chunk_.clear();
  chunk_index_.clear();
  chunk_messages_ = 0;
  chunk_start_ns_ = chunk_end_ns_ = 0;
}

void McapWriter::WriteSummary() {
  FlushChunk();
  std::string data_end_record;
  Record data_end;
  data_end.Put(data_crc_);
  Append(&data_end_record, kDataEnd, data_end);
  Write(data_end_record);

  // The summary and the footer, built here: file offset = summary_start + position.
  const uint64_t summary_start = size_;
  std::string summary;
  std::vector<Record> offsets;
  auto group = [&](Opcode op, uint64_t begin) {
    Record r;
    r.Put(static_cast<uint8_t>(op));
    r.Put(summary_start + begin);
    r.Put(static_cast<uint64_t>(summary.size() - begin));
    offsets.push_back(r);
  };
  uint64_t begin = summary.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    Append(&summary, kSchemaOp, SchemaRecord(static_cast<uint16_t>(i + 1), schemas_[i]));
  }
  group(kSchemaOp, begin);
  begin = summary.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Append(&summary, kChannelOp, ChannelRecord(static_cast<uint16_t>(i + 1), channels_[i].channel));
  }
  group(kChannelOp, begin);

  begin = summary.size();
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
  Append(&summary, kStatistics, stats);
  group(kStatistics, begin);
  begin = summary.size();
  for (const std::string& bytes : chunk_indexes_) {
    Record r;
    r.Bytes(bytes);
    Append(&summary, kChunkIndex, r);
  }
  group(kChunkIndex, begin);

  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const Record& r : offsets) Append(&summary, kSummaryOffset, r);

  // The footer's CRC covers the summary and summary offset sections and the footer up to its
  // last field: opcode, length, summary_start and summary_offset_start.
  Record footer;
  footer.Put(summary_start);
  footer.Put(summary_offset_start);
  // The footer's CRC covers every byte before it (the spec's summary_crc): the record is
  // appended with a zero there, which is then replaced by the CRC of what precedes it.
  footer.Put(uint32_t{0});
  Append(&summary, kFooter, footer);
  summary.resize(summary.size() - sizeof(uint32_t));
  const uint32_t crc = Crc32(summary);
  summary.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  summary.append(kMagic);
  Write(summary);
}

uint64_t McapWriter::Close() {
  RequireOpen();
  WriteSummary();
  closed_ = true;
  const bool flushed = std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const int error = errno;
  std::fclose(file_);
  file_ = nullptr;
  if (!flushed) {
    std::remove(temp_path_.c_str());
    throw core::Error(core::Location{path_, 0, 0},
                      std::string("cannot write file: ") + std::strerror(error));
  }
  CommitFile(temp_path_, path_);
  return size_;
}

}  // namespace tofir::io::mcap
