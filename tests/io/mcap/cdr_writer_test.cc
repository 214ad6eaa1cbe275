// CDR (XCDR1, little-endian) against bytes written out by hand from the rules of OMG DDS-XTypes
// 1.3 section 7.4.1 "plain CDR": the encapsulation header 00 01 00 00, every primitive aligned to
// its size counted from the end of that header, strings as a uint32 length with the NUL, then
// the bytes and the NUL; sequences a uint32 count. The ROS 2 messages are checked the same way
// for a std_msgs/String and the start of a sensor_msgs/Image.
#include "io/mcap/cdr_writer.h"

#include <gtest/gtest.h>

#include <string>

#include "io/ros2/messages.h"

namespace tofir::io::mcap {
namespace {

std::string Hex(const std::string& bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    if (!out.empty()) out += ' ';
    out += kDigits[c >> 4];
    out += kDigits[c & 15];
  }
  return out;
}

TEST(CdrWriter, StartsWithTheLittleEndianEncapsulationHeader) {
  EXPECT_EQ(Hex(CdrWriter().Data()), "00 01 00 00");
}

TEST(CdrWriter, AlignsEachPrimitiveToItsSizeAfterTheHeader) {
  CdrWriter w;
  w.UInt8(0xab);         // offset 0
  w.UInt32(0x01020304);  // padded to 4
  w.UInt8(1);            // offset 8
  w.Float64(1.0);        // padded to 16
  w.Bool(true);          // offset 24
  w.Int32(-2);           // padded to 28
  EXPECT_EQ(Hex(w.Data()),
            "00 01 00 00 "
            "ab 00 00 00 04 03 02 01 "
            "01 00 00 00 00 00 00 00 00 00 00 00 00 00 f0 3f "
            "01 00 00 00 fe ff ff ff");
}

TEST(CdrWriter, StringsCountTheirNulAndSequencesTheirElements) {
  CdrWriter w;
  w.String("tof");      // length 4 (with NUL) at 0, "tof" and NUL at 4
  w.String("");         // length 1 at 8, NUL at 12
  w.Bytes("xyz");       // count 3 padded to 16, bytes at 20 unaligned
  w.SequenceLength(2);  // padded to 24
  w.Float64(0.5);       // padded to 32
  EXPECT_EQ(Hex(w.Data()),
            "00 01 00 00 "
            "04 00 00 00 74 6f 66 00 "
            "01 00 00 00 00 "
            "00 00 00 "
            "03 00 00 00 78 79 7a "
            "00 "
            "02 00 00 00 "
            "00 00 00 00 "
            "00 00 00 00 00 00 e0 3f");
}

TEST(Ros2Messages, StringIsItsOneCdrString) {
  EXPECT_EQ(Hex(ros2::Serialize(ros2::String{"hi"})), "00 01 00 00 03 00 00 00 68 69 00");
}

TEST(Ros2Messages, ImageLaysOutHeaderSizeEncodingStepAndData) {
  ros2::Image image;
  image.header.stamp = ros2::Time::FromNanoseconds(2'500'000'000);
  image.header.frame_id = "a";
  image.height = 1;
  image.width = 2;
  image.encoding = "16UC1";
  image.step = 4;
  image.data = std::string("\x01\x00\x02\x00", 4);
  EXPECT_EQ(Hex(ros2::Serialize(image)),
            "00 01 00 00 "
            "02 00 00 00 00 65 cd 1d "        // stamp: 2 s, 500000000 ns
            "02 00 00 00 61 00 "              // frame_id "a"
            "00 00 "                          // pad to 16
            "01 00 00 00 02 00 00 00 "        // height, width
            "06 00 00 00 31 36 55 43 31 00 "  // "16UC1"
            "00 "                             // is_bigendian at 34
            "00 "                             // pad to 36
            "04 00 00 00 "                    // step
            "04 00 00 00 01 00 02 00");       // data
}

TEST(Ros2Messages, TimeSplitsNanosecondsAndRefusesPastInt32Seconds) {
  const ros2::Time t = ros2::Time::FromNanoseconds(1'000'000'001);
  EXPECT_EQ(t.sec, 1);
  EXPECT_EQ(t.nanosec, 1u);
  EXPECT_THROW(ros2::Time::FromNanoseconds(uint64_t{1} << 62), std::exception);
}

}  // namespace
}  // namespace tofir::io::mcap
