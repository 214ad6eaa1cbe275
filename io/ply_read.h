// Reading the vertices of a binary little-endian PLY file (the point clouds tofir writes, which a
// user may have replaced): the header's vertex element with its scalar properties, and the
// vertex rows as they are in the file. List properties and other formats are refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tofir::io {

struct PlyProperty {
  std::string name;
  std::string
      type;  // PLY scalar type, normalised: int8 uint8 int16 uint16 int32 uint32 float32 float64
  uint32_t offset = 0;  // bytes from the start of a row
  uint32_t size = 0;    // bytes
};

struct PlyVertices {
  std::vector<PlyProperty> properties;
  uint64_t count = 0;
  uint32_t stride = 0;  // bytes per row
  std::string rows;     // count * stride bytes
};

// core::Error naming the file: not a PLY, not binary_little_endian, a list property in the vertex
// element, an element with data after it, or fewer bytes than the header announces.
PlyVertices ReadPlyVertices(const std::string& path);

}  // namespace tofir::io
