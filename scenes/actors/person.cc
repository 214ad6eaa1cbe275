#include "scenes/actors/person.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "scenes/world/shapes.h"

namespace tofir::scenes {
namespace {

using core::Mat3;
using core::Transform;
using core::Vec3;

// Segment proportions as fractions of height (see the table in person.h) and girths chosen to
// give typical adult segment diameters at H = 1.75 m (thigh 15 cm, shank 10 cm, upper arm 8 cm,
// forearm 6.5 cm, neck 10.5 cm, chest 0.33 m wide and 0.21 m deep).
// Cap lamp beam in the ToF's 850 +- 20 nm band: a 4 W halogen bulb (3.6 W radiant at 3000 K,
// of which Planck's law puts 2.6 % in the band) into a beam of 20 deg half-intensity half angle
// (cos^11): I0 = 0.094 W / (2 pi / 12 sr). White-LED cap lamps emit ~100x less there.
constexpr double kCapLampIntensity_w_sr = 0.18;
constexpr double kCapLampCosExponent = 11;
constexpr double kAnkleHeight = 0.039;
constexpr double kHipHeight = 0.530;
constexpr double kShoulderHeight = 0.818;
constexpr double kChinHeight = 0.870;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHand = 0.108;
constexpr double kThigh = 0.245;
constexpr double kShank = 0.246;
constexpr double kFootLength = 0.152;
constexpr double kFootWidth = 0.055;
constexpr double kShoulderHalfWidth = 0.115;  // shoulder joint centres (0.259 H biacromial)
constexpr double kHipHalfWidth = 0.0525;      // hip joint centres
constexpr double kLumbarAboveHip = 0.10;      // lumbar joint above the hip joints
constexpr double kThighRadius = 0.042;
constexpr double kShankRadius = 0.028;
constexpr double kUpperArmRadius = 0.024;
constexpr double kForearmRadius = 0.019;
constexpr double kNeckRadius = 0.030;
constexpr double kTorsoWidth = 0.19;
constexpr double kTorsoDepth = 0.12;
constexpr double kPelvisWidth = 0.191;
constexpr double kPelvisDepth = 0.115;
// Head: an ellipsoid whose top is at 1.0 H (centre 0.064 H above the chin).
const Vec3 kHeadSemiAxes(0.055, 0.045, 0.066);
const Vec3 kHeadCentre(0.010, 0.0, 0.064);

// Joint angles of one pose in degrees; index 0 = left, 1 = right. Flexion moves the distal end
// forward (+x) for hips, shoulders and elbows, backward for knees; abduction moves it outward.
struct JointAngles {
  double trunk_flex = 0;  // torso relative to pelvis (forward bend)
  double neck_flex = 0;
  std::array<double, 2> hip_flex{0, 0}, hip_abd{0, 0}, knee_flex{0, 0};
  std::array<double, 2> shoulder_flex{0, 0}, shoulder_abd{6, 6}, elbow_flex{8, 8};
};

Mat3 Ry(double deg) { return Eigen::AngleAxisd(core::DegToRad(deg), Vec3::UnitY()).matrix(); }
Mat3 Rx(double deg) { return Eigen::AngleAxisd(core::DegToRad(deg), Vec3::UnitX()).matrix(); }

Transform MakeX(const Mat3& R, const Vec3& t) {
  Transform X = Transform::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

JointAngles AnglesFor(const PersonSpec& spec, PersonPose pose, double gait_phase) {
  JointAngles j;
  switch (pose) {
    case PersonPose::kStanding:
      break;
    case PersonPose::kWalking: {
      // A sinusoidal gait: hips swing +-22 deg in antiphase, each knee flexes up to 60 deg in
      // its leg's swing (hip moving forward), arms swing opposite to the legs.
      const double th = 2 * core::kPi * gait_phase;
      const double s = std::sin(th), c = std::cos(th);
      j.trunk_flex = 4;
      j.hip_flex = {22 * s, -22 * s};
      j.knee_flex = {5 + 55 * std::pow(std::max(0.0, c), 2),
                     5 + 55 * std::pow(std::max(0.0, -c), 2)};
      j.shoulder_flex = {-18 * s, 18 * s};
      j.elbow_flex = {18, 18};
      break;
    }
    case PersonPose::kSitting:
      j.hip_flex = {90, 90};
      j.knee_flex = {90, 90};
      j.shoulder_flex = {35, 35};
      j.shoulder_abd = {8, 8};
      j.elbow_flex = {55, 55};
      break;
    case PersonPose::kCrouching:
      j.trunk_flex = 35;
      j.neck_flex = -25;  // looking ahead
      j.hip_flex = {105, 105};
      j.hip_abd = {10, 10};
      j.knee_flex = {120, 120};
      j.shoulder_flex = {45, 45};
      j.elbow_flex = {60, 60};
      break;
    case PersonPose::kBending:
      j.trunk_flex = 75;
      j.neck_flex = -20;
      j.knee_flex = {10, 10};
      j.shoulder_flex = {75, 75};  // arms hang vertically below the bent torso
      j.shoulder_abd = {4, 4};
      j.elbow_flex = {5, 5};
      break;
    case PersonPose::kArmsRaised:
      j.shoulder_flex = {165, 165};
      j.shoulder_abd = {15, 15};
      j.elbow_flex = {15, 15};
      break;
  }
  // Carrying changes the arms while standing or walking (the other poses keep theirs).
  if (pose == PersonPose::kStanding || pose == PersonPose::kWalking) {
    if (spec.carrying == Carrying::kTripod) {
      // Both hands hold the tripod in front of the chest.
      j.shoulder_flex = {30, 30};
      j.shoulder_abd = {10, 10};
      j.elbow_flex = {75, 75};
    } else if (spec.carrying == Carrying::kToolbox) {
      // The right arm hangs straight, held out a little to clear the box; small swing.
      j.shoulder_flex[1] = pose == PersonPose::kWalking ? 0.3 * j.shoulder_flex[1] : 0.0;
      j.shoulder_abd[1] = 10;
      j.elbow_flex[1] = 0;
    }
  }
  return j;
}

// The segment transforms before the feet are put on the floor (origin at hip height).
std::array<Transform, kSegmentCount> SegmentTransforms(const PersonSpec& spec,
                                                       const JointAngles& j) {
  const double H = spec.height_m;
  std::array<Transform, kSegmentCount> X;
  X[kPelvis] = MakeX(Mat3::Identity(), Vec3(0, 0, kHipHeight * H));
  X[kTorso] = X[kPelvis] * MakeX(Ry(j.trunk_flex), Vec3(0, 0, kLumbarAboveHip * H));
  const double shoulder_above_lumbar = (kShoulderHeight - kHipHeight - kLumbarAboveHip) * H;
  X[kNeck] = X[kTorso] * MakeX(Ry(j.neck_flex), Vec3(0, 0, shoulder_above_lumbar));
  X[kHead] = X[kNeck] * MakeX(Mat3::Identity(), Vec3(0, 0, (kChinHeight - kShoulderHeight) * H));
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const int upper_arm = side == 0 ? kUpperArmL : kUpperArmR;
    const int upper_leg = side == 0 ? kUpperLegL : kUpperLegR;
    // Arm: shoulder (flexion about y, abduction about x), elbow, rigid wrist.
    X[upper_arm] = X[kTorso] * MakeX(Ry(-j.shoulder_flex[side]) * Rx(sign * j.shoulder_abd[side]),
                                     Vec3(0, sign * kShoulderHalfWidth * H, shoulder_above_lumbar));
    X[upper_arm + 1] = X[upper_arm] * MakeX(Ry(-j.elbow_flex[side]), Vec3(0, 0, -kUpperArm * H));
    X[upper_arm + 2] = X[upper_arm + 1] * MakeX(Mat3::Identity(), Vec3(0, 0, -kForearm * H));
    // Leg: hip, knee; the foot stays flat in the body frame.
    X[upper_leg] = X[kPelvis] * MakeX(Ry(-j.hip_flex[side]) * Rx(sign * j.hip_abd[side]),
                                      Vec3(0, sign * kHipHalfWidth * H, 0));
    X[upper_leg + 1] = X[upper_leg] * MakeX(Ry(j.knee_flex[side]), Vec3(0, 0, -kThigh * H));
    const Vec3 ankle = X[upper_leg + 1] * Vec3(0, 0, -kShank * H);
    X[upper_leg + 2] = MakeX(Mat3::Identity(), ankle);
  }
  return X;
}

// A limb segment hanging along -z from its joint: a capsule whose hemisphere centres are the
// two joints.
TriangleMesh Limb(double length, double radius) {
  TriangleMesh m = MakeCapsule(radius, length, 14, 4);
  m.Transform(MakeX(Mat3::Identity(), Vec3(0, 0, -0.5 * length)));
  return m;
}

const char* ClothingMaterial(Clothing c) {
  switch (c) {
    case Clothing::kOveralls:
    case Clothing::kReflectiveVest:
      return "overalls";
    case Clothing::kOffice:
      return "office_wear";
    case Clothing::kCoat:
      return "coat";
  }
  return "overalls";
}

// Geometry of the accessories in their part frames.
TriangleMesh HardHat(double H) {
  // Dome over the skull with a brim, as a lathe scaled to the head's ellipse.
  const double r = kHeadSemiAxes.x() * H + 0.012;
  const double brim = r + 0.035;
  const double dome_height = kHeadSemiAxes.z() * H * 0.75 + 0.02;
  std::vector<std::pair<double, double>> profile = {{brim, 0.0}, {brim, 0.008}, {r, 0.008}};
  for (int i = 1; i <= 8; ++i) {
    const double a = 0.5 * core::kPi * i / 8;
    profile.push_back({r * std::cos(a), 0.008 + dome_height * std::sin(a)});
  }
  profile.back().first = 0;
  TriangleMesh m = MakeLathe(profile, 24);
  // The lathe's flat bottom cap lies inside the head; squash to the head's ellipse in y.
  ScaleMesh(Vec3(1.0, kHeadSemiAxes.y() / kHeadSemiAxes.x(), 1.0), &m);
  // The brim sits just above the head's widest ring, near eyebrow height.
  const Vec3 base = kHeadCentre * H + Vec3(0, 0, 0.2 * kHeadSemiAxes.z() * H);
  m.Transform(MakeX(Mat3::Identity(), base));
  return m;
}

TriangleMesh CapLamp(double H) {
  const double r = kHeadSemiAxes.x() * H + 0.012;
  const Vec3 front = kHeadCentre * H + Vec3(r + 0.005, 0, 0.2 * kHeadSemiAxes.z() * H + 0.04);
  return MakeCylinderBetween(front - Vec3(0.015, 0, 0), front + Vec3(0.035, 0, 0), 0.025, 12);
}

}  // namespace

NirLamp CapLampSource(double height_m) {
  const double H = height_m;
  const double r = kHeadSemiAxes.x() * H + 0.012;
  NirLamp lamp;
  lamp.position_m = kHeadCentre * H + Vec3(r + 0.05, 0, 0.2 * kHeadSemiAxes.z() * H + 0.04);
  lamp.axis = Vec3(1, 0, -0.15).normalized();
  lamp.intensity_w_sr = kCapLampIntensity_w_sr;
  lamp.cos_exponent = kCapLampCosExponent;
  return lamp;
}

namespace {

// A folded camera tripod held upright in front of the chest (torso frame), about 0.75 H long.
TriangleMesh Tripod(double H) {
  TriangleMesh m;
  const double x = 0.23 * H;
  const double z_bottom = 0.175 * H - (kHipHeight + kLumbarAboveHip) * H;
  const double z_top = z_bottom + 0.75 * H;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * core::kPi * k / 3;
    const Vec3 offset(0.022 * std::cos(a), 0.022 * std::sin(a), 0);
    m.Append(
        MakeCylinderBetween(Vec3(x, 0, z_bottom) + offset, Vec3(x, 0, z_top) + offset, 0.012, 8));
  }
  m.Append(MakeBoxAt(Vec3(x, 0, z_top + 0.035), Vec3(0.08, 0.08, 0.07)));  // pan head
  return m;
}

// A toolbox hanging from the right hand's grip: box with a handle (toolbox frame at the grip).
TriangleMesh Toolbox() {
  TriangleMesh m = MakeBoxAt(Vec3(0, 0, -0.16), Vec3(0.45, 0.20, 0.22));
  m.Append(MakeCylinderBetween(Vec3(-0.08, 0, -0.03), Vec3(0.08, 0, -0.03), 0.012, 8));
  m.Append(MakeBoxAt(Vec3(-0.08, 0, -0.04), Vec3(0.015, 0.015, 0.03)));
  m.Append(MakeBoxAt(Vec3(0.08, 0, -0.04), Vec3(0.015, 0.015, 0.03)));
  return m;
}

// The materials of a person's body parts: skin, the clothing of trunk, arms and legs, boots.
struct BodyMaterials {
  int skin, cloth, top, shank_cloth, boots;
};

BodyMaterials PersonMaterials(const PersonSpec& spec, const MaterialLibrary& materials) {
  const int skin = materials.Id("skin");
  const int cloth = materials.Id(ClothingMaterial(spec.clothing));
  const int top =
      spec.clothing == Clothing::kReflectiveVest ? materials.Id("reflective_vest") : cloth;
  // A coat covers the thighs; trousers below it are office wear.
  const int shank_cloth = spec.clothing == Clothing::kCoat ? materials.Id("office_wear") : cloth;
  const int boots = materials.Id("boots");
  return {skin, cloth, top, shank_cloth, boots};
}

// Pelvis, torso, neck and head.
void MakeTrunkAndHead(const PersonSpec& spec, const BodyMaterials& m,
                      std::vector<ActorPart>* parts) {
  const double H = spec.height_m;
  const double b = spec.build;
  const int skin = m.skin, cloth = m.cloth, top = m.top;
  // Pelvis from just below the hip joints to above the lumbar joint, and the torso from below
  // the lumbar joint to just above the shoulders: the rounded ends overlap by 0.05 H on each
  // side of the joint so that the waist does not pinch when the trunk bends.
  {
    const double z0 = -0.04 * H, z1 = (kLumbarAboveHip + 0.05) * H;
    (*parts)[kPelvis].mesh =
        MakeRoundedBlock(Vec3(kPelvisDepth * H * b, kPelvisWidth * H * b, z1 - z0));
    (*parts)[kPelvis].mesh.Transform(MakeX(Mat3::Identity(), Vec3(0, 0, 0.5 * (z0 + z1))));
    (*parts)[kPelvis].material = cloth;
  }
  {
    const double z0 = -0.05 * H;
    const double z1 = (kShoulderHeight - kHipHeight - kLumbarAboveHip + 0.02) * H;
    (*parts)[kTorso].mesh =
        MakeRoundedBlock(Vec3(kTorsoDepth * H * b, kTorsoWidth * H * b, z1 - z0));
    (*parts)[kTorso].mesh.Transform(MakeX(Mat3::Identity(), Vec3(0, 0, 0.5 * (z0 + z1))));
    (*parts)[kTorso].material = top;
  }
  {
    const double len = (kChinHeight - kShoulderHeight) * H;
    (*parts)[kNeck].mesh = MakeCapsule(kNeckRadius * H * b, len, 12, 3);
    (*parts)[kNeck].mesh.Transform(MakeX(Mat3::Identity(), Vec3(0, 0, 0.5 * len)));
    (*parts)[kNeck].material = skin;
  }
  {
    (*parts)[kHead].mesh = MakeEllipsoid(kHeadSemiAxes * H, 20, 12);
    (*parts)[kHead].mesh.Transform(MakeX(Mat3::Identity(), kHeadCentre * H));
    (*parts)[kHead].material = skin;
  }
}

// Both arms (upper arm, forearm, hand) and both legs (thigh, shank, foot).
void MakeLimbs(const PersonSpec& spec, const BodyMaterials& m, std::vector<ActorPart>* parts) {
  const double H = spec.height_m;
  const double b = spec.build;
  const int skin = m.skin, cloth = m.cloth, top = m.top, shank_cloth = m.shank_cloth;
  const int boots = m.boots;
  for (int side = 0; side < 2; ++side) {
    const int arm = side == 0 ? kUpperArmL : kUpperArmR;
    const int leg = side == 0 ? kUpperLegL : kUpperLegR;
    (*parts)[arm].mesh = Limb(kUpperArm * H, kUpperArmRadius * H * b);
    (*parts)[arm].material = top;
    (*parts)[arm + 1].mesh = Limb(kForearm * H, kForearmRadius * H * b);
    (*parts)[arm + 1].material = top;
    // Hand: a flat rounded block, thin across the palm (y).
    (*parts)[arm + 2].mesh = MakeRoundedBlock(Vec3(0.050 * H, 0.022 * H * b, kHand * H), 10, 3);
    (*parts)[arm + 2].mesh.Transform(MakeX(Mat3::Identity(), Vec3(0, 0, -0.5 * kHand * H)));
    (*parts)[arm + 2].material = skin;
    (*parts)[leg].mesh = Limb(kThigh * H, kThighRadius * H * b);
    (*parts)[leg].material = cloth;
    (*parts)[leg + 1].mesh = Limb(kShank * H, kShankRadius * H * b);
    (*parts)[leg + 1].material = shank_cloth;
    // Foot: heel a quarter of the foot length behind the ankle, sole at ankle height below it.
    const double fl = kFootLength * H;
    (*parts)[leg + 2].mesh =
        MakeBoxBetween(Vec3(-0.25 * fl, -0.5 * kFootWidth * H * b, -kAnkleHeight * H),
                       Vec3(0.75 * fl, 0.5 * kFootWidth * H * b, 0.0));
    (*parts)[leg + 2].material = boots;
  }
}

// Hair: an ellipsoid over the back and top of the skull, its top level with the head's.
ActorPart MakeHair(double H, const MaterialLibrary& materials) {
  ActorPart hair;
  hair.name = "hair";
  const Vec3 semi(kHeadSemiAxes.x() * H * 1.03, kHeadSemiAxes.y() * H * 1.05, 0.060 * H);
  hair.mesh = MakeEllipsoid(semi, 20, 10);
  hair.mesh.Transform(MakeX(
      Mat3::Identity(),
      Vec3(kHeadCentre.x() * H - 0.008, 0, (kHeadCentre.z() + kHeadSemiAxes.z()) * H - semi.z())));
  hair.material = materials.Id("hair");
  return hair;
}

// The accessories present: hard hat with cap lamp, a tripod or a toolbox.
void AddAccessories(const PersonSpec& spec, const MaterialLibrary& materials,
                    std::vector<ActorPart>* parts) {
  const double H = spec.height_m;
  if (spec.hard_hat) {
    ActorPart hat;
    hat.name = "hard_hat";
    hat.mesh = HardHat(H);
    hat.material = materials.Id("hard_hat_plastic");
    parts->push_back(std::move(hat));
    ActorPart lamp;
    lamp.name = "cap_lamp";
    lamp.mesh = CapLamp(H);
    lamp.material = materials.Id("cap_lamp");
    parts->push_back(std::move(lamp));
  }
  if (spec.carrying == Carrying::kTripod) {
    ActorPart tripod;
    tripod.name = "tripod";
    tripod.mesh = Tripod(H);
    tripod.material = materials.Id("tripod_aluminium");
    parts->push_back(std::move(tripod));
  } else if (spec.carrying == Carrying::kToolbox) {
    ActorPart box;
    box.name = "toolbox";
    box.mesh = Toolbox();
    box.material = materials.Id("toolbox");
    parts->push_back(std::move(box));
  }
}

}  // namespace

