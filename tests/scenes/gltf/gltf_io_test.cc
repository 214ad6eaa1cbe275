#include "scenes/gltf/gltf_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/test_util.h"
#include "tests/tools/gltf_props.h"

namespace tofir::scenes {
namespace {

namespace fs = std::filesystem;
using core::Vec3;
using core::Vec3f;
using Json = nlohmann::json;

// ---- Helpers --------------------------------------------------------------------------------

Material MakeMaterial(const std::string& name, double reflectance, double emissivity,
                      TemperatureSource source, SemanticClass c) {
  Material m;
  m.name = name;
  m.reflectance_nir = reflectance;
  m.emissivity = emissivity;
  m.temperature_source = source;
  m.semantic_class = c;
  return m;
}

StaticObject MakeStatic(const std::string& name, TriangleMesh mesh, const core::Transform& X,
                        int material, uint16_t id) {
  mesh.Transform(X);
  return StaticObject{name, std::move(mesh), material, id};
}

// A hand-built world: boxes, a plane, a sphere and a cylinder as statics; a person with five
// parts and a cart with two, posed with rotations; five materials covering every temperature
// source and non-default values of every Material field.
World MakeTestWorld(WorldPose* pose) {
  World w;
  w.type = "primitives";
  w.seed = 1234567890123ull;
  Material rock = MakeMaterial("rock", 0.3, 0.93, TemperatureSource::kRock, SemanticClass::kRock);
  rock.offset_K = -0.5;
  rock.variation_K = 1.5;
  Material paint =
      MakeMaterial("yellow_paint", 0.6, 0.94, TemperatureSource::kFixed, SemanticClass::kMachine);
  paint.temperature_K = 305.15;
  const Material skin =
      MakeMaterial("skin", 0.55, 0.98, TemperatureSource::kSkin, SemanticClass::kPerson);
  Material overalls =
      MakeMaterial("overalls", 0.4, 0.9, TemperatureSource::kClothing, SemanticClass::kPerson);
  overalls.insulation = 0.6;
  Material alu = MakeMaterial("polished_aluminium", 0.85, 0.07, TemperatureSource::kAir,
                              SemanticClass::kInfrastructure);
  alu.specularity_lwir = 0.9;
  const int m_rock = w.materials.Add(rock);
  const int m_paint = w.materials.Add(paint);
  const int m_skin = w.materials.Add(skin);
  const int m_overalls = w.materials.Add(overalls);
  const int m_alu = w.materials.Add(alu);

  using core::MakeTransform;
  w.statics.push_back(MakeStatic("floor", MakeBox(Vec3(8, 4, 0.1)),
                                 MakeTransform(Vec3(4, 0, -0.05), Vec3::Zero()), m_rock, 1));
  w.statics.push_back(MakeStatic("wall", MakePlane(8, 3),
                                 MakeTransform(Vec3(4, 2, 1.5), Vec3(90, 0, 0)), m_rock, 2));
  w.statics.push_back(MakeStatic("boulder", MakeSphere(0.5),
                                 MakeTransform(Vec3(6, -1, 0.5), Vec3::Zero()), m_rock, 3));
  w.statics.push_back(MakeStatic("lamp_housing", MakeBox(Vec3(0.3, 0.1, 0.1)),
                                 MakeTransform(Vec3(2, 1.9, 2.5), Vec3(0, 0, 30)), m_alu, 4));
  w.statics.push_back(MakeStatic("pump", MakeCylinder(0.3, 0.8),
                                 MakeTransform(Vec3(7, 1.5, 0.4), Vec3::Zero()), m_paint, 5));

  Actor person;
  person.name = "worker_0";
  person.kind = ActorKind::kPerson;
  person.instance_id = kFirstActorInstance;
  person.person_index = 0;
  person.parts = {{"torso", MakeCapsule(0.18, 0.35), m_overalls},
                  {"head", MakeSphere(0.11), m_skin},
                  {"thigh_l", MakeBox(Vec3(0.14, 0.14, 0.45)), m_overalls},
                  {"thigh_r", MakeBox(Vec3(0.14, 0.14, 0.45)), m_overalls},
                  {"hand_l", MakeSphere(0.05, 8, 4), m_skin}};
  Actor cart;
  cart.name = "cart";
  cart.kind = ActorKind::kProp;
  cart.instance_id = kFirstActorInstance + 1;
  cart.parts = {{"body", MakeBox(Vec3(1.0, 0.6, 0.4)), m_paint},
                {"wheel", MakeCylinder(0.15, 0.05), m_alu}};
  w.actors = {person, cart};

  pose->time_s = 1.25;
  const core::Transform X_WA0 = MakeTransform(Vec3(3, 0.5, 0), Vec3(0, 0, 35));
  const core::Transform X_WA1 = MakeTransform(Vec3(5, -1.2, 0), Vec3(0, 0, -10));
  pose->X_WA = {X_WA0, X_WA1};
  pose->X_WP = {{X_WA0 * MakeTransform(Vec3(0, 0, 1.25), Vec3(0, 5, 0)),
                 X_WA0 * MakeTransform(Vec3(0, 0, 1.68), Vec3(0, 10, 20)),
                 X_WA0 * MakeTransform(Vec3(0, 0.1, 0.75), Vec3(15, 0, 0)),
                 X_WA0 * MakeTransform(Vec3(0, -0.1, 0.75), Vec3(-20, 0, 0)),
                 X_WA0 * MakeTransform(Vec3(0.2, 0.3, 1.0), Vec3(0, 0, 0))},
                {X_WA1 * MakeTransform(Vec3(0, 0, 0.45), Vec3::Zero()),
                 X_WA1 * MakeTransform(Vec3(0.3, 0.33, 0.15), Vec3(90, 0, 0))}};
  return w;
}

// Bounds of the posed world, computed independently of gltf_io (parts moved in double, rounded
// to float as the exporter stores them).
Bounds PosedBounds(const World& w, const WorldPose& pose) {
  Bounds b;
  for (const StaticObject& s : w.statics) b.Extend(s.mesh.ComputeBounds());
  for (std::size_t a = 0; a < w.actors.size(); ++a) {
    for (std::size_t p = 0; p < w.actors[a].parts.size(); ++p) {
      for (const Vec3f& v : w.actors[a].parts[p].mesh.vertices) {
        b.Extend((pose.X_WP[a][p] * v.cast<double>()).cast<float>().cast<double>());
      }
    }
  }
  return b;
}

void ExpectSameMaterial(const Material& a, const Material& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.reflectance_nir, b.reflectance_nir) << a.name;
  EXPECT_EQ(a.emissivity, b.emissivity) << a.name;
  EXPECT_EQ(a.specularity_lwir, b.specularity_lwir) << a.name;
  EXPECT_EQ(a.temperature_source, b.temperature_source) << a.name;
  EXPECT_EQ(a.temperature_K, b.temperature_K) << a.name;
  EXPECT_EQ(a.offset_K, b.offset_K) << a.name;
  EXPECT_EQ(a.variation_K, b.variation_K) << a.name;
  EXPECT_EQ(a.insulation, b.insulation) << a.name;
  EXPECT_EQ(a.semantic_class, b.semantic_class) << a.name;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The JSON chunk of a .glb.
Json GlbJson(const fs::path& p) {
  const std::string bytes = ReadText(p);
  uint32_t json_size;
  std::memcpy(&json_size, bytes.data() + 12, 4);
  return Json::parse(bytes.substr(20, json_size));
}

// Expects the import to fail with one line that starts with the file and contains `fragment`.
void ExpectImportError(const fs::path& file, const std::string& fragment,
                       const GltfImportOptions& options = {}) {
  MaterialLibrary lib;
  try {
    ImportGltfProp(file.string(), &lib, options);
    ADD_FAILURE() << "importing " << file << " succeeded; expected an error with '" << fragment
                  << "'";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// A minimal valid .gltf in `dir`: one triangle (three positions, three uint16 indices) in
// `tri.bin`, one node. Tests break one thing at a time.
struct MinimalGltf {
  Json doc;
  fs::path dir;

  explicit MinimalGltf(const fs::path& folder) : dir(folder) {
    std::string bin(44, '\0');
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint16_t indices[3] = {0, 1, 2};
    std::memcpy(bin.data(), positions, sizeof(positions));
    std::memcpy(bin.data() + 36, indices, sizeof(indices));
    WriteBytes(dir / "tri.bin", bin);
    doc = Json::parse(R"({
      "asset": {"version": "2.0"},
      "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "tri", "mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "buffers": [{"byteLength": 44, "uri": "tri.bin"}]
    })");
  }

  fs::path Write(const std::string& name = "prop.gltf") const {
    WriteBytes(dir / name, doc.dump(2));
    return dir / name;
  }
};

// ---- Export -> import -----------------------------------------------------------------------

TEST(GltfIo, ExportImportKeepsTrianglesBoundsAndMaterials) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path dir = testing::TempDir("gltf_roundtrip");
  const fs::path glb = dir / "world.glb";
  ExportGlb(world, pose, glb.string());

  MaterialLibrary lib;
  const ImportedProp prop = ImportGltfProp(glb.string(), &lib);
  EXPECT_EQ(prop.name, "world");
  EXPECT_EQ(prop.TriangleCount(), world.TriangleCount());
  EXPECT_EQ(prop.Merged().TriangleCount(), world.TriangleCount());
  ASSERT_EQ(prop.parts.size(), world.statics.size() + 5 + 2);

  // Bounds to float precision: coordinates are at most ~8 m, where a float step is 1e-6 m;
  // the import multiplies back through the axis and node rotations in double, which moves a
  // value by at most one rounding step.
  const Bounds want = PosedBounds(world, pose);
  const Bounds got = prop.ComputeBounds();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got.lo[i], want.lo[i], 2e-6) << "axis " << i;
    EXPECT_NEAR(got.hi[i], want.hi[i], 2e-6) << "axis " << i;
  }

