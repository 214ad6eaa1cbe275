// Articulated people (docs/architecture.md): 16 rigid segments (pelvis, torso, neck, head, upper
// and lower arms, hands, upper and lower legs, feet) plus hair and accessories (hard hat with cap
// lamp, a camera tripod carried in front, a toolbox), scaled by body height with the segment
// proportions of Drillis & Contini (1966) as tabulated by Winter, "Biomechanics and Motor Control
// of Human Movement", Fig. 4.1 (fractions of height H):
//
//   landmark / segment        | fraction of H
//   ankle height              | 0.039
//   knee height               | 0.285
//   hip joint height          | 0.530
//   shoulder height           | 0.818
//   chin height               | 0.870
//   top of head               | 1.000
//   upper arm / forearm / hand| 0.186 / 0.146 / 0.108
//   thigh / shank             | 0.245 / 0.246
//   foot length / width       | 0.152 / 0.055
//   shoulder width            | 0.259
//
// Frames. The body frame B has its origin on the floor under the hip joint centre, x forward
// (the facing direction), y to the person's left, z up; in every pose the lowest point of the
// feet is at z = 0. Each part has its own frame at its proximal joint (the mesh of the upper arm
// hangs along its frame's -z from the shoulder, the head rises along +z from the top of the
// neck); PersonPartTransforms gives X_BP for every part, in the order of MakePersonParts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/math.h"
#include "core/scenario.h"
#include "scenes/world/material.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// The person enums and their name tables live in core/scenario.h, next to the scenario reader
// that reads the names.
using core::Carrying;
using core::Clothing;
using core::PersonPose;

// The scenario's names ("walking", "reflective_vest", "tripod", ...) through the name tables of
// core/scenario.h; unknown names throw core::Error at `where` listing the allowed names.
PersonPose ParsePersonPose(const std::string& name, const core::Location& where = {});
Clothing ParseClothing(const std::string& name, const core::Location& where = {});
Carrying ParseCarrying(const std::string& name, const core::Location& where = {});

// What a person looks like; pose and position come separately.
struct PersonSpec {
  double height_m = 1.75;  // standing height, top of head, [1.0, 2.5]
  double build = 1.0;      // girth scale of every segment, [0.7, 1.5]
  Clothing clothing = Clothing::kOveralls;
  Carrying carrying = Carrying::kNone;
  bool hard_hat = false;  // hard hat with a cap lamp
};

PersonSpec PersonSpecFromConfig(const core::PersonConfig& config);

// Part names of the 16 body segments, in part order (part i of every person).
enum PersonSegment : int {
  kPelvis = 0,
  kTorso,
  kNeck,
  kHead,
  kUpperArmL,
  kLowerArmL,
  kHandL,
  kUpperArmR,
  kLowerArmR,
  kHandR,
  kUpperLegL,
  kLowerLegL,
  kFootL,
  kUpperLegR,
  kLowerLegR,
  kFootR,
  kSegmentCount,
};
const char* PersonSegmentName(int segment);

// The parts of one person: the 16 segments in PersonSegment order, then "hair", then the
// accessories present ("hard_hat", "cap_lamp", "tripod" or "toolbox"). Materials are looked up
// by name in `materials` (skin for head, neck and hands; hair; clothing materials by type:
// overalls, reflective_vest, office_wear, coat; boots; hard_hat_plastic; cap_lamp;
// tripod_aluminium; toolbox).
std::vector<ActorPart> MakePersonParts(const PersonSpec& spec, const MaterialLibrary& materials);

// The cap lamp's beam as a near-infrared source in the "cap_lamp" part's frame: from just in
// front of its lens, forward and slightly down.
NirLamp CapLampSource(double height_m);

// X_BP of every part of MakePersonParts(spec, ...) for a pose; gait_phase in [0, 1) (any real
// number is reduced modulo 1) only matters for kWalking: phase 0 has the left leg swinging
// forward through mid-swing, phase 0.5 the right.
std::vector<core::Transform> PersonPartTransforms(const PersonSpec& spec, PersonPose pose,
                                                  double gait_phase);

// Distance covered in one gait cycle (two steps), m: 0.83 H, a typical adult stride at normal
// walking speed (about 1.45 m for H = 1.75 m at 1.4 m/s).
double StrideLength(const PersonSpec& spec);

}  // namespace tofir::scenes
