#include "scenes/gltf/gltf_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/paths.h"

// tinygltf is compiled here and nowhere else. Textures mean nothing to tofir's sensors, so
// images are never decoded (no stb) and external images never read.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace tofir::scenes {

namespace {

namespace fs = std::filesystem;
using core::Vec3;
using core::Vec3f;
using Json = nlohmann::ordered_json;

// glTF constants (glTF 2.0 spec, 5.1 and 3.7.2).
constexpr int kModeTriangles = 4;
constexpr int kTargetArrayBuffer = 34962;
constexpr int kTargetElementArrayBuffer = 34963;
constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

// Deepest JSON nesting accepted on import: tinygltf turns extras into Values recursively.
constexpr int kMaxJsonDepth = 64;

[[noreturn]] void Fail(const std::string& file, const std::string& message) {
  throw core::Error(core::Location{file, 0, 0}, message);
}

// Long strings (data: URIs, tinygltf messages) cut for a one-line error.
std::string Clip(const std::string& s, std::size_t n = 120) {
  std::string out = s.size() <= n ? s : s.substr(0, n) + "...";
  std::replace(out.begin(), out.end(), '\n', ' ');
  std::replace(out.begin(), out.end(), '\r', ' ');
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A number as printed by iostreams ("0", "1e-09", "310.15").
std::string Num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// tofir axes (x forward, y left, z up) to glTF axes (+Z front, +Y up, +X the asset's left):
// x_gltf = y, y_gltf = z, z_gltf = x. A proper rotation (a cyclic permutation of the axes).
core::Mat3 R_GltfTofir() {
  core::Mat3 R;
  R << 0, 1, 0,  //
      0, 0, 1,   //
      1, 0, 0;
  return R;
}

// ---- Material extras: names of enum values --------------------------------------------------

struct TemperatureSourceEntry {
  TemperatureSource source;
  const char* name;
};
constexpr TemperatureSourceEntry kTemperatureSources[] = {
    {TemperatureSource::kFixed, "fixed"},       {TemperatureSource::kAir, "air"},
    {TemperatureSource::kRock, "rock"},         {TemperatureSource::kSkin, "skin"},
    {TemperatureSource::kClothing, "clothing"},
};

const char* TemperatureSourceName(TemperatureSource source) {
  for (const auto& e : kTemperatureSources) {
    if (e.source == source) return e.name;
  }
  return "air";
}

bool ParseTemperatureSource(const std::string& name, TemperatureSource* out) {
  for (const auto& e : kTemperatureSources) {
    if (name == e.name) {
      *out = e.source;
      return true;
    }
  }
  return false;
}

const char* ActorKindName(ActorKind kind) {
  switch (kind) {
    case ActorKind::kPerson:
      return "person";
    case ActorKind::kVehicle:
      return "vehicle";
    case ActorKind::kProp:
      return "prop";
  }
  return "prop";
}

// Numeric extras keys with their allowed closed ranges and the Material member they fill.
struct NumericKey {
  const char* key;
  double lo, hi;
  double Material::*member;
};
constexpr NumericKey kNumericKeys[] = {
    {"reflectance_nir", 0, 1, &Material::reflectance_nir},
    {"emissivity", 0, 1, &Material::emissivity},
    {"specularity_lwir", 0, 1, &Material::specularity_lwir},
    {"temperature_K", 1e-9, 10000, &Material::temperature_K},
    {"offset_K", -1000, 1000, &Material::offset_K},
    {"variation_K", 0, 1000, &Material::variation_K},
    {"insulation", 0, 1, &Material::insulation},
};

// ---- Export -------------------------------------------------------------------------------

// Linear-RGB tint per semantic class, so that an exported world reads at a glance in a viewer;
// its brightness is then set from the NIR reflectance.
Vec3 ClassTint(SemanticClass c) {
  switch (c) {
    case SemanticClass::kRock:
      return {0.55, 0.50, 0.45};
    case SemanticClass::kFloor:
      return {0.50, 0.45, 0.40};
    case SemanticClass::kSupport:
      return {0.60, 0.50, 0.40};
    case SemanticClass::kInfrastructure:
      return {0.70, 0.70, 0.75};
    case SemanticClass::kLamp:
      return {1.00, 1.00, 0.90};
    case SemanticClass::kVehicle:
      return {1.00, 0.75, 0.10};
    case SemanticClass::kMachine:
      return {0.90, 0.55, 0.10};
    case SemanticClass::kPerson:
      return {0.90, 0.65, 0.55};
    case SemanticClass::kAccessory:
      return {0.90, 0.30, 0.10};
    case SemanticClass::kFurniture:
      return {0.60, 0.45, 0.30};
    case SemanticClass::kElectronics:
      return {0.25, 0.25, 0.30};
    case SemanticClass::kWindow:
      return {0.60, 0.80, 0.90};
    case SemanticClass::kDoor:
      return {0.60, 0.40, 0.25};
    case SemanticClass::kPlant:
      return {0.20, 0.60, 0.20};
    default:
      return {0.80, 0.80, 0.80};
  }
}

double Luminance(const Vec3& rgb) { return 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z(); }

Json MaterialJson(const Material& m, const std::string& path) {
  for (const NumericKey& k : kNumericKeys) {
    if (!std::isfinite(m.*k.member)) {
      Fail(path, "material '" + m.name + "': " + k.key + " is not finite");
    }
  }
  // Viewer colour: the class tint scaled so that its luminance equals the NIR reflectance.
  const Vec3 tint = ClassTint(m.semantic_class);
  const Vec3 rgb =
      (tint * (std::clamp(m.reflectance_nir, 0.0, 1.0) / Luminance(tint))).cwiseMin(1.0);
  // Low-emissivity surfaces are the polished metals (mirror-like in LWIR).
  const double metallic = m.emissivity < 0.3 ? 1.0 : 0.0;
  const double roughness = std::clamp(1.0 - 0.8 * m.specularity_lwir, 0.05, 1.0);

  Json extras = Json::object();
  for (const NumericKey& k : kNumericKeys) extras[k.key] = m.*k.member;
  extras["temperature_source"] = TemperatureSourceName(m.temperature_source);
  extras["semantic_class"] = SemanticClassName(m.semantic_class);

  Json j = {{"name", m.name},
            {"pbrMetallicRoughness",
             {{"baseColorFactor", {rgb.x(), rgb.y(), rgb.z(), 1.0}},
              {"metallicFactor", metallic},
              {"roughnessFactor", roughness}}},
            {"doubleSided", true}};
  if (m.semantic_class == SemanticClass::kLamp) j["emissiveFactor"] = {1.0, 1.0, 0.9};
  j["extras"] = std::move(extras);
  return j;
}

// Translation + unit quaternion (x, y, z, w) of a rigid transform.
void SetTrs(const core::Transform& X, const std::string& what, const std::string& path,
            Json* node) {
  if (!X.matrix().allFinite()) Fail(path, what + ": pose is not finite");
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  const Vec3 t = X.translation();
  (*node)["translation"] = {t.x(), t.y(), t.z()};
  (*node)["rotation"] = {q.x(), q.y(), q.z(), q.w()};
}

// Collects bufferViews, accessors and meshes over one binary buffer.
class GlbBuilder {
 public:
  GlbBuilder(const std::string& path, uint64_t max_bytes) : path_(path), max_bytes_(max_bytes) {}

  // Reserves the binary buffer for meshes of this many triangles in all (an upper bound: every
  // corner its own vertex), so that it is not copied again and again as it grows.
  void Reserve(uint64_t triangles) {
    const uint64_t bound = triangles * (3 * 2 * sizeof(Vec3f) + 3 * sizeof(uint32_t));
    bin_.reserve(static_cast<std::size_t>(std::min(bound, max_bytes_)));
  }

  // A mesh with flat normals (one vertex per (vertex, face normal) pair), or -1 when empty.
  int AddMesh(const std::string& name, const TriangleMesh& mesh, int material);

  Json TakeBufferViews() { return std::move(buffer_views_); }
  Json TakeAccessors() { return std::move(accessors_); }
  Json TakeMeshes() { return std::move(meshes_); }
  const std::vector<uint8_t>& bin() const { return bin_; }

 private:
  int AddBufferView(const void* data, std::size_t bytes, int target);
  int AddAccessor(int buffer_view, int component_type, std::size_t count, const char* type);

  std::string path_;
  uint64_t max_bytes_;
  std::vector<uint8_t> bin_;
  Json buffer_views_ = Json::array();
  Json accessors_ = Json::array();
  Json meshes_ = Json::array();
};

int GlbBuilder::AddBufferView(const void* data, std::size_t bytes, int target) {
  // Views start on 4-byte boundaries (every component here is 2 or 4 bytes).
  const std::size_t offset = bin_.size();
  if (offset + bytes > max_bytes_) {
    Fail(path_,
         "the .glb would be larger than the limit of " + std::to_string(max_bytes_) + " bytes");
  }
  const uint8_t* begin = static_cast<const uint8_t*>(data);
  bin_.insert(bin_.end(), begin, begin + bytes);
  bin_.resize((bin_.size() + 3) & ~std::size_t{3}, 0);
  buffer_views_.push_back(
      {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
  return static_cast<int>(buffer_views_.size()) - 1;
}

int GlbBuilder::AddAccessor(int buffer_view, int component_type, std::size_t count,
                            const char* type) {
  accessors_.push_back({{"bufferView", buffer_view},
                        {"componentType", component_type},
                        {"count", count},
                        {"type", type}});
  return static_cast<int>(accessors_.size()) - 1;
}

int GlbBuilder::AddMesh(const std::string& name, const TriangleMesh& mesh, int material) {
  if (mesh.triangles.empty()) return -1;
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t i = 0; i < nv; ++i) {
    if (!mesh.vertices[i].allFinite()) {
      Fail(path_, "'" + name + "': vertex " + std::to_string(i) + " is not finite");
    }
  }

  // Split vertices by face normal: head[v] starts a chain (through next) of the output vertices
  // made from input vertex v, each with its own normal.
  // Reserved for the worst case (every corner its own vertex); pages never written cost nothing.
  const std::size_t corners = 3 * mesh.triangles.size();
  std::vector<float> positions, normals;
  positions.reserve(3 * corners);
  normals.reserve(3 * corners);
  std::vector<uint32_t> indices;
  indices.reserve(corners);
  std::vector<int64_t> head(nv, -1);
  std::vector<int64_t> next;
  next.reserve(corners);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (uint32_t v : tri) {
      if (v >= nv) {
        Fail(path_, "'" + name + "': triangle " + std::to_string(t) + " uses vertex " +
                        std::to_string(v) + " of " + std::to_string(nv));
      }
    }
    const Vec3 a = mesh.vertices[tri[0]].cast<double>();
    const Vec3 b = mesh.vertices[tri[1]].cast<double>();
    const Vec3 c = mesh.vertices[tri[2]].cast<double>();
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    // Degenerate triangles still need a unit normal (the validator checks every one).
    n = (len > 0 && std::isfinite(len)) ? Vec3(n / len) : Vec3(0, 0, 1);
    const Vec3f nf = n.cast<float>().normalized();
    for (uint32_t v : tri) {
      int64_t out = head[v];
      while (out >= 0 && !(normals[3 * out] == nf.x() && normals[3 * out + 1] == nf.y() &&
                           normals[3 * out + 2] == nf.z())) {
        out = next[out];
      }
      if (out < 0) {
        out = static_cast<int64_t>(next.size());
        next.push_back(head[v]);
        head[v] = out;
        const Vec3f& p = mesh.vertices[v];
        positions.insert(positions.end(), {p.x(), p.y(), p.z()});
        normals.insert(normals.end(), {nf.x(), nf.y(), nf.z()});
      }
      indices.push_back(static_cast<uint32_t>(out));
    }
  }
  const std::size_t out_vertices = next.size();

  // POSITION needs min and max (glTF 2.0, 3.7.2.1).
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (std::size_t i = 0; i < out_vertices; ++i) {
    const Vec3f p(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int position = AddAccessor(
      AddBufferView(positions.data(), positions.size() * sizeof(float), kTargetArrayBuffer), kFloat,
      out_vertices, "VEC3");
  accessors_[position]["min"] = {lo.x(), lo.y(), lo.z()};
  accessors_[position]["max"] = {hi.x(), hi.y(), hi.z()};
  const int normal =
      AddAccessor(AddBufferView(normals.data(), normals.size() * sizeof(float), kTargetArrayBuffer),
                  kFloat, out_vertices, "VEC3");

  // 16-bit indices when they fit (65535 stays free: it is the restart value of strips).
  int index_accessor;
  if (out_vertices < 65535) {
    std::vector<uint16_t> small(indices.begin(), indices.end());
    index_accessor = AddAccessor(
        AddBufferView(small.data(), small.size() * sizeof(uint16_t), kTargetElementArrayBuffer),
        kUnsignedShort, small.size(), "SCALAR");
  } else {
    index_accessor = AddAccessor(
        AddBufferView(indices.data(), indices.size() * sizeof(uint32_t), kTargetElementArrayBuffer),
        kUnsignedInt, indices.size(), "SCALAR");
  }

  meshes_.push_back({{"name", name},
                     {"primitives",
                      {{{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                        {"indices", index_accessor},
                        {"material", material},
                        {"mode", kModeTriangles}}}}});
  return static_cast<int>(meshes_.size()) - 1;
}

// Writes bytes to `path` through a temporary file in the same folder and a rename.
void WriteAtomically(const std::string& path,
                     const std::vector<std::pair<const void*, std::size_t>>& pieces) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) Fail(path, "cannot create folder " + folder.string() + ": " + ec.message());

  static std::atomic<uint64_t> counter{0};
  const std::string temp =
      path + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter.fetch_add(1));
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) Fail(path, std::string("cannot write: ") + std::strerror(errno));
  bool ok = true;
  for (const auto& [data, bytes] : pieces) {
    if (bytes > 0 && std::fwrite(data, 1, bytes, f) != bytes) ok = false;
  }
  ok = ok && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int saved_errno = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(temp.c_str());
    Fail(path, std::string("cannot write: ") + std::strerror(saved_errno));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(temp.c_str());
    Fail(path, std::string("cannot rename the temporary file into place: ") +
                   std::strerror(rename_errno));
  }
}