  // Every part keeps its name, triangles and material (all sensor properties).
  std::map<std::string, std::pair<const TriangleMesh*, int>> original;
  for (const StaticObject& s : world.statics) original[s.name] = {&s.mesh, s.material};
  for (const Actor& a : world.actors) {
    for (const ActorPart& p : a.parts) original[p.name] = {&p.mesh, p.material};
  }
  for (const ImportedPart& part : prop.parts) {
    ASSERT_TRUE(original.count(part.name)) << part.name;
    const auto& [mesh, material] = original[part.name];
    EXPECT_EQ(part.mesh.TriangleCount(), mesh->TriangleCount()) << part.name;
    ExpectSameMaterial(lib[part.material], world.materials[material]);
  }
  // The test world uses all its materials, so all of them come back.
  EXPECT_EQ(lib.size(), world.materials.size());

  // Importing again into a library that holds the same materials reuses them.
  const int before = lib.size();
  const ImportedProp again = ImportGltfProp(glb.string(), &lib);
  EXPECT_EQ(lib.size(), before);
  EXPECT_EQ(again.TriangleCount(), prop.TriangleCount());
}

TEST(GltfIo, ExportedStaticVerticesComeBackExactly) {
  // Statics are stored in the world frame under the axis rotation, whose matrix is a
  // permutation: every coordinate survives bit for bit.
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path glb = testing::TempDir("gltf_exact") / "world.glb";
  ExportGlb(world, pose, glb.string());
  MaterialLibrary lib;
  const ImportedProp prop = ImportGltfProp(glb.string(), &lib);
  const TriangleMesh& floor = prop.parts[0].mesh;
  ASSERT_EQ(prop.parts[0].name, "floor");
  // Flat normals split vertices, so compare triangle by triangle.
  const TriangleMesh& want = world.statics[0].mesh;
  ASSERT_EQ(floor.TriangleCount(), want.TriangleCount());
  for (std::size_t t = 0; t < want.TriangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(floor.vertices[floor.triangles[t][k]], want.vertices[want.triangles[t][k]]);
    }
  }
}

