#include "scenes/actors/vehicle.h"

#include <utility>

#include "scenes/world/shapes.h"

namespace tofir::scenes {
namespace {

using core::Mat3;
using core::Transform;
using core::Vec3;

Transform Translation(const Vec3& t) {
  Transform X = Transform::Identity();
  X.translation() = t;
  return X;
}

// Collects parts with their rest poses.
class Builder {
 public:
  Builder(const MaterialLibrary& materials, VehicleModel* model)
      : materials_(materials), model_(model) {}

  // A part whose mesh is given in the vehicle frame (its part frame is the vehicle frame).
  void Add(const std::string& name, TriangleMesh mesh, const std::string& material) {
    ActorPart part;
    part.name = name;
    part.mesh = std::move(mesh);
    part.material = materials_.Id(material);
    model_->parts.push_back(std::move(part));
    model_->X_VP.push_back(Transform::Identity());
  }

  // A wheel: a cylinder with its axis along y, part frame at the hub.
  void AddWheel(const std::string& name, const Vec3& hub, double radius, double width,
                const std::string& material) {
    ActorPart part;
    part.name = name;
    part.mesh = MakeCylinderBetween(Vec3(0, -0.5 * width, 0), Vec3(0, 0.5 * width, 0), radius, 24);
    part.material = materials_.Id(material);
    model_->wheels.push_back(static_cast<int>(model_->parts.size()));
    model_->parts.push_back(std::move(part));
    model_->X_VP.push_back(Translation(hub));
    model_->wheel_radius_m = radius;
  }

