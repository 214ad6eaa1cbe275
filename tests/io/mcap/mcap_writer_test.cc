// The MCAP file layout (https://mcap.dev/spec) walked record by record by hand: magic, Header,
// the Chunks with their records and MessageIndexes, DataEnd, the summary (Schema, Channel,
// Statistics, ChunkIndex), the SummaryOffsets and the Footer pointing at them, magic. The CRCs
// and the decoding by independent readers are checked by tests/tools/check_mcap.js (ctest
// mcap_export_*).
#include "io/mcap/mcap_writer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "tests/test_util.h"

namespace tofir::io::mcap {
namespace {

template <typename T>
T At(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

struct RecordAt {
  uint8_t opcode;
  std::size_t offset;  // of the opcode
  std::string content;
};

// The records of [begin, end), each opcode, uint64 length, content.
std::vector<RecordAt> Records(const std::string& bytes, std::size_t begin, std::size_t end) {
  std::vector<RecordAt> records;
  for (std::size_t at = begin; at < end;) {
    const auto length = At<uint64_t>(bytes, at + 1);
    records.push_back({static_cast<uint8_t>(bytes[at]), at, bytes.substr(at + 9, length)});
    at += 9 + length;
  }
  return records;
}

std::vector<uint8_t> Opcodes(const std::vector<RecordAt>& records) {
  std::vector<uint8_t> ops;
  for (const RecordAt& r : records) ops.push_back(r.opcode);
  return ops;
}

std::string WriteSmallFile(uint64_t chunk_size) {
  const std::string path = (testing::TempDir("mcap_writer") / "small.mcap").string();
  McapWriter w(path, "ros2", "test", chunk_size);
  const uint16_t schema = w.AddSchema({"std_msgs/msg/String", "ros2msg", "string data\n"});
  const uint16_t channel = w.AddChannel({schema, "/a", "cdr", {{"k", "v"}}});
  w.AddMessage(channel, 5, 6, "xy");
  w.AddMessage(channel, 3, 3, "z");
  const uint64_t size = w.Close();
  const std::string bytes = ReadFileText(path);
  EXPECT_EQ(size, bytes.size());
  return bytes;
}

TEST(McapWriter, FileIsMagicRecordsMagicWithSummaryFoundFromTheFooter) {
  const std::string f = WriteSmallFile(uint64_t{1} << 20);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);

  const std::vector<RecordAt> records = Records(f, 8, f.size() - 8);
  EXPECT_EQ(Opcodes(records), (std::vector<uint8_t>{0x01, 0x06, 0x07, 0x0F, 0x03, 0x04, 0x0B, 0x08,
                                                    0x0E, 0x0E, 0x0E, 0x0E, 0x02}));
  // Header: profile and library strings.
  EXPECT_EQ(records[0].content, std::string("\x04\0\0\0ros2\x04\0\0\0test", 16));

  // Footer: summary_start at the first Schema of the summary, summary_offset_start at the first
  // SummaryOffset, and a CRC.
  const std::string& footer = records.back().content;
  ASSERT_EQ(footer.size(), 20u);
  EXPECT_EQ(At<uint64_t>(footer, 0), records[4].offset);
  EXPECT_EQ(At<uint64_t>(footer, 8), records[8].offset);
  EXPECT_NE(At<uint32_t>(footer, 16), 0u);

  // SummaryOffset of the Statistics group: opcode 0x0B, where it starts, its length.
  const std::string& stats_offset = records[10].content;
  EXPECT_EQ(static_cast<uint8_t>(stats_offset[0]), 0x0B);
  EXPECT_EQ(At<uint64_t>(stats_offset, 1), records[6].offset);
  EXPECT_EQ(At<uint64_t>(stats_offset, 9), records[7].offset - records[6].offset);
}

TEST(McapWriter, ChunkHoldsSchemaChannelAndMessagesItsIndexPointsAt) {
  const std::string f = WriteSmallFile(uint64_t{1} << 20);
  const std::vector<RecordAt> records = Records(f, 8, f.size() - 8);
  const std::string& chunk = records[1].content;
  EXPECT_EQ(At<uint64_t>(chunk, 0), 3u);  // message_start_time: the earliest log time
  EXPECT_EQ(At<uint64_t>(chunk, 8), 5u);  // message_end_time
  const auto size = At<uint64_t>(chunk, 16);
  EXPECT_EQ(At<uint32_t>(chunk, 28), 0u);  // compression "": none
  EXPECT_EQ(At<uint64_t>(chunk, 32), size);
  const std::string inner = chunk.substr(40);
  ASSERT_EQ(inner.size(), size);
  const std::vector<RecordAt> in = Records(inner, 0, inner.size());
  EXPECT_EQ(Opcodes(in), (std::vector<uint8_t>{0x03, 0x04, 0x05, 0x05}));
  // Message: channel id, sequence, log time, publish time, data.
  EXPECT_EQ(At<uint16_t>(in[3].content, 0), 1);
  EXPECT_EQ(At<uint32_t>(in[3].content, 2), 1u);
  EXPECT_EQ(At<uint64_t>(in[3].content, 6), 3u);
  EXPECT_EQ(in[3].content.substr(22), "z");

  // MessageIndex of channel 1: (log time, offset in the chunk's records), sorted by time.
  const std::string& index = records[2].content;
  EXPECT_EQ(At<uint16_t>(index, 0), 1);
  ASSERT_EQ(At<uint32_t>(index, 2), 32u);
  EXPECT_EQ(At<uint64_t>(index, 6), 3u);
  EXPECT_EQ(At<uint64_t>(index, 14), in[3].offset);
  EXPECT_EQ(At<uint64_t>(index, 22), 5u);
  EXPECT_EQ(At<uint64_t>(index, 30), in[2].offset);

  // Statistics: 2 messages, 1 schema, 1 channel, no attachments or metadata, 1 chunk, 3..5,
  // channel 1 -> 2.
  const std::string& stats = records[6].content;
  EXPECT_EQ(At<uint64_t>(stats, 0), 2u);
  EXPECT_EQ(At<uint16_t>(stats, 8), 1);
  EXPECT_EQ(At<uint32_t>(stats, 10), 1u);
  EXPECT_EQ(At<uint32_t>(stats, 22), 1u);
  EXPECT_EQ(At<uint64_t>(stats, 26), 3u);
  EXPECT_EQ(At<uint64_t>(stats, 34), 5u);
  EXPECT_EQ(At<uint32_t>(stats, 42), 10u);
  EXPECT_EQ(At<uint16_t>(stats, 46), 1);
  EXPECT_EQ(At<uint64_t>(stats, 48), 2u);

  // ChunkIndex: the chunk's place and length, its message index's place.
  const std::string& chunk_index = records[7].content;
  EXPECT_EQ(At<uint64_t>(chunk_index, 16), records[1].offset);
  EXPECT_EQ(At<uint64_t>(chunk_index, 24), records[2].offset - records[1].offset);
  EXPECT_EQ(At<uint32_t>(chunk_index, 32), 10u);
  EXPECT_EQ(At<uint64_t>(chunk_index, 38), records[2].offset);
  EXPECT_EQ(At<uint64_t>(chunk_index, 46), records[3].offset - records[2].offset);
}

TEST(McapWriter, ChunksCloseAtTheirSize) {
  // A 1-byte chunk size closes a chunk after every message (the first holds schema and channel).
  const std::string f = WriteSmallFile(1);
  const std::vector<RecordAt> records = Records(f, 8, f.size() - 8);
  int chunks = 0, chunk_indexes = 0;
  for (const RecordAt& r : records) {
    chunks += r.opcode == 0x06;
    chunk_indexes += r.opcode == 0x08;
  }
  EXPECT_EQ(chunks, 2);
  EXPECT_EQ(chunk_indexes, 2);
}

TEST(McapWriter, MessageOnAnUnknownChannelIsAnError) {
  const std::filesystem::path dir = testing::TempDir("mcap_writer_errors");
  McapWriter w((dir / "x.mcap").string(), "ros2", "test");
  EXPECT_THROW(w.AddMessage(1, 0, 0, "x"), std::exception);
  EXPECT_THROW(w.AddChannel({7, "/a", "cdr", {}}), std::exception);
}

TEST(McapWriter, UnclosedWriterLeavesNoFileAndClosedOneOnlyItsFile) {
  const std::filesystem::path dir = testing::TempDir("mcap_writer_atomic");
  { McapWriter w((dir / "gone.mcap").string(), "ros2", "test"); }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  McapWriter w((dir / "kept.mcap").string(), "ros2", "test");
  w.Close();
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  EXPECT_TRUE(std::filesystem::exists(dir / "kept.mcap"));
  EXPECT_THROW(w.Close(), std::exception);
}

}  // namespace
}  // namespace tofir::io::mcap