PersonPose ParsePersonPose(const std::string& name, const core::Location& where) {
  return core::PersonPoseNames().Parse(name, where, "pose");
}

Clothing ParseClothing(const std::string& name, const core::Location& where) {
  return core::ClothingNames().Parse(name, where, "clothing");
}

Carrying ParseCarrying(const std::string& name, const core::Location& where) {
  return core::CarryingNames().Parse(name, where, "carrying");
}

PersonSpec PersonSpecFromConfig(const core::PersonConfig& config) {
  PersonSpec spec;
  if (!(config.height_m >= 1.0 && config.height_m <= 2.5)) {
    throw core::Error(config.where,
                      "height_m must be in [1, 2.5], got " + std::to_string(config.height_m));
  }
  spec.height_m = config.height_m;
  spec.clothing = ParseClothing(config.clothing, config.where);
  spec.carrying = ParseCarrying(config.carrying, config.where);
  spec.hard_hat = config.hard_hat;
  return spec;
}

const char* PersonSegmentName(int segment) {
  static const char* const kNames[kSegmentCount] = {
      "pelvis", "torso",       "neck",        "head",   "upper_arm_l", "lower_arm_l",
      "hand_l", "upper_arm_r", "lower_arm_r", "hand_r", "upper_leg_l", "lower_leg_l",
      "foot_l", "upper_leg_r", "lower_leg_r", "foot_r"};
  TOFIR_CHECK(segment >= 0 && segment < kSegmentCount);
  return kNames[segment];
}

