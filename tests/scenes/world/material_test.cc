// The material library: the shipped assets/materials.yaml has the docs/references.md values, and
// malformed libraries fail with file:line:col and a useful message.
#include "scenes/world/material.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/math.h"

namespace tofir::scenes {
namespace {

const Material& Get(const MaterialLibrary& lib, const std::string& name) {
  return lib[lib.Id(name)];
}

TEST(MaterialLibrary, DefaultHasTheNamedMaterials) {
  const MaterialLibrary& lib = MaterialLibrary::Default();
  for (const char* name : {"rock",
                           "shotcrete",
                           "concrete",
                           "wet_floor",
                           "mud",
                           "puddle_water",
                           "steel_support",
                           "rusted_steel",
                           "timber",
                           "polished_aluminium",
                           "galvanised_duct",
                           "rubber_cable",
                           "pvc_pipe",
                           "lamp_glass",
                           "skin",
                           "hair",
                           "overalls",
                           "reflective_vest",
                           "office_wear",
                           "coat",
                           "hard_hat_plastic",
                           "cap_lamp",
                           "tripod_aluminium",
                           "toolbox",
                           "vehicle_paint",
                           "engine",
                           "exhaust",
                           "tyre_rubber",
                           "wall_paint",
                           "carpet",
                           "desk_laminate",
                           "desk_wood",
                           "chair",
                           "monitor",
                           "pc_case",
                           "radiator",
                           "window_glass",
                           "door",
                           "shelf",
                           "plant_leaves",
                           "coffee_machine",
                           "ceiling_light",
                           "muck",
                           "machine_engine"}) {
    EXPECT_GE(lib.Find(name), 0) << name;
  }
  for (const Material& m : lib.all()) {
    EXPECT_GE(m.reflectance_nir, 0.0) << m.name;
    EXPECT_LE(m.reflectance_nir, 1.0) << m.name;
    EXPECT_GE(m.emissivity, 0.0) << m.name;
    EXPECT_LE(m.emissivity, 1.0) << m.name;
    EXPECT_NE(m.semantic_class, SemanticClass::kNone) << m.name;
  }
}

// The reference emissivities quoted in docs/architecture.md.
TEST(MaterialLibrary, DefaultFollowsDesignReferenceValues) {
  const MaterialLibrary& lib = MaterialLibrary::Default();
  EXPECT_DOUBLE_EQ(Get(lib, "skin").emissivity, 0.98);
  EXPECT_EQ(Get(lib, "skin").temperature_source, TemperatureSource::kSkin);
  EXPECT_EQ(Get(lib, "skin").semantic_class, SemanticClass::kPerson);
  EXPECT_NEAR(Get(lib, "overalls").emissivity, 0.90, 1e-12);
  EXPECT_EQ(Get(lib, "overalls").temperature_source, TemperatureSource::kClothing);
  EXPECT_DOUBLE_EQ(Get(lib, "concrete").emissivity, 0.92);
  EXPECT_GE(Get(lib, "rock").emissivity, 0.90);
  EXPECT_LE(Get(lib, "rock").emissivity, 0.97);
  EXPECT_EQ(Get(lib, "rock").temperature_source, TemperatureSource::kRock);
  EXPECT_GE(Get(lib, "polished_aluminium").emissivity, 0.05);
  EXPECT_LE(Get(lib, "polished_aluminium").emissivity, 0.09);
  EXPECT_GE(Get(lib, "rusted_steel").emissivity, 0.7);
  EXPECT_LE(Get(lib, "rusted_steel").emissivity, 0.95);
  EXPECT_DOUBLE_EQ(Get(lib, "window_glass").emissivity, 0.97);
  EXPECT_DOUBLE_EQ(Get(lib, "window_glass").specularity_lwir, 1.0);
  EXPECT_DOUBLE_EQ(Get(lib, "puddle_water").emissivity, 0.96);
  EXPECT_DOUBLE_EQ(Get(lib, "vehicle_paint").emissivity, 0.94);
  // Hot things are fixed and hot; warm electronics sit above air temperature.
  for (const char* hot : {"engine", "exhaust", "lamp_glass", "radiator", "coffee_machine"}) {
    EXPECT_EQ(Get(lib, hot).temperature_source, TemperatureSource::kFixed) << hot;
    EXPECT_GT(Get(lib, hot).temperature_K, core::CelsiusToKelvin(45)) << hot;
  }
  EXPECT_GT(Get(lib, "monitor").offset_K, 0);
  EXPECT_GT(Get(lib, "pc_case").offset_K, 0);
  // A coat insulates better than office wear: closer to the air temperature.
  EXPECT_GT(Get(lib, "coat").insulation, Get(lib, "office_wear").insulation);
  EXPECT_EQ(Get(lib, "machine_engine").semantic_class, SemanticClass::kMachine);
  EXPECT_EQ(Get(lib, "engine").semantic_class, SemanticClass::kVehicle);
}

TEST(MaterialLibrary, IdListsKnownNamesAndAddReplaces) {
  MaterialLibrary lib = MaterialLibrary::LoadString(
      "materials:\n"
      "  - {name: a, class: rock, reflectance_nir: 0.3, emissivity: 0.9, temperature: rock}\n"
      "  - {name: b, class: person, reflectance_nir: 0.5, emissivity: 0.98, temperature: skin}\n",
      "lib.yaml");
  ASSERT_EQ(lib.size(), 2);
  EXPECT_EQ(lib.Id("b"), 1);
  EXPECT_EQ(lib.Find("c"), -1);
  try {
    lib.Id("bb");
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown material 'bb'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("known: a b"), std::string::npos) << e.what();
  }
  Material m = lib[0];
  m.emissivity = 0.5;
  EXPECT_EQ(lib.Add(m), 0);
  EXPECT_DOUBLE_EQ(lib[0].emissivity, 0.5);
  m.name = "c";
  EXPECT_EQ(lib.Add(m), 2);
}

TEST(MaterialLibrary, FixedTemperatureInCelsiusAndClothingInsulation) {
  MaterialLibrary lib = MaterialLibrary::LoadString(
      "materials:\n"
      "  - name: plate\n"
      "    class: other\n"
      "    reflectance_nir: 0.5\n"
      "    emissivity: 1.0\n"
      "    temperature: fixed\n"
      "    temperature_c: 37\n"
      "  - name: jacket\n"
      "    class: person\n"
      "    reflectance_nir: 0.4\n"
      "    emissivity: 0.9\n"
      "    specularity_lwir: 0.1\n"
      "    temperature: clothing\n"
      "    insulation: 0.7\n"
      "    offset_K: -0.5\n"
      "    variation_K: 0.2\n",
      "lib.yaml");
  EXPECT_DOUBLE_EQ(lib[0].temperature_K, 310.15);
  EXPECT_EQ(lib[0].temperature_source, TemperatureSource::kFixed);
  EXPECT_EQ(lib[1].temperature_source, TemperatureSource::kClothing);
  EXPECT_DOUBLE_EQ(lib[1].insulation, 0.7);
  EXPECT_DOUBLE_EQ(lib[1].offset_K, -0.5);
  EXPECT_DOUBLE_EQ(lib[1].variation_K, 0.2);
  EXPECT_DOUBLE_EQ(lib[1].specularity_lwir, 0.1);
}

TEST(SemanticClass, NamesRoundTrip) {
  for (const std::string& name : SemanticClassNames()) {
    SemanticClass c;
    ASSERT_TRUE(ParseSemanticClass(name, &c)) << name;
    EXPECT_EQ(SemanticClassName(c), name);
  }
  SemanticClass c;
  EXPECT_FALSE(ParseSemanticClass("persons", &c));
  EXPECT_STREQ(SemanticClassName(SemanticClass::kPerson), "person");
  EXPECT_EQ(static_cast<int>(SemanticClass::kPerson), 8);
}

// A malformed library: the expected line, column and a fragment of the message.
struct BadCase {
  const char* name;
  const char* yaml;
  int line;
  int column;
  const char* fragment;
};

class BadMaterials : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadMaterials, FailsWithLocation) {
  const BadCase& c = GetParam();
  try {
    MaterialLibrary::LoadString(c.yaml, "bad.yaml");
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().line, c.line) << e.what();
    EXPECT_EQ(e.where().column, c.column) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMaterials,
    ::testing::Values(BadCase{"unknown_key",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    emisivity: 0.9\n"
                              "    temperature: rock\n",
                              5, 5, "(did you mean 'emissivity'?)"},
                      BadCase{"emissivity_out_of_range",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    emissivity: 1.2\n"
                              "    temperature: rock\n",
                              5, 17, "materials[0].emissivity must be in [0, 1], got 1.2"},
                      BadCase{"unknown_class",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rocks\n"
                              "    reflectance_nir: 0.3\n"
                              "    emissivity: 0.9\n"
                              "    temperature: rock\n",
                              3, 12, "(did you mean 'rock'?)"},
                      BadCase{"unknown_temperature_source",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    emissivity: 0.9\n"
                              "    temperature: hot\n",
                              6, 18, "must be one of fixed | air | rock | skin | clothing"},
                      BadCase{"fixed_without_temperature",
                              "materials:\n"
                              "  - name: lamp\n"
                              "    class: lamp\n"
                              "    reflectance_nir: 0.8\n"
                              "    emissivity: 0.9\n"
                              "    temperature: fixed\n",
                              2, 5, "temperature_c is required with temperature: fixed"},
                      BadCase{"temperature_c_without_fixed",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    emissivity: 0.9\n"
                              "    temperature: air\n"
                              "    temperature_c: 20\n",
                              7, 20, "only allowed with temperature: fixed"},
                      BadCase{"insulation_without_clothing",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    emissivity: 0.9\n"
                              "    temperature: rock\n"
                              "    insulation: 0.5\n",
                              7, 17, "only allowed with temperature: clothing"},
                      BadCase{"duplicate_name",
                              "materials:\n"
                              "  - {name: a, class: rock, reflectance_nir: 0.3, emissivity: 0.9, "
                              "temperature: rock}\n"
                              "  - {name: a, class: rock, reflectance_nir: 0.3, emissivity: 0.9, "
                              "temperature: rock}\n",
                              3, 12, "'a' is given twice"},
                      BadCase{"missing_emissivity",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: 0.3\n"
                              "    temperature: rock\n",
                              2, 5, "materials[0].emissivity is required"},
                      BadCase{"not_a_number",
                              "materials:\n"
                              "  - name: rock\n"
                              "    class: rock\n"
                              "    reflectance_nir: dark\n"
                              "    emissivity: 0.9\n"
                              "    temperature: rock\n",
                              4, 22, "must be a number, got 'dark'"},
                      BadCase{"unknown_top_level_key",
                              "material:\n"
                              "  - {name: a}\n",
                              1, 1, "materials is required"},
                      BadCase{"yaml_syntax",
                              "materials:\n"
                              "  - name: [rock\n",
                              3, 1, "YAML syntax error"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace tofir::scenes