void AppendU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// ---- Import -------------------------------------------------------------------------------

// True when `p` equals `root` or lies below it (both absolute and lexically normal).
bool IsInside(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // the empty last element of "dir/"
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

// What tinygltf's file callbacks may touch: regular files inside the asset root, reached from
// the file's own folder (not tinygltf's fallback to the current directory), of bounded size.
struct FsContext {
  std::string base_dir;  // canonical folder of the file, no trailing '/'
  fs::path root;         // canonical asset root
  uint64_t max_bytes = 0;
};

bool AllowedPath(const std::string& p, const FsContext& ctx, uint64_t* size) {
  if (p.compare(0, ctx.base_dir.size() + 1, ctx.base_dir + "/") != 0) return false;
  std::error_code ec;
  const fs::path canon = fs::canonical(p, ec);
  if (ec || !IsInside(canon, ctx.root) || !fs::is_regular_file(canon, ec)) return false;
  *size = fs::file_size(canon, ec);
  return !ec;
}

bool FsFileExists(const std::string& abs_filename, void* user) {
  uint64_t size;
  return AllowedPath(abs_filename, *static_cast<FsContext*>(user), &size);
}

std::string FsExpandFilePath(const std::string& path, void*) { return path; }

bool FsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& filepath,
                     void* user) {
  const FsContext& ctx = *static_cast<FsContext*>(user);
  uint64_t size = 0;
  if (!AllowedPath(filepath, ctx, &size)) {
    if (err) *err += "access outside the asset folder refused: " + filepath + "\n";
    return false;
  }
  if (size > ctx.max_bytes) {
    if (err) *err += "file larger than the buffer limit: " + filepath + "\n";
    return false;
  }
  std::ifstream in(filepath, std::ios::binary);
  out->resize(size);
  if (size > 0) in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
  if (!in) {
    if (err) *err += "cannot read " + filepath + "\n";
    return false;
  }
  return true;
}