TEST(GltfIo, ExportLayoutNodesExtrasAndAccessors) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path glb = testing::TempDir("gltf_layout") / "world.glb";
  ExportGlb(world, pose, glb.string());
  const Json doc = GlbJson(glb);

  EXPECT_EQ(doc["asset"]["version"], "2.0");
  const Json& nodes = doc["nodes"];
  const Json& root = nodes[doc["scenes"][0]["nodes"][0].get<int>()];
  EXPECT_EQ(root["name"], "tofir_world");
  EXPECT_EQ(root["extras"]["seed"], "1234567890123");
  // Static objects and actors hang under the root; parts under their actor.
  std::map<std::string, Json> by_name;
  for (const Json& n : nodes) by_name[n["name"].get<std::string>()] = n;
  EXPECT_EQ(by_name["floor"]["extras"]["instance_id"], 1);
  EXPECT_EQ(by_name["floor"]["extras"]["material"], "rock");
  const Json& worker = by_name["worker_0"];
  EXPECT_EQ(worker["extras"]["actor_kind"], "person");
  EXPECT_EQ(worker["extras"]["instance_id"], kFirstActorInstance);
  ASSERT_EQ(worker["children"].size(), 5u);
  const Json& torso = nodes[worker["children"][0].get<int>()];
  EXPECT_EQ(torso["name"], "torso");
  EXPECT_EQ(torso["extras"]["actor"], "worker_0");
  EXPECT_EQ(torso["extras"]["part"], "torso");
  EXPECT_EQ(root["children"].size(), world.statics.size() + world.actors.size());

  // Materials carry every sensor property in extras.
  ASSERT_EQ(doc["materials"].size(), 5u);
  const Json& overalls = doc["materials"][3];
  EXPECT_EQ(overalls["name"], "overalls");
  EXPECT_EQ(overalls["extras"]["temperature_source"], "clothing");
  EXPECT_EQ(overalls["extras"]["insulation"], 0.6);
  EXPECT_EQ(overalls["extras"]["semantic_class"], "person");
  for (const char* key : {"reflectance_nir", "emissivity", "specularity_lwir", "temperature_K",
                          "offset_K", "variation_K", "insulation"}) {
    EXPECT_TRUE(overalls["extras"].contains(key)) << key;
  }
  // POSITION accessors have min/max; every primitive has POSITION + NORMAL + indices.
  for (const Json& mesh : doc["meshes"]) {
    const Json& p = mesh["primitives"][0];
    const Json& pos = doc["accessors"][p["attributes"]["POSITION"].get<int>()];
    EXPECT_EQ(pos["min"].size(), 3u);
    EXPECT_EQ(pos["max"].size(), 3u);
    EXPECT_TRUE(p["attributes"].contains("NORMAL"));
    EXPECT_TRUE(p.contains("indices"));
  }
}

