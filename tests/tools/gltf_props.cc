#include "tests/tools/gltf_props.h"

#include "core/math.h"
#include "scenes/world/mesh.h"

namespace tofir::testing {

namespace {

using core::Vec3;
using scenes::Material;
using scenes::SemanticClass;
using scenes::TemperatureSource;
using scenes::TriangleMesh;

// Adds a static object made of `mesh` moved to the pose (translation, roll-pitch-yaw in deg).
void AddPiece(const std::string& name, TriangleMesh mesh, const Vec3& position_m,
              const Vec3& rpy_deg, int material, scenes::World* world) {
  mesh.Transform(core::MakeTransform(position_m, rpy_deg));
  scenes::StaticObject object;
  object.name = name;
  object.mesh = std::move(mesh);
  object.material = material;
  object.instance_id = static_cast<uint16_t>(world->statics.size() + 1);
  world->statics.push_back(std::move(object));
}

Material MakeMaterial(const std::string& name, double reflectance_nir, double emissivity,
                      SemanticClass semantic_class) {
  Material m;
  m.name = name;
  m.reflectance_nir = reflectance_nir;
  m.emissivity = emissivity;
  m.temperature_source = TemperatureSource::kAir;
  m.semantic_class = semantic_class;
  return m;
}

}  // namespace

GltfProp MakeToolboxProp() {
  GltfProp prop;
  prop.file_name = "toolbox.glb";
  scenes::World& w = prop.world;
  w.type = "prop";
  // Oil paint: LWIR emissivity 0.94 (docs/references.md); red pigments reflect strongly at 850 nm.
  const int paint =
      w.materials.Add(MakeMaterial("toolbox_red_paint", 0.55, 0.94, SemanticClass::kAccessory));
  // Bare, slightly worn steel: low emissivity, partly mirror-like in LWIR.
  Material steel = MakeMaterial("toolbox_bare_steel", 0.45, 0.3, SemanticClass::kAccessory);
  steel.specularity_lwir = 0.5;
  const int metal = w.materials.Add(steel);

  AddPiece("body", scenes::MakeBox(Vec3(0.50, 0.22, 0.20)), Vec3(0, 0, 0.10), Vec3::Zero(), paint,
           &w);
  AddPiece("lid", scenes::MakeBox(Vec3(0.51, 0.23, 0.04)), Vec3(0, 0, 0.22), Vec3::Zero(), paint,
           &w);
  for (int side : {-1, 1}) {
    const std::string s = side < 0 ? "_r" : "_l";
    AddPiece("handle_post" + s, scenes::MakeBox(Vec3(0.02, 0.02, 0.05)),
             Vec3(0.15 * side, 0, 0.265), Vec3::Zero(), metal, &w);
    AddPiece("latch" + s, scenes::MakeBox(Vec3(0.04, 0.01, 0.05)), Vec3(0.15 * side, -0.12, 0.20),
             Vec3::Zero(), metal, &w);
  }
  // The grip: a cylinder along x (the primitive runs along z, pitched by 90 deg).
  AddPiece("handle_grip", scenes::MakeCylinder(0.012, 0.32, 16), Vec3(0, 0, 0.29), Vec3(0, 90, 0),
           metal, &w);
  return prop;
}

GltfProp MakeDrillStandProp() {
  GltfProp prop;
  prop.file_name = "drill_stand.glb";
  scenes::World& w = prop.world;
  w.type = "prop";
  // Rusted steel: emissivity 0.7-0.95 (docs/references.md), dark in NIR.
  const int rusty = w.materials.Add(
      MakeMaterial("drill_stand_rusted_steel", 0.25, 0.85, SemanticClass::kMachine));
  // The running drill motor sits well above air temperature.
  Material motor = MakeMaterial("drill_stand_motor", 0.35, 0.92, SemanticClass::kMachine);
  motor.temperature_source = TemperatureSource::kFixed;
  motor.temperature_K = core::CelsiusToKelvin(45);
  motor.variation_K = 2;
  const int hot = w.materials.Add(motor);
  Material grip = MakeMaterial("drill_stand_rubber_grip", 0.08, 0.95, SemanticClass::kMachine);
  const int rubber = w.materials.Add(grip);

  AddPiece("base_plate", scenes::MakeBox(Vec3(0.60, 0.60, 0.03)), Vec3(0, 0, 0.015), Vec3::Zero(),
           rusty, &w);
  AddPiece("mast", scenes::MakeBox(Vec3(0.08, 0.08, 1.60)), Vec3(0, 0, 0.83), Vec3::Zero(), rusty,
           &w);
  // Two braces from the plate's back corners up into the mast, along (0.5, -+0.5, 0.707):
  // roll +-30 deg, pitch asin(1 / sqrt(3)) = 35.26 deg.
  for (int side : {-1, 1}) {
    AddPiece(side < 0 ? "brace_r" : "brace_l", scenes::MakeBox(Vec3(0.03, 0.03, 0.50)),
             Vec3(-0.155, 0.155 * side, 0.21), Vec3(30.0 * side, 35.26, 0), rusty, &w);
  }
  AddPiece("motor", scenes::MakeCylinder(0.09, 0.30, 24), Vec3(0.14, 0, 1.20), Vec3::Zero(), hot,
           &w);
  AddPiece("feed_handle", scenes::MakeCylinder(0.015, 0.40, 12), Vec3(0.06, 0, 1.00),
           Vec3(90, 0, 0), rubber, &w);
  return prop;
}

std::vector<GltfProp> AllGltfProps() { return {MakeToolboxProp(), MakeDrillStandProp()}; }

}  // namespace tofir::testing
