// Articulated people: anthropometric scaling, feet on the floor in every pose, the poses' shapes
// (sitting lowers the head, arms raised lift the hands), gait, clothing and accessories.
#include "scenes/actors/person.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenes/world/material.h"

namespace tofir::scenes {
namespace {

using core::Transform;
using core::Vec3;

// Bounds of the posed person in the body frame (all parts, or only `only` when >= 0).
Bounds PosedBounds(const std::vector<ActorPart>& parts, const std::vector<Transform>& X,
                   int only = -1) {
  Bounds b;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (only >= 0 && static_cast<int>(i) != only) continue;
    TriangleMesh m = parts[i].mesh;
    m.Transform(X[i]);
    b.Extend(m.ComputeBounds());
  }
  return b;
}

const std::vector<PersonPose> kAllPoses = {PersonPose::kStanding, PersonPose::kWalking,
                                           PersonPose::kSitting,  PersonPose::kCrouching,
                                           PersonPose::kBending,  PersonPose::kArmsRaised};

TEST(Person, SixteenSegmentsPlusHairAndAccessories) {
  PersonSpec spec;
  auto parts = MakePersonParts(spec, MaterialLibrary::Default());
  ASSERT_EQ(parts.size(), 17u);
  EXPECT_EQ(parts[kHead].name, "head");
  EXPECT_EQ(parts[kFootR].name, "foot_r");
  EXPECT_EQ(parts[16].name, "hair");
  spec.hard_hat = true;
  spec.carrying = Carrying::kTripod;
  parts = MakePersonParts(spec, MaterialLibrary::Default());
  ASSERT_EQ(parts.size(), 20u);
  EXPECT_EQ(parts[17].name, "hard_hat");
  EXPECT_EQ(parts[18].name, "cap_lamp");
  EXPECT_EQ(parts[19].name, "tripod");
  EXPECT_EQ(PersonPartTransforms(spec, PersonPose::kWalking, 0.3).size(), parts.size());
}

// Standing height is the top of the head: within 3 % of height_m (the head ellipsoid's
// tessellation and the sole at exactly z = 0 make it agree to well under 1 %).
TEST(Person, StandingBoundingBoxHeightScalesWithHeight) {
  for (double h : {1.5, 1.75, 2.0}) {
    PersonSpec spec;
    spec.height_m = h;
    const auto parts = MakePersonParts(spec, MaterialLibrary::Default());
    const Bounds b = PosedBounds(parts, PersonPartTransforms(spec, PersonPose::kStanding, 0));
    EXPECT_NEAR(b.lo.z(), 0.0, 1e-6) << h;
    EXPECT_NEAR(b.hi.z(), h, 0.03 * h) << h;
    // Width across the arms ~ 0.3 H, depth ~ the foot length (0.152 H) and the torso.
    EXPECT_NEAR(b.hi.y() - b.lo.y(), 0.31 * h, 0.05 * h) << h;
    EXPECT_GT(b.hi.x() - b.lo.x(), 0.14 * h) << h;
    EXPECT_LT(b.hi.x() - b.lo.x(), 0.25 * h) << h;
  }
}

TEST(Person, FeetOnTheFloorInEveryPose) {
  PersonSpec spec;
  spec.carrying = Carrying::kToolbox;
  const auto parts = MakePersonParts(spec, MaterialLibrary::Default());
  for (PersonPose pose : kAllPoses) {
    for (double phase : {0.0, 0.1, 0.25, 0.5, 0.8}) {
      const auto X = PersonPartTransforms(spec, pose, phase);
      const double feet =
          std::min(PosedBounds(parts, X, kFootL).lo.z(), PosedBounds(parts, X, kFootR).lo.z());
      EXPECT_NEAR(feet, 0.0, 1e-6) << static_cast<int>(pose) << " " << phase;
      EXPECT_GT(PosedBounds(parts, X).lo.z(), -1e-6) << static_cast<int>(pose) << " " << phase;
    }
  }
}

TEST(Person, SittingAndCrouchingLowerTheHeadArmsRaisedLiftTheHands) {
  PersonSpec spec;
  spec.height_m = 1.8;
  const auto parts = MakePersonParts(spec, MaterialLibrary::Default());
  auto head_top = [&](PersonPose pose) {
    return PosedBounds(parts, PersonPartTransforms(spec, pose, 0), kHead).hi.z();
  };
  const double standing = head_top(PersonPose::kStanding);
  // Sitting: the hips drop from 0.53 H to knee height 0.285 H, a 0.245 H (0.44 m) drop.
  EXPECT_NEAR(standing - head_top(PersonPose::kSitting), 0.245 * spec.height_m, 0.02);
  EXPECT_LT(head_top(PersonPose::kCrouching), 0.75 * standing);
  EXPECT_LT(head_top(PersonPose::kBending), 0.8 * standing);
  // Sitting hip joint (pelvis frame) at knee height, so a 0.43 m seat fits a 1.8 m person.
  EXPECT_NEAR(PersonPartTransforms(spec, PersonPose::kSitting, 0)[kPelvis].translation().z(),
              0.285 * spec.height_m, 1e-9);
  const auto raised = PersonPartTransforms(spec, PersonPose::kArmsRaised, 0);
  EXPECT_GT(PosedBounds(parts, raised, kHandL).lo.z(), standing);
  EXPECT_GT(PosedBounds(parts, raised, kHandR).lo.z(), standing);
  // Bending forward: the head moves ahead of the feet.
  EXPECT_GT(PosedBounds(parts, PersonPartTransforms(spec, PersonPose::kBending, 0), kHead).lo.x(),
            0.2);
}

// Gait: the legs swing in antiphase with period 1 in phase; at phase 0.25 the left leg is
// forward, at 0.75 the right; half a cycle mirrors the legs.
TEST(Person, GaitSwingsTheLegsInAntiphase) {
  PersonSpec spec;
  const auto at = [&](double phase) {
    return PersonPartTransforms(spec, PersonPose::kWalking, phase);
  };
  const auto q = at(0.25), h = at(0.75);
  EXPECT_GT(q[kFootL].translation().x(), q[kFootR].translation().x() + 0.2);
  EXPECT_GT(h[kFootR].translation().x(), h[kFootL].translation().x() + 0.2);
  EXPECT_NEAR(q[kFootL].translation().x(), h[kFootR].translation().x(), 1e-9);
  EXPECT_NEAR(q[kFootL].translation().z(), h[kFootR].translation().z(), 1e-9);
  // Periodic in phase.
  const auto a = at(0.3), b = at(1.3), c = at(-0.7);
  for (int i = 0; i < kSegmentCount; ++i) {
    EXPECT_TRUE(a[i].isApprox(b[i], 1e-9)) << i;
    EXPECT_TRUE(a[i].isApprox(c[i], 1e-9)) << i;
  }
  // Arms swing opposite to the legs: the right hand is forward when the left foot is.
  EXPECT_GT(q[kHandR].translation().x(), q[kHandL].translation().x());
  EXPECT_NEAR(StrideLength(spec), 0.83 * spec.height_m, 1e-12);
}

TEST(Person, ClothingMaterials) {
  const MaterialLibrary& lib = MaterialLibrary::Default();
  PersonSpec spec;
  spec.clothing = Clothing::kReflectiveVest;
  auto parts = MakePersonParts(spec, lib);
  EXPECT_EQ(lib[parts[kTorso].material].name, "reflective_vest");
  EXPECT_EQ(lib[parts[kUpperLegL].material].name, "overalls");
  EXPECT_EQ(lib[parts[kHead].material].name, "skin");
  EXPECT_EQ(lib[parts[kHandR].material].name, "skin");
  EXPECT_EQ(lib[parts[kFootL].material].name, "boots");
  EXPECT_EQ(lib[parts[16].material].name, "hair");
  spec.clothing = Clothing::kOffice;
  parts = MakePersonParts(spec, lib);
  EXPECT_EQ(lib[parts[kTorso].material].name, "office_wear");
  spec.clothing = Clothing::kCoat;
  parts = MakePersonParts(spec, lib);
  EXPECT_EQ(lib[parts[kUpperArmL].material].name, "coat");
  EXPECT_EQ(lib[parts[kLowerLegL].material].name, "office_wear");
  for (const ActorPart& p : parts) {
    EXPECT_EQ(lib[p.material].semantic_class, SemanticClass::kPerson) << p.name;
  }
}

TEST(Person, AccessoriesWhereTheyBelong) {
  const MaterialLibrary& lib = MaterialLibrary::Default();
  PersonSpec spec;
  spec.height_m = 1.8;
  spec.hard_hat = true;
  spec.carrying = Carrying::kTripod;
  auto parts = MakePersonParts(spec, lib);
  auto X = PersonPartTransforms(spec, PersonPose::kWalking, 0.4);
  // Hard hat on top of the head, cap lamp at its front.
  const Bounds head = PosedBounds(parts, X, kHead);
  const Bounds hat = PosedBounds(parts, X, 17);
  EXPECT_GT(hat.hi.z(), head.hi.z());
  EXPECT_LT(hat.hi.z(), head.hi.z() + 0.05);
  EXPECT_GT(PosedBounds(parts, X, 18).hi.x(), head.hi.x());
  EXPECT_EQ(lib[parts[17].material].semantic_class, SemanticClass::kAccessory);
  // The tripod: upright in front of the torso, about 0.75 H long.
  const Bounds tripod = PosedBounds(parts, X, 19);
  EXPECT_GT(tripod.lo.x(), PosedBounds(parts, X, kTorso).hi.x());
  EXPECT_NEAR(tripod.hi.z() - tripod.lo.z(), 0.75 * spec.height_m + 0.07, 0.05);
  EXPECT_EQ(lib[parts[19].material].name, "tripod_aluminium");
  // The toolbox hangs from the right hand, clear of the floor and of the right thigh.
  spec.carrying = Carrying::kToolbox;
  spec.hard_hat = false;
  parts = MakePersonParts(spec, lib);
  X = PersonPartTransforms(spec, PersonPose::kStanding, 0);
  const Bounds box = PosedBounds(parts, X, 17);
  EXPECT_GT(box.lo.z(), 0.2);
  EXPECT_LT(box.hi.y(), PosedBounds(parts, X, kUpperLegR).lo.y());
  EXPECT_LT(box.lo.z(), PosedBounds(parts, X, kHandR).lo.z());
}

TEST(Person, ParsingNamesAndErrors) {
  EXPECT_EQ(ParsePersonPose("arms_raised"), PersonPose::kArmsRaised);
  EXPECT_EQ(ParseClothing("reflective_vest"), Clothing::kReflectiveVest);
  EXPECT_EQ(ParseCarrying("toolbox"), Carrying::kToolbox);
  try {
    ParsePersonPose("lying", core::Location{"s.yaml", 3, 11});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(std::string(e.what()).find("got 'lying'"), std::string::npos);
  }
  core::PersonConfig c;
  c.height_m = 1.62;
  c.clothing = "coat";
  c.carrying = "tripod";
  c.hard_hat = true;
  const PersonSpec spec = PersonSpecFromConfig(c);
  EXPECT_DOUBLE_EQ(spec.height_m, 1.62);
  EXPECT_EQ(spec.clothing, Clothing::kCoat);
  EXPECT_EQ(spec.carrying, Carrying::kTripod);
  EXPECT_TRUE(spec.hard_hat);
  c.clothing = "bikini";
  EXPECT_THROW(PersonSpecFromConfig(c), core::Error);
}

}  // namespace
}  // namespace tofir::scenes