std::vector<ActorPart> MakePersonParts(const PersonSpec& spec, const MaterialLibrary& materials) {
  TOFIR_CHECK(spec.height_m > 0 && spec.build > 0);
  const BodyMaterials body = PersonMaterials(spec, materials);
  // The 16 segments in PersonSegment order: trunk and head, then the limbs.
  std::vector<ActorPart> parts(kSegmentCount);
  for (int i = 0; i < kSegmentCount; ++i) parts[i].name = PersonSegmentName(i);
  MakeTrunkAndHead(spec, body, &parts);
  MakeLimbs(spec, body, &parts);
  // Hair, then the accessories.
  parts.push_back(MakeHair(spec.height_m, materials));
  AddAccessories(spec, materials, &parts);
  return parts;
}

std::vector<Transform> PersonPartTransforms(const PersonSpec& spec, PersonPose pose,
                                            double gait_phase) {
  const double H = spec.height_m;
  const double phase = gait_phase - std::floor(gait_phase);
  const JointAngles j = AnglesFor(spec, pose, phase);
  std::array<Transform, kSegmentCount> X = SegmentTransforms(spec, j);
  // Put the lowest sole on the floor: the soles are kAnkleHeight below the ankles.
  const double sole =
      std::min(X[kFootL].translation().z(), X[kFootR].translation().z()) - kAnkleHeight * H;
  const Transform lift = MakeX(Mat3::Identity(), Vec3(0, 0, -sole));
  std::vector<Transform> out;
  out.reserve(kSegmentCount + 4);
  for (int i = 0; i < kSegmentCount; ++i) out.push_back(lift * X[i]);
  out.push_back(out[kHead]);  // hair
  if (spec.hard_hat) {
    out.push_back(out[kHead]);  // hard hat
    out.push_back(out[kHead]);  // cap lamp
  }
  if (spec.carrying == Carrying::kTripod) {
    out.push_back(out[kTorso]);
  } else if (spec.carrying == Carrying::kToolbox) {
    // The grip is in the middle of the hand; the box hangs upright (body-frame orientation).
    const Vec3 grip = out[kHandR] * Vec3(0, 0, -0.45 * kHand * H);
    out.push_back(MakeX(Mat3::Identity(), grip));
  }
  return out;
}

double StrideLength(const PersonSpec& spec) { return 0.83 * spec.height_m; }

}  // namespace tofir::scenes
