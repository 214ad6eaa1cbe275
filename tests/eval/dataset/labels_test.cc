#include "eval/dataset/labels.h"

#include <gtest/gtest.h>

#include "scenes/world/mesh.h"

namespace tofir::eval {
namespace {

// A 200 x 160 px camera with f = 200 px, centred.
core::SensorCalibration Camera200x160() {
  core::SensorCalibration sensor;
  sensor.intrinsics.width = 200;
  sensor.intrinsics.height = 160;
  sensor.intrinsics.fx = sensor.intrinsics.fy = 200;
  sensor.intrinsics.cx = 99.5;
  sensor.intrinsics.cy = 79.5;
  return sensor;
}

// A 1 m x 1 m square facing a camera at 5 m covers (f / 5)^2 square pixels: with f = 200 px,
// a 40 x 40 px square. Rasterisation at pixel centres is exact up to the boundary row/column,
// so the count is within 2 * 40 + 1 pixels of 1600.
TEST(Labels, UnoccludedPixelCountMatchesProjectedArea) {
  scenes::Actor actor;
  actor.parts.push_back({"board", scenes::MakePlane(1.0, 1.0), 0});
  // The plane faces +z of its frame; the camera (OpenCV frame) looks along +z from 5 m back.
  const std::vector<core::Transform> X_WP = {
      core::MakeTransform(core::Vec3(0, 0, 5), core::Vec3(0, 0, 0))};
  const core::SensorCalibration sensor = Camera200x160();
  const int count = UnoccludedPixelCount(actor, X_WP, sensor, core::Transform::Identity());
  EXPECT_NEAR(count, 1600, 81);
}

// The same square with its centre on the image's right border: half of it lies outside the
// image, yet the unoccluded count is still the whole projected area (the visible fraction's
// denominator counts what the border cuts off), and it leaves the canvas of one image width
// beyond the border only when moved farther.
TEST(Labels, UnoccludedPixelCountIncludesThePartOutsideTheImage) {
  scenes::Actor actor;
  actor.parts.push_back({"board", scenes::MakePlane(1.0, 1.0), 0});
  const core::SensorCalibration sensor = Camera200x160();
  // x = 2.5 m at z = 5 m projects to u = 99.5 + 200 * 0.5 = 199.5: the right border.
  const std::vector<core::Transform> on_border = {
      core::MakeTransform(core::Vec3(2.5, 0, 5), core::Vec3(0, 0, 0))};
  EXPECT_NEAR(UnoccludedPixelCount(actor, on_border, sensor, core::Transform::Identity()), 1600,
              81);
  // Wholly outside but within the canvas: still the full area.
  const std::vector<core::Transform> outside = {
      core::MakeTransform(core::Vec3(5.0, 0, 5), core::Vec3(0, 0, 0))};
  EXPECT_NEAR(UnoccludedPixelCount(actor, outside, sensor, core::Transform::Identity()), 1600, 81);
}

TEST(Labels, InstanceTableNamesEveryIdWithItsClass) {
  scenes::World world;
  scenes::Material rock, lamp, skin;
  rock.semantic_class = scenes::SemanticClass::kRock;
  lamp.semantic_class = scenes::SemanticClass::kLamp;
  skin.semantic_class = scenes::SemanticClass::kPerson;
  rock.name = "test_rock";
  lamp.name = "test_lamp";
  skin.name = "test_skin";
  const int rock_id = world.materials.Add(rock), lamp_id = world.materials.Add(lamp),
            skin_id = world.materials.Add(skin);
  world.statics.push_back({"wall", scenes::MakePlane(1, 1), rock_id, 1});
  // A lamp: housing and glass share instance 2; most of its triangles are lamp.
  world.statics.push_back({"lamp_0", scenes::MakeBox(core::Vec3(1, 1, 1)), lamp_id, 2});
  world.statics.push_back({"lamp_0_glass", scenes::MakePlane(1, 1), rock_id, 2});
  scenes::Actor person;
  person.name = "alice";
  person.instance_id = 1000;
  person.parts.push_back({"torso", scenes::MakeBox(core::Vec3(1, 1, 1)), skin_id});
  world.actors.push_back(person);
  const nlohmann::json table = InstanceTable(world);
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[0], nlohmann::json({{"instance_id", 1},
                                      {"name", "wall"},
                                      {"kind", "static"},
                                      {"class", "rock"},
                                      {"class_id", 1}}));
  EXPECT_EQ(table[1]["name"], "lamp_0");
  EXPECT_EQ(table[1]["class"], "lamp");
  EXPECT_EQ(table[2]["instance_id"], 1000);
  EXPECT_EQ(table[2]["kind"], "person");
  EXPECT_EQ(table[2]["class_id"], 8);
}

TEST(Labels, DangerZoneContains) {
  DangerZone zone{2.0, 10.0, 1.5};
  EXPECT_TRUE(zone.Contains(core::Vec3(5, 1.0, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(1, 0, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(5, -1.6, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(10.5, 0, 0)));
}

}  // namespace
}  // namespace tofir::eval