TEST(GltfIo, ExportIsAtomicAndBounded) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path dir = testing::TempDir("gltf_bounded");
  const fs::path glb = dir / "world.glb";
  WriteBytes(glb, "previous content");
  GltfExportOptions small;
  small.max_file_bytes = 4096;
  try {
    ExportGlb(world, pose, glb.string(), small);
    ADD_FAILURE() << "export beyond the size limit succeeded";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 4096 bytes"), std::string::npos) << e.what();
  }
  // Nothing was replaced and no temporary file is left behind.
  EXPECT_EQ(ReadText(glb), "previous content");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);

  // Into a folder that does not exist yet; a pose that does not fit the world is refused.
  ExportGlb(world, pose, (dir / "sub" / "w.glb").string());
  EXPECT_TRUE(fs::exists(dir / "sub" / "w.glb"));
  WorldPose wrong = pose;
  wrong.X_WP[0].pop_back();
  EXPECT_THROW(ExportGlb(world, wrong, (dir / "x.glb").string()), core::Error);
}

TEST(GltfIo, ExportRejectsBadMeshes) {
  World w;
  w.materials.Add(Material{});
  TriangleMesh bad = MakeBox(Vec3(1, 1, 1));
  bad.triangles[3][1] = 99;
  w.statics.push_back({"bad_box", bad, 0, 1});
  const fs::path dir = testing::TempDir("gltf_bad_mesh");
  try {
    ExportGlb(w, WorldPose{}, (dir / "w.glb").string());
    ADD_FAILURE() << "export of an index out of range succeeded";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'bad_box': triangle 3 uses vertex 99 of 24"),
              std::string::npos)
        << e.what();
  }
  w.statics[0].mesh = MakeBox(Vec3(1, 1, 1));
  w.statics[0].mesh.vertices[2].x() = std::nanf("");
  EXPECT_THROW(ExportGlb(w, WorldPose{}, (dir / "w.glb").string()), core::Error);
  w.statics[0].mesh = MakeBox(Vec3(1, 1, 1));
  w.statics[0].material = 3;
  EXPECT_THROW(ExportGlb(w, WorldPose{}, (dir / "w.glb").string()), core::Error);
}

// ---- Import: scene graph --------------------------------------------------------------------

TEST(GltfIo, ImportAppliesNodeTransforms) {
  // tests/data/gltf/nodes_trs.gltf: the triangle (0,0,0) (1,0,0) (0,1,0), once under
  // "parent" (translation 1,2,3) in "child" (rotation +90 deg about y, scale 2), once under
  // "mirrored" (x -> -x, translation 0,0,5). By hand, in glTF axes:
  //   child: scale, rotate (x,y,z) -> (z, y, -x), translate: (1,2,3) (1,2,1) (1,4,3)
  //   mirrored: (0,0,5) (-1,0,5) (0,1,5)
  // and in tofir axes (x, y, z) = (z_g, x_g, y_g).
  const std::string file = TOFIR_SOURCE_DIR "/tests/data/gltf/nodes_trs.gltf";
  MaterialLibrary lib;
  const ImportedProp prop = ImportGltfProp(file, &lib);
  ASSERT_EQ(prop.parts.size(), 2u);
  EXPECT_EQ(prop.parts[0].name, "child");
  EXPECT_EQ(prop.parts[1].name, "mirrored");
  const Vec3f want_child[3] = {{3, 1, 2}, {1, 1, 2}, {3, 1, 4}};
  const Vec3f want_mirrored[3] = {{5, 0, 0}, {5, -1, 0}, {5, 0, 1}};
  for (int i = 0; i < 3; ++i) {
    // The rotation's cos(90 deg) is 6e-17 in double, far below a float step.
    EXPECT_TRUE(prop.parts[0].mesh.vertices[i].isApprox(want_child[i], 1e-6f))
        << prop.parts[0].mesh.vertices[i].transpose();
    EXPECT_TRUE(prop.parts[1].mesh.vertices[i].isApprox(want_mirrored[i], 1e-6f))
        << prop.parts[1].mesh.vertices[i].transpose();
  }
  // Winding: the triangle faces +z in glTF; rotated about y it faces +x_g = +y in tofir. The
  // mirror turns the winding over, so the importer swaps it back: still faces +z_g = +x.
  auto normal = [](const TriangleMesh& m) {
    const auto& t = m.triangles[0];
    return ((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]))
        .normalized();
  };
  EXPECT_TRUE(normal(prop.parts[0].mesh).isApprox(Vec3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(normal(prop.parts[1].mesh).isApprox(Vec3f(1, 0, 0), 1e-6f));
  // The material's extras became a tofir Material (keys not given keep their defaults).
  const Material& m = lib[prop.parts[0].material];
  EXPECT_EQ(m.name, "warm_plate");
  EXPECT_EQ(m.reflectance_nir, 0.7);
  EXPECT_EQ(m.emissivity, 0.95);
  EXPECT_EQ(m.temperature_source, TemperatureSource::kFixed);
  EXPECT_EQ(m.temperature_K, 310.15);
  EXPECT_EQ(m.semantic_class, SemanticClass::kCalibrationTarget);
  EXPECT_EQ(m.insulation, Material{}.insulation);

  // Without the axis change the coordinates are the file's own.
  GltfImportOptions raw;
  raw.convert_axes = false;
  const ImportedProp as_is = ImportGltfProp(file, &lib, raw);
  EXPECT_TRUE(as_is.parts[0].mesh.vertices[1].isApprox(Vec3f(1, 2, 1), 1e-6f));
  EXPECT_TRUE(as_is.parts[1].mesh.vertices[1].isApprox(Vec3f(-1, 0, 5), 1e-6f));
}

TEST(GltfIo, MaterialsWithoutExtrasComeFromTheLibraryOrTheColour) {
  const fs::path dir = testing::TempDir("gltf_plain_material");
  MinimalGltf g(dir);
  g.doc["materials"] = Json::parse(R"([{"name": "rock"},
      {"name": "grey_plastic", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.2, 0.2, 1]}}])");
  g.doc["meshes"][0]["primitives"][0]["material"] = 0;
  g.doc["meshes"][0]["primitives"].push_back(g.doc["meshes"][0]["primitives"][0]);
  g.doc["meshes"][0]["primitives"][1]["material"] = 1;
  const fs::path file = g.Write();
  MaterialLibrary lib;
  Material rock = MakeMaterial("rock", 0.3, 0.93, TemperatureSource::kRock, SemanticClass::kRock);
  const int rock_id = lib.Add(rock);
  GltfImportOptions options;
  options.default_class = SemanticClass::kAccessory;
  const ImportedProp prop = ImportGltfProp(file.string(), &lib, options);
  ASSERT_EQ(prop.parts.size(), 2u);
  EXPECT_EQ(prop.parts[0].name, "tri.0");
  EXPECT_EQ(prop.parts[0].material, rock_id);
  const Material& plastic = lib[prop.parts[1].material];
  EXPECT_EQ(plastic.name, "grey_plastic");
  EXPECT_NEAR(plastic.reflectance_nir, 0.2, 1e-12);  // luminance of a grey
  EXPECT_EQ(plastic.semantic_class, SemanticClass::kAccessory);
}

