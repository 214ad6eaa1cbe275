// The glTF exporter: a posed World as one binary glTF (docs/gltf.md "Export").
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/paths.h"
#include "io/atomic_file.h"
#include "scenes/gltf/gltf_io.h"
#include "scenes/gltf/gltf_schema.h"

namespace tofir::scenes {
namespace gltf {
namespace {

using core::Vec3;
using core::Vec3f;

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
struct FlatVertices;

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
  // Throws naming the mesh on a non-finite vertex or an index out of range.
  void CheckVertices(const std::string& name, const TriangleMesh& mesh) const;
  int AddPositions(const FlatVertices& flat);  // the POSITION accessor, with min and max
  int AddIndices(const FlatVertices& flat);    // 16-bit when they fit, else 32-bit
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

// Output vertices of a flat-shaded mesh: one per (input vertex, face normal) pair.
struct FlatVertices {
  std::vector<float> positions, normals;  // x, y, z per output vertex
  std::vector<uint32_t> indices;          // three output vertices per triangle
  std::size_t count = 0;                  // output vertices
};

void GlbBuilder::CheckVertices(const std::string& name, const TriangleMesh& mesh) const {
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t i = 0; i < nv; ++i) {
    if (!mesh.vertices[i].allFinite()) {
      Fail(path_, "'" + name + "': vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t v : mesh.triangles[t]) {
      if (v >= nv) {
        Fail(path_, "'" + name + "': triangle " + std::to_string(t) + " uses vertex " +
                        std::to_string(v) + " of " + std::to_string(nv));
      }
    }
  }
}

// The unit normal of a triangle, as float; degenerate triangles get (0, 0, 1) (the validator
// checks every normal).
Vec3f FaceNormal(const TriangleMesh& mesh, const std::array<uint32_t, 3>& tri) {
  const Vec3 a = mesh.vertices[tri[0]].cast<double>();
  const Vec3 b = mesh.vertices[tri[1]].cast<double>();
  const Vec3 c = mesh.vertices[tri[2]].cast<double>();
  Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  n = (len > 0 && std::isfinite(len)) ? Vec3(n / len) : Vec3(0, 0, 1);
  return n.cast<float>().normalized();
}

// Splits vertices by face normal: head[v] starts a chain (through next) of the output vertices
// made from input vertex v, each with its own normal.
FlatVertices SplitByFaceNormal(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  // Reserved for the worst case (every corner its own vertex); pages never written cost nothing.
  const std::size_t corners = 3 * mesh.triangles.size();
  FlatVertices flat;
  std::vector<float>& positions = flat.positions;
  std::vector<float>& normals = flat.normals;
  positions.reserve(3 * corners);
  normals.reserve(3 * corners);
  flat.indices.reserve(corners);
  std::vector<int64_t> head(nv, -1);
  std::vector<int64_t> next;
  next.reserve(corners);
  for (const std::array<uint32_t, 3>& tri : mesh.triangles) {
    const Vec3f nf = FaceNormal(mesh, tri);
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
      flat.indices.push_back(static_cast<uint32_t>(out));
    }
  }
  flat.count = next.size();
  return flat;
}

int GlbBuilder::AddPositions(const FlatVertices& flat) {
  // POSITION needs min and max (glTF 2.0, 3.7.2.1).
  const std::vector<float>& positions = flat.positions;
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (std::size_t i = 0; i < flat.count; ++i) {
    const Vec3f p(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int position = AddAccessor(
      AddBufferView(positions.data(), positions.size() * sizeof(float), kTargetArrayBuffer), kFloat,
      flat.count, "VEC3");
  accessors_[position]["min"] = {lo.x(), lo.y(), lo.z()};
  accessors_[position]["max"] = {hi.x(), hi.y(), hi.z()};
  return position;
}

int GlbBuilder::AddIndices(const FlatVertices& flat) {
  const std::vector<uint32_t>& indices = flat.indices;
  // 16-bit indices when they fit (65535 stays free: it is the restart value of strips).
  if (flat.count < 65535) {
    std::vector<uint16_t> small(indices.begin(), indices.end());
    return AddAccessor(
        AddBufferView(small.data(), small.size() * sizeof(uint16_t), kTargetElementArrayBuffer),
        kUnsignedShort, small.size(), "SCALAR");
  }
  return AddAccessor(
      AddBufferView(indices.data(), indices.size() * sizeof(uint32_t), kTargetElementArrayBuffer),
      kUnsignedInt, indices.size(), "SCALAR");
}

int GlbBuilder::AddMesh(const std::string& name, const TriangleMesh& mesh, int material) {
  if (mesh.triangles.empty()) return -1;
  CheckVertices(name, mesh);

  // Flat normals: a vertex is repeated for every face normal it is used with.
  const FlatVertices flat = SplitByFaceNormal(mesh);

  // Accessors over the binary buffer: positions, normals, indices.
  const int position = AddPositions(flat);
  const int normal = AddAccessor(
      AddBufferView(flat.normals.data(), flat.normals.size() * sizeof(float), kTargetArrayBuffer),
      kFloat, flat.count, "VEC3");
  const int index_accessor = AddIndices(flat);

  meshes_.push_back({{"name", name},
                     {"primitives",
                      {{{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                        {"indices", index_accessor},
                        {"material", material},
                        {"mode", kModeTriangles}}}}});
  return static_cast<int>(meshes_.size()) - 1;
}

void AppendU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

std::string_view BytesOf(const std::vector<uint8_t>& bytes) {
  return std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// ---- ExportGlb's steps -------------------------------------------------------------------------

void CheckPoseMatchesWorld(const World& world, const WorldPose& pose, const std::string& path) {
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
}

void CheckMaterial(const World& world, int m, const std::string& what, const std::string& path) {
  const int material_count = world.materials.size();
  if (m < 0 || m >= material_count) {
    Fail(path, what + ": material " + std::to_string(m) + " is not in the library (" +
                   std::to_string(material_count) + " materials)");
  }
}

// The glTF nodes being built: nodes[0] is the world root, `children` its children.
struct NodeList {
  Json nodes = Json::array();
  Json children = Json::array();

  // Appends a node under the root; returns its index.
  int AddUnderRoot(Json node) {
    const int index = static_cast<int>(nodes.size());
    children.push_back(index);
    nodes.push_back(std::move(node));
    return index;
  }
};

// The root node: tofir axes into glTF axes (see gltf_io.h), the world's identity in extras.
Json RootNode(const World& world, const WorldPose& pose) {
  Json root = {{"name", "tofir_world"}};
  const Eigen::Quaterniond q_GT(R_GltfTofir());
  root["rotation"] = {q_GT.x(), q_GT.y(), q_GT.z(), q_GT.w()};
  root["extras"] = {{"tofir_node", "world"},
                    {"tofir_version", core::Version()},
                    {"world_type", world.type},
                    {"seed", std::to_string(world.seed)},
                    {"time_s", pose.time_s},
                    {"air_temperature_K", world.air_temperature_K},
                    {"rock_temperature_K", world.rock_temperature_K}};
  return root;
}

// Static objects: the mesh is already in the world frame.
void AddStaticNodes(const World& world, const std::string& path, GlbBuilder* builder,
                    NodeList* list) {
  for (const StaticObject& s : world.statics) {
    CheckMaterial(world, s.material, "static object '" + s.name + "'", path);
    Json node = {{"name", s.name}};
    const int mesh = builder->AddMesh(s.name, s.mesh, s.material);
    if (mesh >= 0) node["mesh"] = mesh;
    node["extras"] = {{"tofir_node", "static"},
                      {"instance_id", s.instance_id},
                      {"material", world.materials[s.material].name}};
    list->AddUnderRoot(std::move(node));
  }
}

// The node of one part of an actor, at its pose relative to the actor's body (X_AP).
Json ActorPartNode(const World& world, const Actor& actor, const ActorPart& part,
                   const core::Transform& X_AP, const std::string& path, GlbBuilder* builder) {
  const std::string what = "actor '" + actor.name + "' part '" + part.name + "'";
  CheckMaterial(world, part.material, what, path);
  Json part_node = {{"name", part.name}};
  SetTrs(X_AP, what, path, &part_node);
  const int mesh = builder->AddMesh(actor.name + "/" + part.name, part.mesh, part.material);
  if (mesh >= 0) part_node["mesh"] = mesh;
  part_node["extras"] = {{"tofir_node", "actor_part"},
                         {"actor", actor.name},
                         {"actor_kind", ActorKindName(actor.kind)},
                         {"instance_id", actor.instance_id},
                         {"part", part.name},
                         {"material", world.materials[part.material].name}};
  return part_node;
}

// Actors: a node at the body pose, a child per part at the part's pose relative to it.
void AddActorNodes(const World& world, const WorldPose& pose, const std::string& path,
                   GlbBuilder* builder, NodeList* list) {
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
    const int actor_node = list->AddUnderRoot(std::move(node));
    Json parts = Json::array();
    for (std::size_t p = 0; p < actor.parts.size(); ++p) {
      Json part_node = ActorPartNode(world, actor, actor.parts[p], X_WA.inverse() * pose.X_WP[a][p],
                                     path, builder);
      parts.push_back(static_cast<int>(list->nodes.size()));
      list->nodes.push_back(std::move(part_node));
    }
    if (!parts.empty()) list->nodes[actor_node]["children"] = std::move(parts);
  }
}

// The document; empty arrays are left out (the glTF schema forbids them).
Json DocumentJson(Json nodes, Json materials, GlbBuilder* builder) {
  Json doc = {{"asset",
               {{"version", "2.0"},
                {"generator", std::string("tofir ") + core::Version() + " (scenes/gltf/gltf_io)"}}},
              {"scene", 0},
              {"scenes", {{{"name", "tofir_world"}, {"nodes", {0}}}}},
              {"nodes", std::move(nodes)}};
  Json meshes = builder->TakeMeshes();
  if (!meshes.empty()) doc["meshes"] = std::move(meshes);
  if (!materials.empty()) doc["materials"] = std::move(materials);
  Json accessors = builder->TakeAccessors();
  if (!accessors.empty()) doc["accessors"] = std::move(accessors);
  Json views = builder->TakeBufferViews();
  if (!views.empty()) doc["bufferViews"] = std::move(views);
  const std::vector<uint8_t>& bin = builder->bin();
  if (!bin.empty()) doc["buffers"] = {{{"byteLength", bin.size()}}};
  return doc;
}

// GLB: header, JSON chunk, BIN chunk (its payload is already a multiple of 4 bytes), written
// atomically, synced, into a folder made when missing (docs/gltf.md).
void WriteGlb(const Json& doc, const std::vector<uint8_t>& bin, const std::string& path,
              const GltfExportOptions& options) {
  std::string text = doc.dump(-1, ' ', false, Json::error_handler_t::replace);
  text.resize((text.size() + 3) & ~std::size_t{3}, ' ');  // JSON chunk padded with spaces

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
  io::AtomicWriteOptions write;
  write.create_folders = true;
  write.sync = true;
  io::WriteBytesAtomic(path, {BytesOf(header), text, BytesOf(bin_header), BytesOf(bin)}, write);
}

}  // namespace
}  // namespace gltf

void ExportGlb(const World& world, const WorldPose& pose, const std::string& path,
               const GltfExportOptions& options) {
  // The pose must describe exactly this world.
  gltf::CheckPoseMatchesWorld(world, pose, path);

  // One glTF material per library material, the sensor properties in its extras.
  gltf::Json materials = gltf::Json::array();
  for (const Material& m : world.materials.all()) materials.push_back(gltf::MaterialJson(m, path));

  // Nodes under the world root; their meshes go into one binary buffer.
  gltf::GlbBuilder builder(path, options.max_file_bytes);
  builder.Reserve(world.TriangleCount());
  gltf::NodeList list;
  list.nodes.push_back(gltf::RootNode(world, pose));
  gltf::AddStaticNodes(world, path, &builder, &list);
  gltf::AddActorNodes(world, pose, path, &builder, &list);
  if (!list.children.empty()) list.nodes[0]["children"] = std::move(list.children);

  // The JSON document and the binary buffer, into one .glb.
  const gltf::Json doc = gltf::DocumentJson(std::move(list.nodes), std::move(materials), &builder);
  gltf::WriteGlb(doc, builder.bin(), path, options);
}

}  // namespace tofir::scenes