bool FsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  if (err) *err += "writing is not allowed while importing\n";
  return false;
}

// Images are kept as references only; nothing is decoded.
bool IgnoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                 const unsigned char*, int, void*) {
  return true;
}

uint32_t ReadU32(const std::vector<uint8_t>& bytes, std::size_t at) {
  return static_cast<uint32_t>(bytes[at]) | (static_cast<uint32_t>(bytes[at + 1]) << 8) |
         (static_cast<uint32_t>(bytes[at + 2]) << 16) |
         (static_cast<uint32_t>(bytes[at + 3]) << 24);
}

// Bytes that base64 text of this length decodes to (padding '=' excluded).
uint64_t Base64DecodedSize(const std::string& payload) {
  std::size_t n = payload.size();
  while (n > 0 && payload[n - 1] == '=') --n;
  return (uint64_t{n} * 3) / 4;
}

// A scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" (RFC 3986, 3.1).
bool HasScheme(const std::string& uri, std::string* scheme) {
  const std::size_t colon = uri.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const char c = uri[i];
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') {
      return false;
    }
  }
  *scheme = uri.substr(0, colon);
  return true;
}

class Importer {
 public:
  Importer(const std::string& path, MaterialLibrary* materials, const GltfImportOptions& options)
      : path_(path), materials_(materials), options_(options) {}

  ImportedProp Run();

 private:
  [[noreturn]] void Fail(const std::string& message) const { scenes::Fail(path_, message); }

  void CheckFileAndRoot();
  void ReadBytes();
  void SplitGlb();
  void PreValidate(const Json& doc);
  // Checks a buffer or image URI; returns the path it names ("" for data: URIs).
  fs::path CheckUri(const std::string& uri, const std::string& what, bool must_exist);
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
  int MaterialFor(int gltf_material);
  int FindOrAdd(const Material& m);

  std::string path_;
  MaterialLibrary* materials_;
  GltfImportOptions options_;

  fs::path root_;      // canonical asset root
  fs::path file_dir_;  // canonical folder of the file
  std::vector<uint8_t> bytes_;
  bool is_glb_ = false;
  std::size_t json_begin_ = 0, json_size_ = 0;
  uint64_t bin_size_ = 0;  // GLB BIN chunk payload, 0 when none

  tinygltf::Model model_;
  std::vector<int> material_ids_;
  uint64_t triangles_ = 0;
};

void Importer::CheckFileAndRoot() {
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);
  if (ec || !fs::exists(st)) Fail("file not found");
  if (!fs::is_regular_file(st)) Fail("not a regular file");
  const fs::path file = fs::canonical(path_, ec);
  if (ec) Fail("cannot resolve the path: " + ec.message());
  file_dir_ = file.parent_path();
  if (options_.asset_root.empty()) {
    root_ = file_dir_;
  } else {
    root_ = fs::canonical(options_.asset_root, ec);
    if (ec || !fs::is_directory(root_)) {
      Fail("asset folder '" + options_.asset_root + "' does not exist");
    }
    if (!IsInside(file, root_)) Fail("file lies outside the asset folder " + root_.string());
  }
}

void Importer::ReadBytes() {
  std::error_code ec;
  const uint64_t size = fs::file_size(path_, ec);
  if (ec) Fail("cannot read: " + ec.message());
  const uint64_t limit =
      std::min<uint64_t>(options_.limits.max_file_bytes, std::numeric_limits<uint32_t>::max());
  if (size > limit) {
    Fail("file is " + std::to_string(size) + " bytes, more than the limit of " +
         std::to_string(limit));
  }
  bytes_.resize(size);
  std::ifstream in(path_, std::ios::binary);
  if (size > 0) in.read(reinterpret_cast<char*>(bytes_.data()), static_cast<std::streamsize>(size));
  if (!in) Fail("cannot read the file");
}

