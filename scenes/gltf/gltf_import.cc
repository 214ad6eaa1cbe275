// The glTF importer: the tinygltf load, in a sandbox that only reads inside the asset folder,
// and the conversion of the default scene's triangle primitives into an ImportedProp
// (docs/gltf.md "Import").
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

// tinygltf is compiled here and nowhere else (its options are in gltf_importer.h).
#define TINYGLTF_IMPLEMENTATION
#include "scenes/gltf/gltf_importer.h"

namespace tofir::scenes {
namespace gltf {

using core::Vec3;

namespace {

namespace fs = std::filesystem;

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

}  // namespace

std::string UrlDecode(const std::string& uri) { return tinygltf::dlib::urldecode(uri); }

void Importer::Load() {
  const char* json_text = reinterpret_cast<const char*>(bytes_.data()) + json_begin_;
  // Any nlohmann exception (a syntax error, a number out of range such as 1e400, a value of the
  // wrong type) is bad input, reported in one line naming the file.
  try {
    PreValidate(Json::parse(json_text, json_text + json_size_));
  } catch (const Json::exception& e) {
    std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    Fail("invalid JSON: " + Clip(what, 200));
  }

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

void Importer::CheckTriangleMode(const tinygltf::Primitive& p, const std::string& what) const {
  if (p.mode != kModeTriangles) {
    static const char* kModes[] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                   "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
    const std::string name = (p.mode >= 0 && p.mode < 7) ? kModes[p.mode] : "unknown";
    Fail(what + ": mode " + std::to_string(p.mode) + " (" + name +
         ") is not supported; only TRIANGLES (4)");
  }
}

Importer::AccessorView Importer::PositionView(const tinygltf::Primitive& p,
                                              const std::string& what) const {
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) Fail(what + ": has no POSITION attribute");
  const AccessorView pv = View(position->second, what + " POSITION", TINYGLTF_TYPE_VEC3);
  if (pv.component_type != kFloat || model_.accessors[position->second].normalized) {
    Fail(what + ": POSITION must hold floats");
  }
  return pv;
}

std::size_t Importer::CountCorners(const tinygltf::Primitive& p, std::size_t vertex_count,
                                   const std::string& what, AccessorView* indices) {
  std::size_t corner_count = vertex_count;
  if (p.indices >= 0) {
    *indices = View(p.indices, what + " indices", TINYGLTF_TYPE_SCALAR);
    const int type = indices->component_type;
    if (type != kUnsignedByte && type != kUnsignedShort && type != kUnsignedInt) {
      Fail(what + ": indices must be unsigned bytes, shorts or ints");
    }
    corner_count = indices->count;
  }
  if (corner_count % 3 != 0) {
    Fail(what + ": " + std::to_string(corner_count) +
         " corners are not a whole number of triangles");
  }
  triangles_ += corner_count / 3;
  if (triangles_ > options_.limits.max_triangles) {
    Fail("more than the limit of " + std::to_string(options_.limits.max_triangles) + " triangles");
  }
  return corner_count;
}

// Vertices into the prop frame.
void Importer::ReadVertices(const AccessorView& pv, const Eigen::Affine3d& X,
                            const std::string& what, TriangleMesh* mesh) const {
  mesh->vertices.resize(pv.count);
  for (std::size_t i = 0; i < pv.count; ++i) {
    float v[3];
    std::memcpy(v, pv.data + i * pv.stride, sizeof(v));
    const Vec3 q = X * Vec3(v[0], v[1], v[2]);
    if (!q.allFinite()) Fail(what + ": POSITION " + std::to_string(i) + " is not finite");
    mesh->vertices[i] = q.cast<float>();
  }
}

namespace {

// The index of corner `c` in an accessor of unsigned bytes, shorts or ints.
uint32_t IndexAt(const uint8_t* data, std::size_t stride, int component_type, std::size_t c) {
  const uint8_t* at = data + c * stride;
  if (component_type == kUnsignedByte) return *at;
  if (component_type == kUnsignedShort) {
    uint16_t v;
    std::memcpy(&v, at, sizeof(v));
    return v;
  }
  uint32_t index;
  std::memcpy(&index, at, sizeof(index));
  return index;
}

}  // namespace

// Triangles; a mirroring transform turns the winding over (glTF 2.0, 3.7.4).
void Importer::ReadTriangles(const tinygltf::Primitive& p, const AccessorView& iv,
                             std::size_t corner_count, bool mirrored, const std::string& what,
                             TriangleMesh* mesh) const {
  const std::size_t nv = mesh->vertices.size();
  mesh->triangles.resize(corner_count / 3);
  for (std::size_t t = 0; t < corner_count / 3; ++t) {
    std::array<uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = 3 * t + k;
      uint32_t index = static_cast<uint32_t>(c);
      if (p.indices >= 0) {
        index = IndexAt(iv.data, iv.stride, iv.component_type, c);
        if (index >= nv) {
          Fail(what + ": index " + std::to_string(index) + " at position " + std::to_string(c) +
               " is out of range (" + std::to_string(nv) + " vertices)");
        }
      }
      tri[k] = index;
    }
    if (mirrored) std::swap(tri[1], tri[2]);
    mesh->triangles[t] = tri;
  }
}

void Importer::AddPrimitive(int node, int primitive_index, const Eigen::Affine3d& X,
                            ImportedProp* prop) {
  const tinygltf::Node& n = model_.nodes[node];
  const tinygltf::Mesh& mesh = model_.meshes[n.mesh];
  const tinygltf::Primitive& p = mesh.primitives[primitive_index];
  const std::string what = "mesh " + std::to_string(n.mesh) + " '" + mesh.name + "' primitive " +
                           std::to_string(primitive_index);
  // Triangles only; float positions; the triangle count checked against the limit before
  // anything is allocated.
  CheckTriangleMode(p, what);
  const AccessorView pv = PositionView(p, what);
  AccessorView iv;
  const std::size_t corner_count = CountCorners(p, pv.count, what, &iv);

  // The part: named after its node (or mesh), with its material.
  ImportedPart part;
  part.name = !n.name.empty()      ? n.name
              : !mesh.name.empty() ? mesh.name
                                   : "node" + std::to_string(node);
  if (mesh.primitives.size() > 1) part.name += "." + std::to_string(primitive_index);
  part.material = MaterialFor(p.material);

  // Its mesh, in the prop frame.
  ReadVertices(pv, X, what, &part.mesh);
  const bool mirrored = X.linear().determinant() < 0;
  ReadTriangles(p, iv, corner_count, mirrored, what, &part.mesh);
  prop->parts.push_back(std::move(part));
}

int Importer::FindOrAdd(const Material& m) {
  const int id = materials_->Find(m.name);
  return id >= 0 ? id : materials_->Add(m);
}

// A primitive without material: "gltf_default", from the library when it holds one.
int Importer::DefaultMaterial() {
  Material m;
  m.name = "gltf_default";
  m.reflectance_nir = 0.5;
  m.emissivity = 0.9;
  m.temperature_source = TemperatureSource::kAir;
  m.semantic_class = options_.default_class;
  return FindOrAdd(m);
}

bool Importer::ReadTofirExtras(const tinygltf::Value& extras, const std::string& what,
                               Material* m) const {
  if (!extras.IsObject()) return false;
  bool has_tofir = false;
  for (const NumericKey& k : kNumericKeys) {
    if (!extras.Has(k.key)) continue;
    has_tofir = true;
    const tinygltf::Value& v = extras.Get(k.key);
    const double x = v.IsNumber() ? v.GetNumberAsDouble() : std::nan("");
    if (!(x >= k.lo && x <= k.hi)) {
      Fail(what + ": extras." + k.key + " must be a number in [" + Num(k.lo) + ", " + Num(k.hi) +
           "]");
    }
    m->*k.member = x;
  }
  if (extras.Has("temperature_source")) {
    has_tofir = true;
    const tinygltf::Value& v = extras.Get("temperature_source");
    if (!v.IsString() || !ParseTemperatureSource(v.Get<std::string>(), &m->temperature_source)) {
      Fail(what + ": extras.temperature_source must be one of fixed, air, rock, skin, clothing");
    }
  }
  if (extras.Has("semantic_class")) {
    has_tofir = true;
    const tinygltf::Value& v = extras.Get("semantic_class");
    if (!v.IsString() || !ParseSemanticClass(v.Get<std::string>(), &m->semantic_class)) {
      std::string names;
      for (const std::string& s : SemanticClassNames()) names += (names.empty() ? "" : ", ") + s;
      Fail(what + ": extras.semantic_class must be one of " + names);
    }
  }
  return has_tofir;
}

// A material with tofir extras: the library's of the same name, which must be identical, or a
// new one.
int Importer::TofirMaterialId(const Material& m, const std::string& what) {
  const int id = materials_->Find(m.name);
  if (id < 0) return materials_->Add(m);
  const Material& have = (*materials_)[id];
  bool same =
      have.temperature_source == m.temperature_source && have.semantic_class == m.semantic_class;
  for (const NumericKey& k : kNumericKeys) same = same && have.*k.member == m.*k.member;
  if (!same)
    Fail(what + ": differs from the library material of the same name; rename one of them");
  return id;
}

// No sensor properties: the library material of that name, or a stand-in from the colour.
int Importer::PlainMaterialId(const tinygltf::Material& gm, Material m) {
  const int id = materials_->Find(m.name);
  if (id >= 0) return id;
  const std::vector<double>& c = gm.pbrMetallicRoughness.baseColorFactor;
  const Vec3 rgb = c.size() >= 3 ? Vec3(c[0], c[1], c[2]) : Vec3(1, 1, 1);
  const double y = Luminance(rgb);
  m.reflectance_nir = std::isfinite(y) ? std::clamp(y, 0.0, 1.0) : 0.5;
  m.emissivity = 0.9;
  m.temperature_source = TemperatureSource::kAir;
  m.semantic_class = options_.default_class;
  return materials_->Add(m);
}

int Importer::MaterialFor(int index) {
  if (index < 0) return DefaultMaterial();
  if (static_cast<std::size_t>(index) >= model_.materials.size()) {
    Fail("material " + std::to_string(index) + " does not exist");
  }
  if (material_ids_[index] >= 0) return material_ids_[index];

  // The material as the extras describe it, then its library id.
  const tinygltf::Material& gm = model_.materials[index];
  Material m;
  m.name = gm.name.empty() ? "gltf_material_" + std::to_string(index) : gm.name;
  const std::string what = "material " + std::to_string(index) + " '" + m.name + "'";
  const bool has_tofir = ReadTofirExtras(gm.extras, what, &m);
  const int id = has_tofir ? TofirMaterialId(m, what) : PlainMaterialId(gm, m);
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
  prop.name = std::filesystem::path(path_).stem().string();
  Convert(&prop);
  return prop;
}

}  // namespace gltf

ImportedProp ImportGltfProp(const std::string& path, MaterialLibrary* materials,
                            const GltfImportOptions& options) {
  TOFIR_CHECK(materials != nullptr);
  gltf::Importer importer(path, materials, options);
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