 private:
  const MaterialLibrary& materials_;
  VehicleModel* model_;
};

TriangleMesh Box(const Vec3& lo, const Vec3& hi) { return MakeBoxBetween(lo, hi); }

// The four posts and roof of a cab over [lo, hi], and the glass box inside them.
void AddCab(Builder* b, const VehicleMaterials& m, const Vec3& lo, const Vec3& hi, double sill_z) {
  const double post = 0.07, roof = 0.07;
  TriangleMesh frame = Box(Vec3(lo.x(), lo.y(), hi.z() - roof), hi);
  frame.Append(Box(Vec3(lo.x(), lo.y(), lo.z()), Vec3(hi.x(), hi.y(), sill_z)));
  for (double x : {lo.x(), hi.x() - post}) {
    for (double y : {lo.y(), hi.y() - post}) {
      frame.Append(Box(Vec3(x, y, sill_z), Vec3(x + post, y + post, hi.z() - roof)));
    }
  }
  b->Add("cab", std::move(frame), m.paint);
  const double inset = 0.03;
  b->Add("cab_glass",
         Box(Vec3(lo.x() + inset, lo.y() + inset, sill_z),
             Vec3(hi.x() - inset, hi.y() - inset, hi.z() - roof)),
         m.glass);
}

void BuildLhd(Builder* b, const VehicleMaterials& m, VehicleModel* model) {
  const double r = 0.55, tyre_width = 0.4, track_half = 0.75, wheelbase = 2.6;
  b->Add("rear_frame", Box(Vec3(-1.8, -0.7, 0.35), Vec3(0.9, 0.7, 1.2)), m.paint);
  b->Add("engine", Box(Vec3(-1.7, -0.6, 1.2), Vec3(-0.5, 0.6, 1.5)), m.engine);
  {
    TriangleMesh exhaust =
        MakeCylinderBetween(Vec3(-0.7, -0.5, 1.5), Vec3(-0.7, -0.5, 1.95), 0.06, 12);
    exhaust.Append(Box(Vec3(-1.2, -0.7, 1.5), Vec3(-0.8, -0.45, 1.7)));  // muffler
    b->Add("exhaust", std::move(exhaust), m.exhaust);
  }
  {
    // Articulation hitch, boom arms and the bucket in tram (carry) position.
    TriangleMesh steel = Box(Vec3(0.9, -0.3, 0.5), Vec3(1.3, 0.3, 0.9));
    for (double y : {-0.55, 0.55}) {
      steel.Append(Box(Vec3(2.2, y - 0.075, 0.8), Vec3(3.5, y + 0.075, 1.05)));
    }
    steel.Append(Box(Vec3(3.2, -0.95, 0.2), Vec3(4.1, 0.95, 0.26)));   // floor
    steel.Append(Box(Vec3(3.2, -0.95, 0.26), Vec3(3.28, 0.95, 1.0)));  // back
    for (double y : {-0.95, 0.9}) steel.Append(Box(Vec3(3.28, y, 0.26), Vec3(4.0, y + 0.05, 0.9)));
    steel.Append(Box(Vec3(3.28, -0.95, 0.95), Vec3(3.5, 0.95, 1.0)));  // spill guard
    b->Add("bucket", std::move(steel), m.steel);
  }
  b->Add("front_frame", Box(Vec3(1.3, -0.7, 0.35), Vec3(3.2, 0.7, 1.05)), m.paint);
  // Side-seated operator's cab on the left, over the articulation.
  AddCab(b, m, Vec3(0.0, 0.05, 1.2), Vec3(1.3, 0.95, 2.12), 1.4);
  b->AddWheel("wheel_rl", Vec3(0, track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_rr", Vec3(0, -track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_fl", Vec3(wheelbase, track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_fr", Vec3(wheelbase, -track_half, r), r, tyre_width, m.tyre);
  model->X_VMount = Translation(Vec3(1.3, 0.5, 2.12));
}

void BuildUtility(Builder* b, const VehicleMaterials& m, VehicleModel* model) {
  const double r = 0.4, tyre_width = 0.3, track_half = 0.75, wheelbase = 3.0;
  b->Add("body", Box(Vec3(-1.0, -0.85, 0.45), Vec3(3.9, 0.85, 1.05)), m.paint);
  {
    // Tray sides behind the cab.
    TriangleMesh tray = Box(Vec3(-1.0, -0.85, 1.05), Vec3(0.9, -0.8, 1.4));
    tray.Append(Box(Vec3(-1.0, 0.8, 1.05), Vec3(0.9, 0.85, 1.4)));
    tray.Append(Box(Vec3(-1.0, -0.8, 1.05), Vec3(-0.95, 0.8, 1.4)));
    b->Add("tray", std::move(tray), m.steel);
  }
  b->Add("engine", Box(Vec3(2.6, -0.75, 1.05), Vec3(3.85, 0.75, 1.22)), m.engine);  // bonnet
  b->Add("exhaust", MakeCylinderBetween(Vec3(2.6, -0.5, 0.38), Vec3(-1.05, -0.5, 0.38), 0.04, 12),
         m.exhaust);
  AddCab(b, m, Vec3(0.9, -0.85, 1.05), Vec3(2.6, 0.85, 1.95), 1.15);
  b->AddWheel("wheel_rl", Vec3(0, track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_rr", Vec3(0, -track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_fl", Vec3(wheelbase, track_half, r), r, tyre_width, m.tyre);
  b->AddWheel("wheel_fr", Vec3(wheelbase, -track_half, r), r, tyre_width, m.tyre);
  model->X_VMount = Translation(Vec3(2.6, 0, 1.95));
}

void BuildOfficeRobot(Builder* b, const VehicleMaterials& m, VehicleModel* model) {
  const double r = 0.1;
  {
    TriangleMesh shell = MakeBoxBetween(Vec3(-0.3, -0.25, 0.05), Vec3(0.3, 0.25, 0.35));
    shell.Append(MakeBoxBetween(Vec3(0.1, -0.05, 0.35), Vec3(0.2, 0.05, 1.05)));  // mast
    // Sensor head; its front stops 3 cm behind the mount point so that cameras placed there
    // do not start their rays on its surface.
    shell.Append(MakeBoxBetween(Vec3(0.08, -0.15, 1.05), Vec3(0.27, 0.15, 1.15)));
    TriangleMesh caster = MakeSphere(0.05, 12, 6);  // front caster under the base
    caster.Transform(Translation(Vec3(0.22, 0, 0.05)));
    shell.Append(caster);
    b->Add("body", std::move(shell), m.paint);
  }
  b->Add("motor", MakeBoxBetween(Vec3(-0.34, -0.18, 0.1), Vec3(-0.3, 0.18, 0.3)), m.engine);
  b->AddWheel("wheel_l", Vec3(0, 0.275, r), r, 0.05, m.tyre);
  b->AddWheel("wheel_r", Vec3(0, -0.275, r), r, 0.05, m.tyre);
  model->X_VMount = Translation(Vec3(0.3, 0, 1.1));  // bracket in front of the sensor head
}

}  // namespace

VehicleType ParseVehicleType(const std::string& name, const core::Location& where) {
  if (name == "lhd") return VehicleType::kLhd;
  if (name == "utility") return VehicleType::kUtility;
  if (name == "office_robot") return VehicleType::kOfficeRobot;
  throw core::Error(where,
                    "vehicle type must be one of lhd | utility | office_robot, got '" + name + "'");
}

VehicleMaterials DefaultVehicleMaterials(VehicleType type) {
  VehicleMaterials m;
  if (type == VehicleType::kOfficeRobot) {
    m.paint = "robot_plastic";
    m.steel = "robot_plastic";
    m.engine = "robot_motor";
    m.exhaust = "robot_motor";
    m.glass = "robot_plastic";
  }
  return m;
}

VehicleMaterials ParkedMachineMaterials() {
  VehicleMaterials m;
  m.paint = "machine_paint";
  m.steel = "machine_steel";
  m.engine = "machine_engine";
  m.exhaust = "machine_exhaust";
  m.tyre = "machine_tyre";
  m.glass = "machine_glass";
  return m;
}

VehicleModel MakeVehicle(VehicleType type, const MaterialLibrary& materials,
                         const VehicleMaterials& names) {
  VehicleModel model;
  model.type = type;
  Builder b(materials, &model);
  switch (type) {
    case VehicleType::kLhd:
      BuildLhd(&b, names, &model);
      break;
    case VehicleType::kUtility:
      BuildUtility(&b, names, &model);
      break;
    case VehicleType::kOfficeRobot:
      BuildOfficeRobot(&b, names, &model);
      break;
  }
  for (std::size_t i = 0; i < model.parts.size(); ++i) {
    TriangleMesh posed = model.parts[i].mesh;
    posed.Transform(model.X_VP[i]);
    model.bounds.Extend(posed.ComputeBounds());
  }
  return model;
}

std::vector<core::Transform> VehiclePartTransforms(const VehicleModel& model, double distance_m) {
  std::vector<core::Transform> X = model.X_VP;
  // Rolling without slip: forward travel turns each wheel by +distance / r about +y.
  const double angle = distance_m / model.wheel_radius_m;
  for (int w : model.wheels) {
    X[w] = X[w] * Eigen::AngleAxisd(angle, Vec3::UnitY());
  }
  return X;
}

}  // namespace tofir::scenes