// GLB layout (glTF 2.0, 4.4): 12-byte header (magic, version, length), then chunks of
// (length, type, payload padded to 4 bytes): JSON first, then an optional BIN.
void Importer::SplitGlb() {
  const uint64_t size = bytes_.size();
  if (size < 20) {
    Fail("truncated GLB: " + std::to_string(size) +
         " bytes, less than the 20 of the header and the JSON chunk header");
  }
  const uint32_t version = ReadU32(bytes_, 4);
  const uint32_t length = ReadU32(bytes_, 8);
  if (version != 2) Fail("GLB version " + std::to_string(version) + " is not supported (only 2)");
  if (length > size) {
    Fail("truncated GLB: the header says " + std::to_string(length) + " bytes, the file has " +
         std::to_string(size));
  }
  if (length < size) {
    Fail("GLB header says " + std::to_string(length) + " bytes but the file has " +
         std::to_string(size));
  }
  const uint64_t json_size = ReadU32(bytes_, 12);
  if (ReadU32(bytes_, 16) != kGlbChunkJson) Fail("the first GLB chunk is not JSON");
  if (json_size == 0 || json_size % 4 != 0) {
    Fail("GLB JSON chunk length " + std::to_string(json_size) + " is not a positive multiple of 4");
  }
  if (20 + json_size > length) {
    Fail("truncated GLB: the JSON chunk of " + std::to_string(json_size) +
         " bytes runs past the end of the file");
  }
  json_begin_ = 20;
  json_size_ = json_size;
  const uint64_t bin_at = 20 + json_size;
  if (bin_at == length) return;
  if (bin_at + 8 > length) Fail("truncated GLB: incomplete chunk header after the JSON chunk");
  const uint64_t bin_size = ReadU32(bytes_, bin_at);
  if (ReadU32(bytes_, bin_at + 4) != kGlbChunkBin) {
    Fail("the second GLB chunk is not BIN (tofir reads no other chunk types)");
  }
  if (bin_size == 0 || bin_size % 4 != 0) {
    Fail("GLB BIN chunk length " + std::to_string(bin_size) + " is not a positive multiple of 4");
  }
  if (bin_at + 8 + bin_size > length) {
    Fail("truncated GLB: the BIN chunk of " + std::to_string(bin_size) +
         " bytes runs past the end of the file");
  }
  bin_size_ = bin_size;
}

fs::path Importer::CheckUri(const std::string& uri, const std::string& what, bool must_exist) {
  if (uri.empty()) Fail(what + ": empty uri");
  if (uri.compare(0, 5, "data:") == 0) {
    if (!tinygltf::IsDataURI(uri)) {
      Fail(what + ": unsupported data: URI '" + Clip(uri, 60) + "' (base64 only)");
    }
    return {};
  }
  std::string scheme;
  if (HasScheme(uri, &scheme)) {
    Fail(what + ": uri '" + Clip(uri) + "' uses the scheme '" + scheme +
         ":'; only relative paths inside the asset folder and data: URIs are allowed");
  }
  // Decoded exactly as tinygltf decodes it before opening the file.
  const std::string decoded = tinygltf::dlib::urldecode(uri);
  if (decoded.find('\0') != std::string::npos) Fail(what + ": uri '" + Clip(uri) + "' holds NUL");
  if (decoded.find('\\') != std::string::npos) {
    Fail(what + ": uri '" + Clip(uri) + "' holds a backslash (URIs use '/')");
  }
  if (decoded[0] == '/') {
    Fail(what + ": uri '" + Clip(uri) + "' is an absolute path; it must be relative to the file");
  }
  const fs::path p = (file_dir_ / decoded).lexically_normal();
  if (!IsInside(p, root_)) {
    Fail(what + ": uri '" + Clip(uri) + "' resolves to " + p.string() +
         ", outside the asset folder " + root_.string());
  }
  std::error_code ec;
  if (fs::exists(p, ec)) {
    const fs::path canon = fs::canonical(p, ec);
    if (ec || !IsInside(canon, root_)) {
      Fail(what + ": uri '" + Clip(uri) + "' leads through a symlink to " + canon.string() +
           ", outside the asset folder " + root_.string());
    }
    if (!fs::is_regular_file(canon, ec)) Fail(what + ": " + p.string() + " is not a regular file");
  } else if (must_exist) {
    Fail(what + ": file not found: " + p.string());
  }
  return p;
}

