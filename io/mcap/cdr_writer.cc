#include "io/mcap/cdr_writer.h"

#include <cstring>
#include <limits>

#include "core/error.h"

namespace tofir::io::mcap {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "CDR_LE is written in host order");

// Alignment counts from the end of the encapsulation header.
constexpr std::size_t kHeaderSize = 4;

}  // namespace

CdrWriter::CdrWriter() : data_("\x00\x01\x00\x00", kHeaderSize) {}

void CdrWriter::Align(std::size_t size) {
  const std::size_t offset = data_.size() - kHeaderSize;
  data_.append((size - offset % size) % size, '\0');
}

void CdrWriter::Primitive(const void* bytes, std::size_t size) {
  Align(size);
  data_.append(static_cast<const char*>(bytes), size);
}

uint32_t CdrWriter::Length(std::size_t n) {
  if (n > std::numeric_limits<uint32_t>::max()) {
    throw core::Error("CDR: a string or sequence of " + std::to_string(n) +
                      " elements does not fit a uint32 length");
  }
  return static_cast<uint32_t>(n);
}

void CdrWriter::String(std::string_view s) {
  UInt32(Length(s.size() + 1));
  data_.append(s);
  data_.push_back('\0');
}

void CdrWriter::Bytes(std::string_view bytes) {
  UInt32(Length(bytes.size()));
  data_.append(bytes);
}

void CdrWriter::SequenceLength(std::size_t n) { UInt32(Length(n)); }

}  // namespace tofir::io::mcap
