// SHA-256 against the test vectors of FIPS 180-2 (appendix B) and files against their bytes.
#include "io/sha256.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::io {
namespace {

TEST(Sha256, Fips180TestVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // B.1: one block.
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // B.2: the 448-bit message, two blocks.
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // B.3: one million 'a'.
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileEqualsDigestOfItsBytesAndReportsSize) {
  const std::string path = (testing::TempDir("sha256") / "bytes.bin").string();
  // Every byte value, NUL included, over more than one of Sha256File's 64 KiB reads and a partial
  // last one.
  std::string bytes;
  for (int i = 0; i < 150000; ++i) bytes.push_back(static_cast<char>((i * 37) & 0xff));
  std::ofstream(path, std::ios::binary) << bytes;
  uint64_t size = 0;
  EXPECT_EQ(Sha256File(path, &size), Sha256Hex(bytes));
  EXPECT_EQ(size, bytes.size());
  EXPECT_EQ(Sha256File(path), Sha256Hex(bytes));  // size is optional
}

TEST(Sha256, MissingFileIsAnErrorNamingIt) {
  const std::string path = (testing::TempDir("sha256_missing") / "absent.bin").string();
  try {
    Sha256File(path);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().file, path);
  }
}

}  // namespace
}  // namespace tofir::io