// Checks on the raw JSON that make the tinygltf load and everything after it safe: URIs, sizes
// and limits, buffer view ranges, nesting depth, required extensions.
void Importer::PreValidate(const Json& doc) {
  if (!doc.is_object()) Fail("the glTF JSON is not an object");

  // Nesting depth, without recursion.
  std::vector<std::pair<const Json*, int>> stack{{&doc, 1}};
  while (!stack.empty()) {
    const auto [j, depth] = stack.back();
    stack.pop_back();
    if (depth > kMaxJsonDepth) Fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth));
    if (j->is_structured()) {
      for (const Json& child : *j) stack.push_back({&child, depth + 1});
    }
  }

  auto array = [&](const char* key) -> const Json& {
    static const Json kEmpty = Json::array();
    const auto it = doc.find(key);
    if (it == doc.end()) return kEmpty;
    if (!it->is_array()) Fail(std::string("'") + key + "' is not an array");
    return *it;
  };
  auto uint_field = [&](const Json& o, const char* key, bool required, uint64_t fallback,
                        const std::string& what) -> uint64_t {
    const auto it = o.find(key);
    if (it == o.end()) {
      if (required) Fail(what + ": '" + key + "' is missing");
      return fallback;
    }
    if (!it->is_number_unsigned()) {
      Fail(what + ": '" + key + "' must be a non-negative integer, got " + Clip(it->dump(), 40));
    }
    return it->get<uint64_t>();
  };
  auto string_field = [&](const Json& o, const char* key, const std::string& what,
                          std::string* out) {
    const auto it = o.find(key);
    if (it == o.end()) return false;
    if (!it->is_string()) Fail(what + ": '" + key + "' is not a string");
    *out = it->get<std::string>();
    return true;
  };

  const Json& required = array("extensionsRequired");
  if (!required.empty()) {
    Fail("requires extension " + Clip(required.front().dump(), 60) +
         ", which tofir does not support");
  }

  const GltfLimits& limits = options_.limits;
  const Json& buffers = array("buffers");
  std::vector<uint64_t> buffer_bytes;
  uint64_t total = 0;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const std::string what = "buffer " + std::to_string(i);
    const Json& b = buffers[i];
    if (!b.is_object()) Fail(what + " is not an object");
    const uint64_t n = uint_field(b, "byteLength", true, 0, what);
    if (n == 0) Fail(what + ": byteLength must be at least 1");
    if (n > limits.max_buffer_bytes) {
      Fail(what + ": byteLength " + std::to_string(n) + " exceeds the limit of " +
           std::to_string(limits.max_buffer_bytes) + " bytes");
    }
    total += n;
    if (total > limits.max_total_buffer_bytes) {
      Fail("buffers hold more than the limit of " + std::to_string(limits.max_total_buffer_bytes) +
           " bytes");
    }
    std::string uri;
    if (!string_field(b, "uri", what, &uri)) {
      if (!is_glb_ || i != 0) Fail(what + " has no uri (only a GLB's first buffer may omit it)");
      if (n > bin_size_) {
        Fail(what + ": byteLength " + std::to_string(n) + " is larger than the GLB BIN chunk (" +
             std::to_string(bin_size_) + " bytes)");
      }
    } else {
      const fs::path file = CheckUri(uri, what, /*must_exist=*/true);
      if (file.empty()) {
        const uint64_t decoded = Base64DecodedSize(uri.substr(uri.find(',') + 1));
        if (decoded != n) {
          Fail(what + ": data: URI holds " + std::to_string(decoded) + " bytes, byteLength says " +
               std::to_string(n));
        }
      } else {
        std::error_code ec;
        const uint64_t size = fs::file_size(file, ec);
        if (ec || size != n) {
          Fail(what + ": " + file.string() + " has " + std::to_string(size) +
               " bytes, byteLength says " + std::to_string(n));
        }
      }
    }
    buffer_bytes.push_back(n);
  }

  const Json& views = array("bufferViews");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string what = "bufferView " + std::to_string(i);
    const Json& v = views[i];
    if (!v.is_object()) Fail(what + " is not an object");
    const uint64_t buffer = uint_field(v, "buffer", true, 0, what);
    if (buffer >= buffer_bytes.size()) {
      Fail(what + ": buffer " + std::to_string(buffer) + " does not exist");
    }
    const uint64_t offset = uint_field(v, "byteOffset", false, 0, what);
    const uint64_t length = uint_field(v, "byteLength", true, 0, what);
    const uint64_t size = buffer_bytes[buffer];
    if (length == 0 || offset > size || length > size - offset) {
      Fail(what + ": bytes [" + std::to_string(offset) + ", " + std::to_string(offset + length) +
           ") lie outside buffer " + std::to_string(buffer) + " (" + std::to_string(size) +
           " bytes)");
    }
    uint_field(v, "byteStride", false, 0, what);
  }

  const Json& images = array("images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string what = "image " + std::to_string(i);
    if (!images[i].is_object()) Fail(what + " is not an object");
    std::string uri;
    if (string_field(images[i], "uri", what, &uri)) CheckUri(uri, what, /*must_exist=*/false);
  }

  const Json& accessors = array("accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const std::string what = "accessor " + std::to_string(i);
    if (!accessors[i].is_object()) Fail(what + " is not an object");
    const uint64_t count = uint_field(accessors[i], "count", true, 0, what);
    if (count == 0) Fail(what + ": count must be at least 1");
    if (count > limits.max_accessor_count) {
      Fail(what + ": count " + std::to_string(count) + " exceeds the limit of " +
           std::to_string(limits.max_accessor_count));
    }
    uint_field(accessors[i], "byteOffset", false, 0, what);
  }
}

void Importer::Load() {
  const char* json_text = reinterpret_cast<const char*>(bytes_.data()) + json_begin_;
  Json doc;
  try {
    doc = Json::parse(json_text, json_text + json_size_);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    Fail("invalid JSON: " + Clip(what, 200));
  }
  PreValidate(doc);

  FsContext ctx{file_dir_.string(), root_, options_.limits.max_buffer_bytes};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&IgnoreImage, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&FsFileExists, &FsExpandFilePath, &FsReadWholeFile,
                                              &FsWriteWholeFile, &ctx});
  std::string err, warn;
  bool ok = false;
  try {
    if (is_glb_) {
      ok =
          loader.LoadBinaryFromMemory(&model_, &err, &warn, bytes_.data(),
                                      static_cast<unsigned int>(bytes_.size()), file_dir_.string());
    } else {
      ok = loader.LoadASCIIFromString(&model_, &err, &warn, json_text,
                                      static_cast<unsigned int>(json_size_), file_dir_.string());
    }
  } catch (const std::exception& e) {
    err = e.what();
    ok = false;
  }
  if (!ok) Fail("glTF error: " + Clip(err.empty() ? std::string("unknown") : err, 200));
}

Importer::AccessorView Importer::View(int index, const std::string& what, int expected_type) const {
  if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
    Fail(what + ": accessor " + std::to_string(index) + " does not exist");
  }
  const tinygltf::Accessor& a = model_.accessors[index];
  const std::string where = what + " (accessor " + std::to_string(index) + ")";
  if (a.sparse.isSparse) Fail(where + ": sparse accessors are not supported");
  if (a.type != expected_type) {
    Fail(where + ": type must be " + (expected_type == TINYGLTF_TYPE_VEC3 ? "VEC3" : "SCALAR"));
  }
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size()) {
    Fail(where + ": has no valid bufferView");
  }
  const tinygltf::BufferView& bv = model_.bufferViews[a.bufferView];
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model_.buffers.size()) {
    Fail(where + ": bufferView " + std::to_string(a.bufferView) + " has no valid buffer");
  }
  const std::vector<unsigned char>& data = model_.buffers[bv.buffer].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) {
    Fail(where + ": bufferView " + std::to_string(a.bufferView) + " lies outside its buffer");
  }
  int component_bytes = 0;
  switch (a.componentType) {
    case kByte:
    case kUnsignedByte:
      component_bytes = 1;
      break;
    case kShort:
    case kUnsignedShort:
      component_bytes = 2;
      break;
    case kUnsignedInt:
    case kFloat:
      component_bytes = 4;
      break;
    default:
      Fail(where + ": unknown componentType " + std::to_string(a.componentType));
  }
  const std::size_t element =
      static_cast<std::size_t>(component_bytes) * (expected_type == TINYGLTF_TYPE_VEC3 ? 3 : 1);
  const std::size_t stride = bv.byteStride == 0 ? element : bv.byteStride;
  if (stride < element || stride > 252) {
    Fail(where + ": byteStride " + std::to_string(bv.byteStride) + " is not in [" +
         std::to_string(element) + ", 252]");
  }
  if (a.count == 0 || a.count > options_.limits.max_accessor_count) {
    Fail(where + ": count " + std::to_string(a.count) + " is not in [1, " +
         std::to_string(options_.limits.max_accessor_count) + "]");
  }
  // Counts are bounded above, so the end offset cannot overflow.
  const uint64_t end = uint64_t{a.byteOffset} + uint64_t{a.count - 1} * stride + element;
  if (a.byteOffset > bv.byteLength || end > bv.byteLength) {
    Fail(where + ": needs " + std::to_string(end) + " bytes of bufferView " +
         std::to_string(a.bufferView) + ", which has " + std::to_string(bv.byteLength));
  }
  AccessorView view;
  view.data = data.data() + bv.byteOffset + a.byteOffset;
  view.count = a.count;
  view.stride = stride;
  view.component_type = a.componentType;
  return view;
}

