// Reading PLY vertices: the header's scalar properties with their offsets, the rows as they are,
// and one error naming the file for what is not read (ASCII, list properties, faces, short data).
#include "io/ply_read.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <utility>

#include "tests/test_util.h"

namespace tofir::io {
namespace {

std::string WritePly(const std::string& name, const std::string& contents) {
  const std::string path = (testing::TempDir("ply_read") / name).string();
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

TEST(PlyRead, PropertiesOffsetsAndRowsOfABinaryLittleEndianFile) {
  // Two vertices of (float x, uchar flag): (1.0, 7) and (2.0, 0), 5 bytes each.
  std::string rows;
  for (const auto& [x, flag] : {std::pair<float, char>{1.0f, 7}, {2.0f, 0}}) {
    rows.append(reinterpret_cast<const char*>(&x), 4);
    rows += flag;
  }
  const std::string path = WritePly(
      "two.ply",
      "ply\nformat binary_little_endian 1.0\ncomment x\nelement vertex 2\nproperty float x\n"
      "property uchar flag\nend_header\n" +
          rows);
  const PlyVertices v = ReadPlyVertices(path);
  ASSERT_EQ(v.properties.size(), 2u);
  EXPECT_EQ(v.properties[0].name, "x");
  EXPECT_EQ(v.properties[0].type, "float32");
  EXPECT_EQ(v.properties[1].type, "uint8");
  EXPECT_EQ(v.properties[1].offset, 4u);
  EXPECT_EQ(v.stride, 5u);
  EXPECT_EQ(v.count, 2u);
  EXPECT_EQ(v.rows, rows);
  float first;
  std::memcpy(&first, v.rows.data(), 4);
  EXPECT_EQ(first, 1.0f);
}

void ExpectRefused(const std::string& name, const std::string& contents, const std::string& why) {
  const std::string path = WritePly(name, contents);
  try {
    ReadPlyVertices(path);
    ADD_FAILURE() << name << " was read";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

TEST(PlyRead, RefusesWhatItDoesNotReadNamingTheFile) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n";
  ExpectRefused("ascii.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "ascii");
  ExpectRefused("list.ply", head + "property list uchar int idx\nend_header\n", "list");
  ExpectRefused("faces.ply",
                head + "property float x\nelement face 1\nproperty float y\nend_header\n" +
                    std::string(8, '\0'),
                "face");
  ExpectRefused("short.ply", head + "property double x\nend_header\n" + std::string(7, '\0'),
                "7 bytes");
  ExpectRefused("not.ply", "PNG\n", "not a PLY");
}

}  // namespace
}  // namespace tofir::io
