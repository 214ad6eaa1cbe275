#include "detector/model_storage.h"

#include <zlib.h>

#include <exception>
#include <string_view>

#include "core/error.h"
#include "core/input_file.h"
#include "detector/base64_block_check.h"

namespace tofir::detector {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw core::Error(core::Location{path, 0, 0}, message);
}

bool IsGzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

// The inflated bytes of a gzip file (every member), at most kMaxModelBytes of them.
std::string Inflate(const std::string& path, const std::string& gz) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) Fail(path, "cannot start zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  z.avail_in = static_cast<uInt>(gz.size());
  std::string out;
  char chunk[1 << 16];
  int status = Z_OK;
  while (status != Z_STREAM_END || z.avail_in > 0) {
    if (status == Z_STREAM_END) inflateReset(&z);  // a further gzip member
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof(chunk);
    status = inflate(&z, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END) {
      inflateEnd(&z);
      Fail(path, "is not valid gzip (zlib: " + std::string(z.msg ? z.msg : "truncated") + ")");
    }
    out.append(chunk, sizeof(chunk) - z.avail_out);
    if (out.size() > kMaxModelBytes) {
      inflateEnd(&z);
      Fail(path, "inflates to more than the limit of " + std::to_string(kMaxModelBytes) +
                     " bytes (64 MiB) for a model file");
    }
    if (status == Z_OK && z.avail_in == 0 && z.avail_out > 0) {
      inflateEnd(&z);
      Fail(path, "is a truncated gzip file");
    }
  }
  inflateEnd(&z);
  return out;
}

// OpenCV's reader loops forever when text follows a "---" document marker on its line and a later
// line holds "--" (found by fuzz/model_fuzz.cc; tests/data/fuzz/model/): a marker must stand
// alone on its line, as OpenCV's writer puts it.
void CheckDocumentMarkers(const std::string& path, const std::string& text) {
  int line = 1;
  for (std::size_t start = 0; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view row = std::string_view(text).substr(start, end - start);
    if (row.substr(0, 3) == "---" && row != "---" && row != "---\r") {
      throw core::Error(core::Location{path, line, 4},
                        "damaged model file: the document marker '---' must end its line");
    }
    start = end + 1;
  }
}

}  // namespace

cv::FileStorage OpenModelStorage(const std::string& path) {
  std::string bytes = core::ReadInputFile(path);
  if (IsGzip(bytes)) bytes = Inflate(path, bytes);
  if (bytes.size() > kMaxModelBytes) {
    Fail(path, "holds more than the limit of " + std::to_string(kMaxModelBytes) +
                   " bytes (64 MiB) for a model file");
  }
  // OpenCV 4.6's parser can loop forever on some damaged files: only the writer's form passes.
  CheckDocumentMarkers(path, bytes);
  CheckBase64Blocks(path, bytes);
  cv::FileStorage fs;
  try {
    fs.open(bytes, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    Fail(path, "not a readable model file (OpenCV FileStorage: " + std::string(e.err) + ")");
  } catch (const std::exception& e) {
    // OpenCV's parser also lets std::length_error out of some damaged files (found by
    // fuzz/model_fuzz.cc; tests/data/fuzz/model/).
    Fail(path, "not a readable model file (" + std::string(e.what()) + ")");
  }
  if (!fs.isOpened()) Fail(path, "cannot open model file");
  // Keys are looked up in the top-level map; OpenCV throws for another top level.
  if (!fs.root().isMap()) Fail(path, "not a tofir model file (no map at the top)");
  return fs;
}

}  // namespace tofir::detector