Eigen::Affine3d Importer::LocalTransform(int index) const {
  const tinygltf::Node& n = model_.nodes[index];
  const std::string what = "node " + std::to_string(index) + " '" + n.name + "'";
  Eigen::Affine3d X = Eigen::Affine3d::Identity();
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) Fail(what + ": matrix must have 16 numbers");
    // glTF matrices are column-major, as Eigen's default.
    const Eigen::Map<const Eigen::Matrix4d> M(n.matrix.data());
    if (!M.allFinite()) Fail(what + ": matrix is not finite");
    if (M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1) {
      Fail(what + ": matrix is not affine (last row must be 0 0 0 1)");
    }
    X.matrix() = M;
    return X;
  }
  if (!n.translation.empty()) {
    if (n.translation.size() != 3) Fail(what + ": translation must have 3 numbers");
    X.translate(Vec3(n.translation[0], n.translation[1], n.translation[2]));
  }
  if (!n.rotation.empty()) {
    if (n.rotation.size() != 4) Fail(what + ": rotation must have 4 numbers");
    Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const double norm = q.norm();
    if (!std::isfinite(norm) || std::abs(norm - 1) > 1e-3) {
      Fail(what + ": rotation is not a unit quaternion");
    }
    X.rotate(q.normalized());
  }
  if (!n.scale.empty()) {
    if (n.scale.size() != 3) Fail(what + ": scale must have 3 numbers");
    X.scale(Vec3(n.scale[0], n.scale[1], n.scale[2]));
  }
  if (!X.matrix().allFinite()) Fail(what + ": transform is not finite");
  return X;
}

void Importer::AddPrimitive(int node, int primitive_index, const Eigen::Affine3d& X,
                            ImportedProp* prop) {
  const tinygltf::Node& n = model_.nodes[node];
  const tinygltf::Mesh& mesh = model_.meshes[n.mesh];
  const tinygltf::Primitive& p = mesh.primitives[primitive_index];
  const std::string what = "mesh " + std::to_string(n.mesh) + " '" + mesh.name + "' primitive " +
                           std::to_string(primitive_index);
  if (p.mode != kModeTriangles) {
    static const char* kModes[] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                   "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
    const std::string name = (p.mode >= 0 && p.mode < 7) ? kModes[p.mode] : "unknown";
    Fail(what + ": mode " + std::to_string(p.mode) + " (" + name +
         ") is not supported; only TRIANGLES (4)");
  }
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) Fail(what + ": has no POSITION attribute");
  const AccessorView pv = View(position->second, what + " POSITION", TINYGLTF_TYPE_VEC3);
  if (pv.component_type != kFloat || model_.accessors[position->second].normalized) {
    Fail(what + ": POSITION must hold floats");
  }
  const std::size_t nv = pv.count;

  // Triangle count, checked against the limit before anything is allocated.
  AccessorView iv;
  std::size_t corner_count = nv;
  if (p.indices >= 0) {
    iv = View(p.indices, what + " indices", TINYGLTF_TYPE_SCALAR);
    if (iv.component_type != kUnsignedByte && iv.component_type != kUnsignedShort &&
        iv.component_type != kUnsignedInt) {
      Fail(what + ": indices must be unsigned bytes, shorts or ints");
    }
    corner_count = iv.count;
  }
  if (corner_count % 3 != 0) {
    Fail(what + ": " + std::to_string(corner_count) +
         " corners are not a whole number of triangles");
  }
  triangles_ += corner_count / 3;
  if (triangles_ > options_.limits.max_triangles) {
    Fail("more than the limit of " + std::to_string(options_.limits.max_triangles) + " triangles");
  }

  ImportedPart part;
  part.name = !n.name.empty()      ? n.name
              : !mesh.name.empty() ? mesh.name
                                   : "node" + std::to_string(node);
  if (mesh.primitives.size() > 1) part.name += "." + std::to_string(primitive_index);
  part.material = MaterialFor(p.material);

  // Vertices into the prop frame.
  part.mesh.vertices.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    float v[3];
    std::memcpy(v, pv.data + i * pv.stride, sizeof(v));
    const Vec3 q = X * Vec3(v[0], v[1], v[2]);
    if (!q.allFinite()) Fail(what + ": POSITION " + std::to_string(i) + " is not finite");
    part.mesh.vertices[i] = q.cast<float>();
  }

  // Triangles; a mirroring transform turns the winding over (glTF 2.0, 3.7.4).
  const bool mirrored = X.linear().determinant() < 0;
  part.mesh.triangles.resize(corner_count / 3);
  for (std::size_t t = 0; t < corner_count / 3; ++t) {
    std::array<uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = 3 * t + k;
      uint32_t index = static_cast<uint32_t>(c);
      if (p.indices >= 0) {
        const uint8_t* at = iv.data + c * iv.stride;
        if (iv.component_type == kUnsignedByte) {
          index = *at;
        } else if (iv.component_type == kUnsignedShort) {
          uint16_t v;
          std::memcpy(&v, at, sizeof(v));
          index = v;
        } else {
          std::memcpy(&index, at, sizeof(index));
        }
        if (index >= nv) {
          Fail(what + ": index " + std::to_string(index) + " at position " + std::to_string(c) +
               " is out of range (" + std::to_string(nv) + " vertices)");
        }
      }
      tri[k] = index;
    }
    if (mirrored) std::swap(tri[1], tri[2]);
    part.mesh.triangles[t] = tri;
  }
  prop->parts.push_back(std::move(part));
}

int Importer::FindOrAdd(const Material& m) {
  const int id = materials_->Find(m.name);
  return id >= 0 ? id : materials_->Add(m);
}

