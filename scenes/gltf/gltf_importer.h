// The glTF importer's state (internal to scenes/gltf/): one Importer reads one file. Its checks
// of the file, the GLB container and the raw JSON, which make the tinygltf load and everything
// after it safe, are in gltf_import_checks.cc; the load and the conversion into an ImportedProp
// in gltf_import.cc.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/gltf/gltf_io.h"
#include "scenes/gltf/gltf_schema.h"

// Textures mean nothing to tofir's sensors, so images are never decoded (no stb) and external
// images never read. tinygltf itself is compiled in gltf_import.cc only.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace tofir::scenes::gltf {

// True when `p` equals `root` or lies below it (both absolute and lexically normal).
bool IsInside(const std::filesystem::path& p, const std::filesystem::path& root);

// A URI percent-decoded exactly as tinygltf decodes it before opening the file.
std::string UrlDecode(const std::string& uri);

// The little-endian uint32 at byte `at`.
uint32_t ReadU32(const std::vector<uint8_t>& bytes, std::size_t at);

class Importer {
 public:
  Importer(const std::string& path, MaterialLibrary* materials, const GltfImportOptions& options)
      : path_(path), materials_(materials), options_(options) {}

  ImportedProp Run();

 private:
  using Path = std::filesystem::path;

  [[noreturn]] void Fail(const std::string& message) const { gltf::Fail(path_, message); }

  // The file and the container (gltf_import_checks.cc).
  void CheckFileAndRoot();
  void ReadBytes();
  void SplitGlb();
  // Checks a buffer or image URI; returns the path it names ("" for data: URIs).
  Path CheckUri(const std::string& uri, const std::string& what, bool must_exist) const;

  // The raw JSON, before tinygltf sees it (gltf_import_checks.cc).
  void PreValidate(const Json& doc) const;
  void CheckNestingDepth(const Json& doc) const;
  // Byte lengths of the buffers, each checked against its source and the limits.
  std::vector<uint64_t> CheckBuffers(const Json& doc) const;
  void CheckBufferSource(const Json& buffer, uint64_t bytes, std::size_t index,
                         const std::string& what) const;
  void CheckBufferViews(const Json& doc, const std::vector<uint64_t>& buffer_bytes) const;
  void CheckImages(const Json& doc) const;
  void CheckAccessors(const Json& doc) const;
  // JSON fields: an array (empty when absent), an unsigned integer, a string (false if absent).
  const Json& ArrayField(const Json& doc, const char* key) const;
  uint64_t UintField(const Json& o, const char* key, bool required, uint64_t fallback,
                     const std::string& what) const;
  bool StringField(const Json& o, const char* key, const std::string& what, std::string* out) const;

  // Loading and converting (gltf_import.cc).
  void Load();
  void Convert(ImportedProp* prop);

  struct AccessorView {
    const uint8_t* data = nullptr;
    std::size_t count = 0;
    std::size_t stride = 0;
    int component_type = 0;
  };
  AccessorView View(int accessor, const std::string& what, int expected_type) const;
  Eigen::Affine3d LocalTransform(int node) const;
  void AddPrimitive(int node, int primitive_index, const Eigen::Affine3d& X, ImportedProp* prop);
  void CheckTriangleMode(const tinygltf::Primitive& p, const std::string& what) const;
  AccessorView PositionView(const tinygltf::Primitive& p, const std::string& what) const;
  // Corners of the primitive (the index count, or the vertex count when it has no indices);
  // the triangles are counted against the limit. *indices: the index accessor, if any.
  std::size_t CountCorners(const tinygltf::Primitive& p, std::size_t vertex_count,
                           const std::string& what, AccessorView* indices);
  void ReadVertices(const AccessorView& positions, const Eigen::Affine3d& X,
                    const std::string& what, TriangleMesh* mesh) const;
  void ReadTriangles(const tinygltf::Primitive& p, const AccessorView& indices,
                     std::size_t corner_count, bool mirrored, const std::string& what,
                     TriangleMesh* mesh) const;

  int MaterialFor(int gltf_material);
  int DefaultMaterial();
  // Fills *m from the tofir extras; returns whether there were any.
  bool ReadTofirExtras(const tinygltf::Value& extras, const std::string& what, Material* m) const;
  int TofirMaterialId(const Material& m, const std::string& what);
  int PlainMaterialId(const tinygltf::Material& gm, Material m);
  int FindOrAdd(const Material& m);

  std::string path_;
  MaterialLibrary* materials_;
  GltfImportOptions options_;

  Path root_;      // canonical asset root
  Path file_dir_;  // canonical folder of the file
  std::vector<uint8_t> bytes_;
  bool is_glb_ = false;
  std::size_t json_begin_ = 0, json_size_ = 0;
  uint64_t bin_size_ = 0;  // GLB BIN chunk payload, 0 when none

  tinygltf::Model model_;
  std::vector<int> material_ids_;
  uint64_t triangles_ = 0;
};

}  // namespace tofir::scenes::gltf
