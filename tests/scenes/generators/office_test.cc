// The office generator: the desks count is honoured, the room's planes are where the scenario
// documentation says, hot and warm things carry hot and warm materials, determinism.
#include "scenes/generators/office.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/math.h"
#include "scenes/world/material.h"
#include "tests/scenes/scene_test_util.h"

namespace tofir::scenes {
namespace {

using testing::CountPrefix;
using testing::FindStatic;
using testing::HashStatics;

World Generate(const OfficeConfig& c, uint64_t seed) {
  World w;
  w.materials = MaterialLibrary::Default();
  GenerateOffice(c, seed, &w);
  return w;
}

OfficeConfig Office(int desks) {
  OfficeConfig c;
  c.size_m = core::Vec3(16, 10, 3);
  c.desks = desks;
  return c;
}

TEST(OfficeConfig, ReaderDefaultsAndRanges) {
  const OfficeConfig c =
      ReadConfig<OfficeConfig>(core::ConfigNode::LoadString("desks: 4\n", "o.yaml"));
  EXPECT_EQ(c.desks, 4);
  EXPECT_EQ(c.size_m, core::Vec3(16, 10, 3));
  try {
    ReadConfig<OfficeConfig>(core::ConfigNode::LoadString("size_m: [10, 8, 12]\n", "o.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "o.yaml:1:9: size_m must be [x, y, height] with x, y in [2, 200] and height in "
              "[2, 10], got [10, 8, 12]");
  }
  try {
    ReadConfig<OfficeConfig>(core::ConfigNode::LoadString("desks: 201\n", "o.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()), "o.yaml:1:8: desks must be an integer in [0, 200], got 201");
  }
}

core::Vec3 Centre(const StaticObject& s) {
  const Bounds b = s.mesh.ComputeBounds();
  return 0.5 * (b.lo + b.hi);
}

TEST(Office, HonoursTheDesksCount) {
  for (int desks : {0, 1, 6, 9, 10}) {
    const World w = Generate(Office(desks), 3);
    EXPECT_EQ(CountPrefix(w, "desk_"), desks) << desks;
    EXPECT_EQ(CountPrefix(w, "chair_"), desks) << desks;
    EXPECT_EQ(CountPrefix(w, "monitor_"), desks) << desks;
    EXPECT_EQ(CountPrefix(w, "pc_"), desks) << desks;
  }
}

TEST(Office, TooManyDesksIsALocatedError) {
  OfficeConfig c = Office(11);  // 16 x 10 m holds at most 2 rows x 5 columns
  c.where = core::Location{"office.yaml", 9, 3};
  try {
    Generate(c, 1);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().line, 9);
    EXPECT_NE(std::string(e.what()).find("at most 10 fit"), std::string::npos) << e.what();
  }
}

// The documented layout: desks in two rows at y = +-1.9 m, four metres apart from x = 2 m
// when six fit, chairs at y = +-2.6 m (where the office scenario seats its people).
TEST(Office, DeskLayoutMatchesTheDocumentedRows) {
  const World w = Generate(Office(6), 3);
  const double xs[3] = {2, 6, 10};
  for (int k = 0; k < 6; ++k) {
    char desk[16], chair[16];
    std::snprintf(desk, sizeof(desk), "desk_%02d", k);
    std::snprintf(chair, sizeof(chair), "chair_%02d", k);
    const double side = k % 2 == 0 ? 1 : -1;
    const core::Vec3 d = Centre(*FindStatic(w, desk));
    // Jitter: 3 cm and 2 degrees on a 1.6 m desk (5.6 cm at its ends).
    EXPECT_NEAR(d.x(), xs[k / 2], 0.1) << desk;
    EXPECT_NEAR(d.y(), side * 1.9, 0.1) << desk;
    const StaticObject* c = FindStatic(w, chair);
    const Bounds cb = c->mesh.ComputeBounds();
    EXPECT_NEAR(0.5 * (cb.lo.x() + cb.hi.x()), xs[k / 2], 0.15) << chair;
    EXPECT_GT(side * 0.5 * (cb.lo.y() + cb.hi.y()), 2.3) << chair;
    EXPECT_NEAR(cb.hi.z(), 0.99, 0.02) << chair;  // back top
  }
}

TEST(Office, RoomPlanesFloorCeilingAndWalls) {
  const OfficeConfig c = Office(6);
  const World w = Generate(c, 3);
  const double hy = 0.5 * c.size_m.y();
  EXPECT_NEAR(FindStatic(w, "floor")->mesh.ComputeBounds().hi.z(), 0, 1e-6);
  EXPECT_NEAR(FindStatic(w, "ceiling")->mesh.ComputeBounds().lo.z(), c.size_m.z(), 1e-6);
  EXPECT_NEAR(FindStatic(w, "wall_west")->mesh.ComputeBounds().hi.x(), 0, 1e-6);
  EXPECT_NEAR(FindStatic(w, "wall_east")->mesh.ComputeBounds().lo.x(), c.size_m.x(), 1e-6);
  EXPECT_NEAR(FindStatic(w, "wall_north")->mesh.ComputeBounds().lo.y(), hy, 1e-6);
  EXPECT_NEAR(FindStatic(w, "wall_corridor")->mesh.ComputeBounds().hi.y(), -hy, 1e-6);
  // Everything inside the shell.
  const Bounds all = w.ComputeBounds();
  EXPECT_GE(all.lo.x(), -0.2 - 1e-6);
  EXPECT_LE(all.hi.x(), c.size_m.x() + 0.2 + 1e-6);
  EXPECT_GE(all.lo.z(), -0.05 - 1e-6);
  EXPECT_LE(all.hi.z(), c.size_m.z() + 0.05 + 1e-6);
}

TEST(Office, HotAndWarmThings) {
  const World w = Generate(Office(4), 3);
  auto material = [&](const std::string& name) -> const Material& {
    const StaticObject* s = FindStatic(w, name);
    EXPECT_NE(s, nullptr) << name;
    return w.materials[s->material];
  };
  EXPECT_EQ(material("coffee_machine").temperature_source, TemperatureSource::kFixed);
  EXPECT_GT(material("coffee_machine").temperature_K, core::CelsiusToKelvin(50));
  EXPECT_GT(material("radiator_00").temperature_K, core::CelsiusToKelvin(45));
  EXPECT_EQ(material("radiator_00").semantic_class, SemanticClass::kHeater);
  EXPECT_GT(material("monitor_00").offset_K, 0);
  EXPECT_EQ(material("monitor_00").semantic_class, SemanticClass::kElectronics);
  EXPECT_GT(material("pc_03").offset_K, 0);
  EXPECT_EQ(material("window_00").semantic_class, SemanticClass::kWindow);
  EXPECT_EQ(material("door_00").semantic_class, SemanticClass::kDoor);
  EXPECT_EQ(material("plant_00").semantic_class, SemanticClass::kPlant);
  EXPECT_EQ(material("ceiling_light_00").semantic_class, SemanticClass::kLamp);
  EXPECT_EQ(material("shelf_00").semantic_class, SemanticClass::kFurniture);
  // Radiators stand under windows.
  const Bounds window = FindStatic(w, "window_00")->mesh.ComputeBounds();
  const Bounds radiator = FindStatic(w, "radiator_00")->mesh.ComputeBounds();
  EXPECT_LT(radiator.hi.z(), window.lo.z());
  EXPECT_GT(radiator.lo.x(), window.lo.x());
  EXPECT_LT(radiator.hi.x(), window.hi.x());
}

TEST(Office, DeterministicAndSeedDependent) {
  const World a = Generate(Office(6), 9), b = Generate(Office(6), 9), c = Generate(Office(6), 10);
  EXPECT_EQ(HashStatics(a), HashStatics(b));
  EXPECT_NE(HashStatics(a), HashStatics(c));
  std::set<uint16_t> ids;
  for (const StaticObject& s : a.statics) {
    EXPECT_TRUE(testing::MeshValid(s.mesh)) << s.name;
    EXPECT_GE(s.instance_id, 1);
    EXPECT_LE(s.instance_id, 999);
    ids.insert(s.instance_id);
  }
  EXPECT_GT(ids.size(), 40u);
}

TEST(Office, SmallRoomWithoutKitchen) {
  OfficeConfig c = Office(1);
  c.size_m = core::Vec3(5, 4, 2.5);
  const World w = Generate(c, 1);
  EXPECT_EQ(FindStatic(w, "wall_kitchen"), nullptr);
  EXPECT_EQ(CountPrefix(w, "desk_"), 1);
  // The smallest room the scenario reader accepts, without desks.
  c.size_m = core::Vec3(2, 2, 2);
  c.desks = 0;
  for (const StaticObject& s : Generate(c, 1).statics) {
    EXPECT_TRUE(testing::MeshValid(s.mesh)) << s.name;
  }
  c.desks = 1;
  EXPECT_THROW(Generate(c, 1), core::Error);
  c.size_m = core::Vec3(1.5, 4, 2.5);
  EXPECT_THROW(Generate(c, 1), core::Error);
}

}  // namespace
}  // namespace tofir::scenes
