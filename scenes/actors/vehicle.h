// The vehicles that carry the sensor rig (docs/architecture.md): a compact mine LHD (load-haul-
// dump loader), a mine utility vehicle, and an office robot. Each is a set of rigid parts in the
// vehicle body frame V: origin on the floor under the centre of the rear axle (the drive axle
// of the robot), x forward, y left, z up.
//
//   type          | length (x range) | width | height | wheelbase | hot parts
//   lhd           | -1.8 .. 4.1 m    | 1.9 m | 2.12 m | 2.6 m     | engine cover, exhaust stack
//   utility       | -1.0 .. 3.9 m    | 1.8 m | 1.95 m | 3.0 m     | bonnet, exhaust pipe
//   office_robot  | -0.34 .. 0.3 m   | 0.6 m | 1.15 m | -         | battery/motor bay (warm)
//
// The rig mount point X_VMount is at the front edge of the cab roof (for the robot: a bracket
// 3 cm in front of its sensor head, at 1.1 m).
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "core/math.h"
#include "scenes/world/material.h"
#include "scenes/world/mesh.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

enum class VehicleType : uint8_t { kLhd, kUtility, kOfficeRobot };

// "lhd" | "utility" | "office_robot"; anything else throws core::Error at `where`.
VehicleType ParseVehicleType(const std::string& name, const core::Location& where = {});

// Material names for the parts of a vehicle.
struct VehicleMaterials {
  std::string paint = "vehicle_paint";
  std::string steel = "vehicle_steel";  // bucket, boom, hitch
  std::string engine = "engine";        // hot
  std::string exhaust = "exhaust";      // hot
  std::string tyre = "tyre_rubber";
  std::string glass = "cab_glass";
};
// The materials of the rig's vehicle of this type (class vehicle; the robot uses robot_plastic
// and a warm robot_motor), and those of a parked machine (class machine, cooling engine).
VehicleMaterials DefaultVehicleMaterials(VehicleType type);
VehicleMaterials ParkedMachineMaterials();

struct VehicleModel {
  VehicleType type = VehicleType::kLhd;
  std::vector<ActorPart> parts;       // meshes in part frames
  std::vector<core::Transform> X_VP;  // rest pose of each part in the vehicle frame
  std::vector<int> wheels;            // indices of the wheel parts (part frame at the hub)
  double wheel_radius_m = 0.5;
  core::Transform X_VMount = core::Transform::Identity();  // rig mount point
  Bounds bounds;                                           // of all parts at rest, vehicle frame
};

VehicleModel MakeVehicle(VehicleType type, const MaterialLibrary& materials,
                         const VehicleMaterials& names);
inline VehicleModel MakeVehicle(VehicleType type, const MaterialLibrary& materials) {
  return MakeVehicle(type, materials, DefaultVehicleMaterials(type));
}

// X_VP of every part after driving `distance_m` forward: the wheels turn by distance / radius
// about their axles (+y), everything else stays at rest.
std::vector<core::Transform> VehiclePartTransforms(const VehicleModel& model, double distance_m);

}  // namespace tofir::scenes