TEST(GltfIo, ConflictingLibraryMaterialIsAnError) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path glb = testing::TempDir("gltf_conflict") / "world.glb";
  ExportGlb(world, pose, glb.string());
  MaterialLibrary lib;
  lib.Add(MakeMaterial("skin", 0.5, 0.98, TemperatureSource::kSkin, SemanticClass::kPerson));
  try {
    ImportGltfProp(glb.string(), &lib);
    ADD_FAILURE() << "a material differing from the library's was accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'skin': differs from the library material"),
              std::string::npos)
        << e.what();
  }
}

// ---- Import: rejected inputs ----------------------------------------------------------------

TEST(GltfIo, RejectsUrisOutsideTheAssetFolder) {
  const fs::path dir = testing::TempDir("gltf_uris");
  const fs::path assets = dir / "assets";
  fs::create_directories(assets);
  MinimalGltf g(assets);
  fs::copy_file(assets / "tri.bin", dir / "x.bin");  // exists, but outside

  g.doc["buffers"][0]["uri"] = "../x.bin";
  ExpectImportError(g.Write(),
                    "resolves to " + (dir / "x.bin").string() + ", outside the asset folder");
  g.doc["buffers"][0]["uri"] = "%2e%2e/x.bin";  // percent-encoded ".."
  ExpectImportError(g.Write(), "outside the asset folder");
  g.doc["buffers"][0]["uri"] = "/etc/passwd";
  ExpectImportError(g.Write(), "'/etc/passwd' is an absolute path");
  g.doc["buffers"][0]["uri"] = "file:///etc/passwd";
  ExpectImportError(g.Write(), "uses the scheme 'file:'");
  g.doc["buffers"][0]["uri"] = "https://example.com/tri.bin";
  ExpectImportError(g.Write(), "uses the scheme 'https:'");
  g.doc["buffers"][0]["uri"] = "data:text/html,hello";
  ExpectImportError(g.Write(), "unsupported data: URI");
  // A symlink inside the folder that points out of it.
  fs::create_symlink(dir / "x.bin", assets / "link.bin");
  g.doc["buffers"][0]["uri"] = "link.bin";
  ExpectImportError(g.Write(), "leads through a symlink to " + (dir / "x.bin").string());
  // Images obey the same rule (even though tofir never reads them).
  g.doc["buffers"][0]["uri"] = "tri.bin";
  g.doc["images"] = Json::parse(R"([{"uri": "../../secret.png"}])");
  ExpectImportError(g.Write(), "image 0: uri '../../secret.png' resolves to");
  g.doc.erase("images");

  // A wider asset root lets a prop in a sub-folder reach a sibling folder of its own root.
  fs::create_directories(assets / "props");
  fs::create_directories(assets / "buffers");
  fs::copy_file(assets / "tri.bin", assets / "buffers" / "tri.bin");
  g.doc["buffers"][0]["uri"] = "../buffers/tri.bin";
  WriteBytes(assets / "props" / "p.gltf", g.doc.dump());
  ExpectImportError(assets / "props" / "p.gltf", "outside the asset folder");
  GltfImportOptions wide;
  wide.asset_root = assets.string();
  MaterialLibrary lib;
  EXPECT_EQ(ImportGltfProp((assets / "props" / "p.gltf").string(), &lib, wide).TriangleCount(), 1u);
  // ... but the file itself must lie inside the root.
  wide.asset_root = (assets / "buffers").string();
  ExpectImportError(assets / "props" / "p.gltf", "file lies outside the asset folder", wide);
}