int Importer::MaterialFor(int index) {
  if (index < 0) {
    Material m;
    m.name = "gltf_default";
    m.reflectance_nir = 0.5;
    m.emissivity = 0.9;
    m.temperature_source = TemperatureSource::kAir;
    m.semantic_class = options_.default_class;
    return FindOrAdd(m);
  }
  if (static_cast<std::size_t>(index) >= model_.materials.size()) {
    Fail("material " + std::to_string(index) + " does not exist");
  }
  if (material_ids_[index] >= 0) return material_ids_[index];

  const tinygltf::Material& gm = model_.materials[index];
  Material m;
  m.name = gm.name.empty() ? "gltf_material_" + std::to_string(index) : gm.name;
  const std::string what = "material " + std::to_string(index) + " '" + m.name + "'";
  const tinygltf::Value& extras = gm.extras;
  bool has_tofir = false;
  if (extras.IsObject()) {
    for (const NumericKey& k : kNumericKeys) {
      if (!extras.Has(k.key)) continue;
      has_tofir = true;
      const tinygltf::Value& v = extras.Get(k.key);
      const double x = v.IsNumber() ? v.GetNumberAsDouble() : std::nan("");
      if (!(x >= k.lo && x <= k.hi)) {
        Fail(what + ": extras." + k.key + " must be a number in [" + Num(k.lo) + ", " + Num(k.hi) +
             "]");
      }
      m.*k.member = x;
    }
    if (extras.Has("temperature_source")) {
      has_tofir = true;
      const tinygltf::Value& v = extras.Get("temperature_source");
      if (!v.IsString() || !ParseTemperatureSource(v.Get<std::string>(), &m.temperature_source)) {
        Fail(what + ": extras.temperature_source must be one of fixed, air, rock, skin, clothing");
      }
    }
    if (extras.Has("semantic_class")) {
      has_tofir = true;
      const tinygltf::Value& v = extras.Get("semantic_class");
      if (!v.IsString() || !ParseSemanticClass(v.Get<std::string>(), &m.semantic_class)) {
        std::string names;
        for (const std::string& s : SemanticClassNames()) names += (names.empty() ? "" : ", ") + s;
        Fail(what + ": extras.semantic_class must be one of " + names);
      }
    }
  }

  int id;
  if (has_tofir) {
    id = materials_->Find(m.name);
    if (id >= 0) {
      const Material& have = (*materials_)[id];
      bool same = have.temperature_source == m.temperature_source &&
                  have.semantic_class == m.semantic_class;
      for (const NumericKey& k : kNumericKeys) same = same && have.*k.member == m.*k.member;
      if (!same) {
        Fail(what + ": differs from the library material of the same name; rename one of them");
      }
    } else {
      id = materials_->Add(m);
    }
  } else {
    // No sensor properties: the library material of that name, or a stand-in from the colour.
    id = materials_->Find(m.name);
    if (id < 0) {
      const std::vector<double>& c = gm.pbrMetallicRoughness.baseColorFactor;
      const Vec3 rgb = c.size() >= 3 ? Vec3(c[0], c[1], c[2]) : Vec3(1, 1, 1);
      const double y = Luminance(rgb);
      m.reflectance_nir = std::isfinite(y) ? std::clamp(y, 0.0, 1.0) : 0.5;
      m.emissivity = 0.9;
      m.temperature_source = TemperatureSource::kAir;
      m.semantic_class = options_.default_class;
      id = materials_->Add(m);
    }
  }
  material_ids_[index] = id;
  return id;
}

void Importer::Convert(ImportedProp* prop) {
  const std::size_t node_count = model_.nodes.size();
  material_ids_.assign(model_.materials.size(), -1);

  // The node graph must be a tree: every child exists and has one parent.
  std::vector<int> parents(node_count, 0);
  for (std::size_t i = 0; i < node_count; ++i) {
    for (int c : model_.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= node_count) {
        Fail("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist");
      }
      if (++parents[c] > 1) {
        Fail("node " + std::to_string(c) + " has more than one parent (nodes must form trees)");
      }
    }
  }

  std::vector<int> roots;
  if (!model_.scenes.empty()) {
    const int scene = model_.defaultScene < 0 ? 0 : model_.defaultScene;
    if (static_cast<std::size_t>(scene) >= model_.scenes.size()) {
      Fail("default scene " + std::to_string(scene) + " does not exist");
    }
    roots = model_.scenes[scene].nodes;
  } else {
    for (std::size_t i = 0; i < node_count; ++i) {
      if (parents[i] == 0) roots.push_back(static_cast<int>(i));
    }
  }

  // Depth-first over the scene, carrying each node's transform into the prop frame.
  Eigen::Affine3d X_root = Eigen::Affine3d::Identity();
  if (options_.convert_axes) X_root.linear() = R_GltfTofir().transpose();
  std::vector<char> visited(node_count, 0);
  std::vector<std::pair<int, Eigen::Affine3d>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, X_root});
  while (!stack.empty()) {
    const auto [node, X_parent] = stack.back();
    stack.pop_back();
    if (node < 0 || static_cast<std::size_t>(node) >= node_count) {
      Fail("scene node " + std::to_string(node) + " does not exist");
    }
    if (visited[node]) Fail("node " + std::to_string(node) + " is reached twice (a cycle)");
    visited[node] = 1;
    const Eigen::Affine3d X = X_parent * LocalTransform(node);
    const tinygltf::Node& n = model_.nodes[node];
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= model_.meshes.size()) {
        Fail("node " + std::to_string(node) + ": mesh " + std::to_string(n.mesh) +
             " does not exist");
      }
      const std::size_t primitives = model_.meshes[n.mesh].primitives.size();
      for (std::size_t k = 0; k < primitives; ++k) AddPrimitive(node, static_cast<int>(k), X, prop);
    }
    for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.push_back({*c, X});
  }
  if (prop->parts.empty()) Fail("holds no triangles in its scene");
}

ImportedProp Importer::Run() {
  CheckFileAndRoot();
  ReadBytes();
  is_glb_ = bytes_.size() >= 4 && ReadU32(bytes_, 0) == kGlbMagic;
  if (is_glb_) {
    SplitGlb();
  } else {
    // A .gltf is a JSON object: its first non-blank character is '{'.
    std::size_t i = 0;
    while (i < bytes_.size() && std::isspace(bytes_[i])) ++i;
    if (i == bytes_.size() || bytes_[i] != '{') {
      Fail("not a glTF file (neither the GLB magic 'glTF' nor a JSON object)");
    }
    json_begin_ = 0;
    json_size_ = bytes_.size();
  }
  Load();
  ImportedProp prop;
  prop.name = fs::path(path_).stem().string();
  Convert(&prop);
  return prop;
}

}  // namespace

