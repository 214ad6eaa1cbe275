#include "io/ply_read.h"

#include <map>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tofir::io {
namespace {

// PLY's scalar type names (both spellings) -> normalised name and size.
const std::map<std::string, std::pair<std::string, uint32_t>>& ScalarTypes() {
  static const std::map<std::string, std::pair<std::string, uint32_t>> types = {
      {"char", {"int8", 1}},       {"int8", {"int8", 1}},       {"uchar", {"uint8", 1}},
      {"uint8", {"uint8", 1}},     {"short", {"int16", 2}},     {"int16", {"int16", 2}},
      {"ushort", {"uint16", 2}},   {"uint16", {"uint16", 2}},   {"int", {"int32", 4}},
      {"int32", {"int32", 4}},     {"uint", {"uint32", 4}},     {"uint32", {"uint32", 4}},
      {"float", {"float32", 4}},   {"float32", {"float32", 4}}, {"double", {"float64", 8}},
      {"float64", {"float64", 8}},
  };
  return types;
}

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw core::Error(path + ": " + why);
}

// Parses the header lines after "ply"; returns the vertices without rows.
PlyVertices ParseHeader(const std::string& path, std::istringstream& header) {
  PlyVertices v;
  std::string line, element;
  bool format_ok = false;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") Fail(path, "PLY format " + format + " is not read");
      format_ok = true;
    } else if (key == "element") {
      uint64_t count = 0;
      words >> element >> count;
      if (element == "vertex") v.count = count;
      if (element != "vertex" && count > 0) Fail(path, "PLY element " + element + " is not read");
    } else if (key == "property" && element == "vertex") {
      std::string type, name;
      words >> type >> name;
      const auto it = ScalarTypes().find(type);
      if (it == ScalarTypes().end()) Fail(path, "PLY vertex property " + type + " is not read");
      v.properties.push_back({name, it->second.first, v.stride, it->second.second});
      v.stride += it->second.second;
    }
  }
  if (!format_ok) Fail(path, "PLY header has no format line");
  return v;
}

}  // namespace

PlyVertices ReadPlyVertices(const std::string& path) {
  const std::string bytes = ReadFileText(path);
  constexpr std::string_view kEnd = "end_header\n";
  const std::size_t end = bytes.find(kEnd);
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) Fail(path, "not a PLY file");
  std::istringstream header(bytes.substr(4, end - 4));
  PlyVertices v = ParseHeader(path, header);
  const std::size_t data_start = end + kEnd.size();
  const uint64_t available = bytes.size() - data_start;
  if (v.stride > 0 && v.count > available / v.stride) {
    Fail(path, "PLY data holds " + std::to_string(available) + " bytes, fewer than " +
                   std::to_string(v.count) + " vertices of " + std::to_string(v.stride) + " bytes");
  }
  v.rows = bytes.substr(data_start, v.count * v.stride);
  return v;
}

}  // namespace tofir::io