TEST(GltfIo, RejectsMissingAndMismatchedBuffers) {
  const fs::path dir = testing::TempDir("gltf_buffers");
  MinimalGltf g(dir);
  g.doc["buffers"][0]["uri"] = "missing.bin";
  ExpectImportError(g.Write(), "buffer 0: file not found: " + (dir / "missing.bin").string());
  g.doc["buffers"][0]["uri"] = "tri.bin";
  g.doc["buffers"][0]["byteLength"] = 48;
  ExpectImportError(g.Write(), "tri.bin has 44 bytes, byteLength says 48");
  g.doc["buffers"][0]["byteLength"] = 44;
  g.doc["bufferViews"][1]["byteOffset"] = 40;
  ExpectImportError(g.Write(), "bufferView 1: bytes [40, 46) lie outside buffer 0 (44 bytes)");
  g.doc["bufferViews"][1]["byteOffset"] = 36;
  g.doc["buffers"][0].erase("uri");
  ExpectImportError(g.Write(), "buffer 0 has no uri");
}

TEST(GltfIo, RejectsIndicesAndAccessorsOutOfRange) {
  const fs::path dir = testing::TempDir("gltf_ranges");
  MinimalGltf g(dir);
  // Index 7 of 3 vertices: rewrite the index buffer.
  std::string bin = ReadText(dir / "tri.bin");
  const uint16_t bad[3] = {0, 7, 2};
  std::memcpy(bin.data() + 36, bad, sizeof(bad));
  WriteBytes(dir / "bad_index.bin", bin);
  g.doc["buffers"][0]["uri"] = "bad_index.bin";
  ExpectImportError(g.Write(), "index 7 at position 1 is out of range (3 vertices)");
  g.doc["buffers"][0]["uri"] = "tri.bin";

  // A huge count is refused before anything is read or allocated.
  g.doc["accessors"][0]["count"] = uint64_t{1} << 40;
  ExpectImportError(g.Write(), "accessor 0: count 1099511627776 exceeds the limit of 16777216");
  // A count within the limit that runs past its bufferView.
  g.doc["accessors"][0]["count"] = 1000;
  ExpectImportError(g.Write(), "needs 12000 bytes of bufferView 0, which has 36");
  g.doc["accessors"][0]["count"] = 3;
  g.doc["accessors"][0]["componentType"] = 5123;
  ExpectImportError(g.Write(), "POSITION must hold floats");
  g.doc["accessors"][0]["componentType"] = 5126;
  g.doc["meshes"][0]["primitives"][0]["indices"] = 9;
  ExpectImportError(g.Write(), "indices accessor out of bounds");
}

TEST(GltfIo, RejectsNonTriangleModesAndUnsupportedFeatures) {
  const fs::path dir = testing::TempDir("gltf_modes");
  MinimalGltf g(dir);
  g.doc["meshes"][0]["primitives"][0]["mode"] = 1;
  ExpectImportError(g.Write(), "primitive 0: mode 1 (LINES) is not supported; only TRIANGLES (4)");
  g.doc["meshes"][0]["primitives"][0]["mode"] = 5;
  ExpectImportError(g.Write(), "mode 5 (TRIANGLE_STRIP) is not supported");
  g.doc["meshes"][0]["primitives"][0].erase("mode");
  g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  ExpectImportError(g.Write(), "requires extension \"KHR_draco_mesh_compression\"");
  g.doc.erase("extensionsRequired");
  g.doc.erase("extensionsUsed");
  g.doc["nodes"][0]["children"] = {0};  // a node that is its own child
  ExpectImportError(g.Write(), "node 0 is reached twice");
  g.doc["nodes"][0].erase("children");
  g.doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
  ExpectImportError(g.Write(), "rotation is not a unit quaternion");
  g.doc["nodes"][0].erase("rotation");
  g.doc["materials"] = Json::parse(R"([{"name": "hot", "extras": {"emissivity": 1.5}}])");
  g.doc["meshes"][0]["primitives"][0]["material"] = 0;
  ExpectImportError(g.Write(), "material 0 'hot': extras.emissivity must be a number in [0");
  g.doc["materials"][0]["extras"] = Json::parse(R"({"semantic_class": "dragon"})");
  ExpectImportError(g.Write(), "extras.semantic_class must be one of none, rock");
}