void ExportGlb(const World& world, const WorldPose& pose, const std::string& path,
               const GltfExportOptions& options) {
  // The pose must describe exactly this world.
  if (pose.X_WP.size() != world.actors.size()) {
    Fail(path, "the pose has " + std::to_string(pose.X_WP.size()) + " actors, the world " +
                   std::to_string(world.actors.size()));
  }
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    if (pose.X_WP[a].size() != world.actors[a].parts.size()) {
      Fail(path, "actor '" + world.actors[a].name + "': the pose has " +
                     std::to_string(pose.X_WP[a].size()) + " parts, the actor " +
                     std::to_string(world.actors[a].parts.size()));
    }
  }
  if (!pose.X_WA.empty() && pose.X_WA.size() != world.actors.size()) {
    Fail(path, "the pose has " + std::to_string(pose.X_WA.size()) +
                   " actor body poses, the world " + std::to_string(world.actors.size()) +
                   " actors");
  }
  const int material_count = world.materials.size();
  auto check_material = [&](int m, const std::string& what) {
    if (m < 0 || m >= material_count) {
      Fail(path, what + ": material " + std::to_string(m) + " is not in the library (" +
                     std::to_string(material_count) + " materials)");
    }
  };

  Json materials = Json::array();
  for (const Material& m : world.materials.all()) materials.push_back(MaterialJson(m, path));

  GlbBuilder builder(path, options.max_file_bytes);
  builder.Reserve(world.TriangleCount());
  Json nodes = Json::array();
  Json root = {{"name", "tofir_world"}};
  // tofir axes into glTF axes (see gltf_io.h).
  const Eigen::Quaterniond q_GT(R_GltfTofir());
  root["rotation"] = {q_GT.x(), q_GT.y(), q_GT.z(), q_GT.w()};
  root["extras"] = {{"tofir_node", "world"},
                    {"tofir_version", core::Version()},
                    {"world_type", world.type},
                    {"seed", std::to_string(world.seed)},
                    {"time_s", pose.time_s},
                    {"air_temperature_K", world.air_temperature_K},
                    {"rock_temperature_K", world.rock_temperature_K}};
  nodes.push_back(root);
  Json children = Json::array();

  // Static objects: the mesh is already in the world frame.
  for (const StaticObject& s : world.statics) {
    check_material(s.material, "static object '" + s.name + "'");
    Json node = {{"name", s.name}};
    const int mesh = builder.AddMesh(s.name, s.mesh, s.material);
    if (mesh >= 0) node["mesh"] = mesh;
    node["extras"] = {{"tofir_node", "static"},
                      {"instance_id", s.instance_id},
                      {"material", world.materials[s.material].name}};
    children.push_back(static_cast<int>(nodes.size()));
    nodes.push_back(std::move(node));
  }

  // Actors: a node at the body pose, a child per part at the part's pose relative to it.
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const Actor& actor = world.actors[a];
    const core::Transform X_WA = pose.X_WA.empty() ? core::Transform::Identity() : pose.X_WA[a];
    Json node = {{"name", actor.name}};
    SetTrs(X_WA, "actor '" + actor.name + "'", path, &node);
    node["extras"] = {{"tofir_node", "actor"},
                      {"actor", actor.name},
                      {"actor_kind", ActorKindName(actor.kind)},
                      {"instance_id", actor.instance_id},
                      {"person_index", actor.person_index}};
    const int actor_node = static_cast<int>(nodes.size());
    children.push_back(actor_node);
    nodes.push_back(std::move(node));
    Json parts = Json::array();
    for (std::size_t p = 0; p < actor.parts.size(); ++p) {
      const ActorPart& part = actor.parts[p];
      const std::string what = "actor '" + actor.name + "' part '" + part.name + "'";
      check_material(part.material, what);
      Json part_node = {{"name", part.name}};
      SetTrs(X_WA.inverse() * pose.X_WP[a][p], what, path, &part_node);
      const int mesh = builder.AddMesh(actor.name + "/" + part.name, part.mesh, part.material);
      if (mesh >= 0) part_node["mesh"] = mesh;
      part_node["extras"] = {{"tofir_node", "actor_part"},
                             {"actor", actor.name},
                             {"actor_kind", ActorKindName(actor.kind)},
                             {"instance_id", actor.instance_id},
                             {"part", part.name},
                             {"material", world.materials[part.material].name}};
      parts.push_back(static_cast<int>(nodes.size()));
      nodes.push_back(std::move(part_node));
    }
    if (!parts.empty()) nodes[actor_node]["children"] = std::move(parts);
  }
  if (!children.empty()) nodes[0]["children"] = std::move(children);

  // The document; empty arrays are left out (the glTF schema forbids them).
  Json doc = {{"asset",
               {{"version", "2.0"},
                {"generator", std::string("tofir ") + core::Version() + " (scenes/gltf/gltf_io)"}}},
              {"scene", 0},
              {"scenes", {{{"name", "tofir_world"}, {"nodes", {0}}}}},
              {"nodes", std::move(nodes)}};
  Json meshes = builder.TakeMeshes();
  if (!meshes.empty()) doc["meshes"] = std::move(meshes);
  if (!materials.empty()) doc["materials"] = std::move(materials);
  Json accessors = builder.TakeAccessors();
  if (!accessors.empty()) doc["accessors"] = std::move(accessors);
  Json views = builder.TakeBufferViews();
  if (!views.empty()) doc["bufferViews"] = std::move(views);
  const std::vector<uint8_t>& bin = builder.bin();
  if (!bin.empty()) doc["buffers"] = {{{"byteLength", bin.size()}}};

  std::string text = doc.dump(-1, ' ', false, Json::error_handler_t::replace);
  text.resize((text.size() + 3) & ~std::size_t{3}, ' ');  // JSON chunk padded with spaces

  // GLB: header, JSON chunk, BIN chunk (its payload is already a multiple of 4 bytes).
  const uint64_t total = 12 + 8 + uint64_t{text.size()} + (bin.empty() ? 0 : 8 + bin.size());
  if (total > options.max_file_bytes) {
    Fail(path, "the .glb would be " + std::to_string(total) + " bytes, more than the limit of " +
                   std::to_string(options.max_file_bytes) + " bytes");
  }
  std::vector<uint8_t> header;
  AppendU32(&header, kGlbMagic);
  AppendU32(&header, 2);
  AppendU32(&header, static_cast<uint32_t>(total));
  AppendU32(&header, static_cast<uint32_t>(text.size()));
  AppendU32(&header, kGlbChunkJson);
  std::vector<uint8_t> bin_header;
  if (!bin.empty()) {
    AppendU32(&bin_header, static_cast<uint32_t>(bin.size()));
    AppendU32(&bin_header, kGlbChunkBin);
  }
  WriteAtomically(path, {{header.data(), header.size()},
                         {text.data(), text.size()},
                         {bin_header.data(), bin_header.size()},
                         {bin.data(), bin.size()}});
}

ImportedProp ImportGltfProp(const std::string& path, MaterialLibrary* materials,
                            const GltfImportOptions& options) {
  TOFIR_CHECK(materials != nullptr);
  Importer importer(path, materials, options);
  return importer.Run();
}

std::size_t ImportedProp::TriangleCount() const {
  std::size_t n = 0;
  for (const ImportedPart& p : parts) n += p.mesh.TriangleCount();
  return n;
}

Bounds ImportedProp::ComputeBounds() const {
  Bounds b;
  for (const ImportedPart& p : parts) b.Extend(p.mesh.ComputeBounds());
  return b;
}

TriangleMesh ImportedProp::Merged() const {
  TriangleMesh m;
  for (const ImportedPart& p : parts) m.Append(p.mesh);
  return m;
}

}  // namespace tofir::scenes
