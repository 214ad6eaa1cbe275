// CDR serialisation as ROS 2 writes it (XCDR1, little-endian, DDS-XTypes 7.4.1 "plain CDR"):
// a 4-byte encapsulation header 00 01 00 00 (CDR_LE), then the fields in order, each primitive
// aligned to its own size (at most 8) counted from the end of that header. Strings are a uint32
// length that includes the terminating NUL, the bytes and the NUL; sequences a uint32 element
// count and the elements; fixed arrays only the elements.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace tofir::io::mcap {

class CdrWriter {
 public:
  CdrWriter();

  void UInt8(uint8_t v) { Primitive(&v, 1); }
  void Bool(bool v) { UInt8(v ? 1 : 0); }
  void Int32(int32_t v) { Primitive(&v, 4); }
  void UInt32(uint32_t v) { Primitive(&v, 4); }
  void Float64(double v) { Primitive(&v, 8); }
  void String(std::string_view s);
  // A uint8[] sequence: count, then the bytes unaligned.
  void Bytes(std::string_view bytes);
  // The count of a sequence whose elements the caller writes next.
  void SequenceLength(std::size_t n);

  // The message: header and payload.
  const std::string& Data() const { return data_; }
  std::string Take() { return std::move(data_); }

 private:
  void Align(std::size_t size);
  void Primitive(const void* bytes, std::size_t size);
  // Throws core::Error when a length does not fit CDR's uint32.
  static uint32_t Length(std::size_t n);

  std::string data_;
};

}  // namespace tofir::io::mcap