TEST(GltfIo, RejectsTruncatedAndForeignFiles) {
  const fs::path dir = testing::TempDir("gltf_truncated");
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path glb = dir / "world.glb";
  ExportGlb(world, pose, glb.string());
  const std::string bytes = ReadText(glb);

  WriteBytes(dir / "half.glb", bytes.substr(0, bytes.size() / 2));
  ExpectImportError(dir / "half.glb", "truncated GLB: the header says");
  WriteBytes(dir / "header.glb", bytes.substr(0, 14));
  ExpectImportError(dir / "header.glb", "truncated GLB: 14 bytes");
  WriteBytes(dir / "empty.glb", "");
  ExpectImportError(dir / "empty.glb", "not a glTF file");
  WriteBytes(dir / "notes.gltf", "these are not the droids you are looking for\n");
  ExpectImportError(dir / "notes.gltf", "not a glTF file (neither the GLB magic");
  WriteBytes(dir / "image.glb", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(64, '\0'));
  ExpectImportError(dir / "image.glb", "not a glTF file");
  WriteBytes(dir / "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [");
  ExpectImportError(dir / "broken.gltf", "invalid JSON: parse error at line 1");
  WriteBytes(dir / "deep.gltf", "{\"extras\": " + std::string(200, '[') + std::string(200, ']') +
                                    ", \"asset\": {\"version\": \"2.0\"}}");
  ExpectImportError(dir / "deep.gltf", "JSON nested deeper than 64");
  // A number beyond double (nlohmann's out_of_range.406) is bad input, not an escaping exception.
  WriteBytes(dir / "huge_number.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 1e400}");
  ExpectImportError(dir / "huge_number.gltf", "invalid JSON: number overflow parsing '1e400'");
  ExpectImportError(dir / "absent.glb", "file not found");
  ExpectImportError(dir, "not a regular file");
}

TEST(GltfIo, LimitsAreConfigurable) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path dir = testing::TempDir("gltf_limits");
  const fs::path glb = dir / "world.glb";
  ExportGlb(world, pose, glb.string());
  GltfImportOptions options;
  options.limits.max_file_bytes = 1000;
  ExpectImportError(glb, "more than the limit of 1000", options);
  options = {};
  options.limits.max_buffer_bytes = 1000;
  ExpectImportError(glb, "buffer 0: byteLength", options);
  options = {};
  options.limits.max_triangles = 100;
  ExpectImportError(glb, "more than the limit of 100 triangles", options);
  options = {};
  options.limits.max_accessor_count = 10;
  ExpectImportError(glb, "exceeds the limit of 10", options);
}

TEST(GltfIo, CorruptedFilesNeverCrash) {
  // Every prefix and many single-byte corruptions of a small .glb either import or fail with
  // core::Error: never a crash, hang or another exception type.
  World w;
  w.materials.Add(Material{});
  w.statics.push_back({"box", MakeBox(Vec3(1, 2, 3)), 0, 1});
  const fs::path dir = testing::TempDir("gltf_corrupt");
  ExportGlb(w, WorldPose{}, (dir / "box.glb").string());
  const std::string good = ReadText(dir / "box.glb");
  const fs::path bad = dir / "bad.glb";
  int failures = 0;
  auto attempt = [&](const std::string& bytes) {
    WriteBytes(bad, bytes);
    MaterialLibrary lib;
    try {
      ImportGltfProp(bad.string(), &lib);
    } catch (const core::Error&) {
      ++failures;
    }
  };
  for (std::size_t n = 0; n < good.size(); n += 7) attempt(good.substr(0, n));
  uint64_t state = 12345;  // a fixed LCG: the same corruptions on every run
  for (int i = 0; i < 400; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::string bytes = good;
    bytes[(state >> 33) % bytes.size()] = static_cast<char>(state >> 13);
    attempt(bytes);
  }
  EXPECT_GT(failures, 0);
}

// ---- The Khronos validator ------------------------------------------------------------------

// Runs tests/tools/validate_gltf.js on `file` and returns its exit status, with the report
// in *report; fails the test (it does not skip it) when node or the validator is missing.
int RunValidator(const fs::path& file, Json* report) {
  std::string out;
  if (testing::RunCommand("command -v node", &out) != 0) {
    ADD_FAILURE() << "node (Node.js) is not installed; run scripts/install-deps.sh";
    return -1;
  }
  const char* env = std::getenv("TOFIR_GLTF_VALIDATOR");
  const fs::path validator =
      env != nullptr
          ? fs::path(env)
          : fs::path(TOFIR_SOURCE_DIR) / ".tools/gltf-validator/node_modules/gltf-validator";
  if (!fs::exists(validator / "package.json")) {
    ADD_FAILURE() << "the Khronos glTF validator is missing (" << validator.string()
                  << "); run scripts/install-deps.sh";
    return -1;
  }
  const int rc = testing::RunCommand(
      "node " TOFIR_SOURCE_DIR "/tests/tools/validate_gltf.js '" + file.string() + "'", &out);
  // The report is the JSON on stdout; a summary line on stderr may follow it.
  const std::size_t begin = out.find('{'), end = out.rfind('}');
  *report = begin == std::string::npos
                ? Json()
                : Json::parse(out.substr(begin, end - begin + 1), nullptr, false);
  if (!report->is_object()) ADD_FAILURE() << "no report from the validator:\n" << out;
  return rc;
}

void ExpectValidGltf(const fs::path& file) {
  Json report;
  const int rc = RunValidator(file, &report);
  if (rc < 0 || !report.is_object()) return;
  EXPECT_EQ(rc, 0) << report.dump(2);
  EXPECT_EQ(report["issues"]["numErrors"], 0) << report["issues"].dump(2);
  EXPECT_EQ(report["issues"]["numWarnings"], 0) << report["issues"].dump(2);
}

TEST(GltfValidator, ExportedWorldHasNoErrors) {
  WorldPose pose;
  const World world = MakeTestWorld(&pose);
  const fs::path glb = testing::TempDir("gltf_validator") / "world.glb";
  ExportGlb(world, pose, glb.string());
  ExpectValidGltf(glb);
}

TEST(GltfValidator, ReportsErrorsItFinds) {
  // The harness must not pass vacuously: a POSITION max that disagrees with the data is an
  // error (ACCESSOR_MAX_MISMATCH), and the script then exits 1.
  Json doc = Json::parse(ReadText(TOFIR_SOURCE_DIR "/tests/data/gltf/nodes_trs.gltf"));
  doc["accessors"][0]["max"] = {2, 1, 0};
  const fs::path file = testing::TempDir("gltf_validator_bad") / "bad.gltf";
  WriteBytes(file, doc.dump());
  Json report;
  const int rc = RunValidator(file, &report);
  if (rc < 0 || !report.is_object()) return;
  EXPECT_EQ(rc, 1);
  EXPECT_GE(report["issues"]["numErrors"].get<int>(), 1);
  EXPECT_NE(report["issues"].dump().find("ACCESSOR_MAX_MISMATCH"), std::string::npos)
      << report["issues"].dump(2);
}

TEST(GltfValidator, HandWrittenTestFileAndPropsHaveNoErrors) {
  ExpectValidGltf(TOFIR_SOURCE_DIR "/tests/data/gltf/nodes_trs.gltf");
  for (const testing::GltfProp& prop : testing::AllGltfProps()) {
    ExpectValidGltf(fs::path(TOFIR_SOURCE_DIR) / "assets/props" / prop.file_name);
  }
}

// ---- Props in assets/props/ -----------------------------------------------------------------

TEST(GltfProps, CheckedInPropsMatchTheirGenerator) {
  // The files must be what tofir_make_gltf_props writes today (docs/gltf.md): compared after
  // import, to float precision, so that a libm difference in the last bit does not matter.
  const fs::path dir = testing::TempDir("gltf_props");
  for (const testing::GltfProp& prop : testing::AllGltfProps()) {
    SCOPED_TRACE(prop.file_name);
    const fs::path fresh = dir / prop.file_name;
    ExportGlb(prop.world, WorldPose{}, fresh.string());
    const fs::path shipped = fs::path(TOFIR_SOURCE_DIR) / "assets/props" / prop.file_name;
    ASSERT_TRUE(fs::exists(shipped))
        << "missing; regenerate with: build/tests/tofir_make_gltf_props assets/props";
    MaterialLibrary lib_a, lib_b;
    const ImportedProp a = ImportGltfProp(fresh.string(), &lib_a);
    const ImportedProp b = ImportGltfProp(shipped.string(), &lib_b);
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      EXPECT_EQ(a.parts[i].name, b.parts[i].name);
      ASSERT_EQ(a.parts[i].mesh.vertices.size(), b.parts[i].mesh.vertices.size());
      EXPECT_EQ(a.parts[i].mesh.triangles, b.parts[i].mesh.triangles);
      for (std::size_t v = 0; v < a.parts[i].mesh.vertices.size(); ++v) {
        EXPECT_TRUE(a.parts[i].mesh.vertices[v].isApprox(b.parts[i].mesh.vertices[v], 1e-6f));
      }
      ExpectSameMaterial(lib_a[a.parts[i].material], lib_b[b.parts[i].material]);
    }
    // A prop stands on the floor (z = 0) and carries sensor extras.
    EXPECT_NEAR(b.ComputeBounds().lo.z(), 0.0, 1e-6);
    EXPECT_GE(lib_b.size(), 2);
  }
}

}  // namespace
}  // namespace tofir::scenes
