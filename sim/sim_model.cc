#include "sim/sim_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "core/error.h"
#include "scenes/actors/person.h"
#include "scenes/generators/mine_tunnel.h"
#include "scenes/generators/office.h"
#include "scenes/generators/primitives_world.h"
#include "scenes/world/material.h"
#include "scenes/world/world_builder.h"

namespace tofir::sim {
namespace {

using core::Transform;
using core::Vec3;

// Collision bits (header).
constexpr int kStaticBit = 1, kVehicleBit = 2, kPersonBit = 4, kGroundBit = 8;
// Contacts of people act only below margin - gap: never.
constexpr double kDetectOnlyGap_m = 100.0;
// How far the vehicle's collision boxes stay above the ground plane (z = 0 of the vehicle).
constexpr double kChassisClearance_m = 0.02;
// MuJoCo draws groups 0-2 by default; the roof's group 3 is hidden unless asked for.
constexpr int kPersonGroup = 0, kWallGroup = 1, kVehicleGroup = 2, kRoofGroup = 3;

Transform Translation(const Vec3& t) {
  Transform X = Transform::Identity();
  X.translation() = t;
  return X;
}

MjcfGeom Static(MjcfGeom g, int group, const std::array<double, 4>& rgba) {
  g.contype = kStaticBit;
  g.conaffinity = 0;
  g.group = group;
  g.rgba = rgba;
  return g;
}

scenes::Bounds MeshBounds(const scenes::TriangleMesh& mesh) {
  scenes::Bounds b;
  for (const core::Vec3f& v : mesh.vertices) b.Extend(v.cast<double>());
  return b;
}

// Bounding boxes of the connected pieces of a mesh (vertices joined by triangles).
std::vector<scenes::Bounds> PieceBounds(const scenes::TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    const int a = find(t[0]);
    parent[find(t[1])] = a;
    parent[find(t[2])] = a;
  }
  std::vector<int> piece_of(mesh.vertices.size(), -1);
  std::vector<scenes::Bounds> pieces;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int root = find(static_cast<int>(v));
    if (piece_of[root] < 0) {
      piece_of[root] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece_of[root]].Extend(mesh.vertices[v].cast<double>());
  }
  return pieces;
}

bool IsEnclosure(const scenes::StaticObject& object, const scenes::MaterialLibrary& materials) {
  using scenes::SemanticClass;
  const SemanticClass c = materials[object.material].semantic_class;
  if (c == SemanticClass::kRock) return object.name.rfind("muck_pile", 0) != 0;
  return c == SemanticClass::kFloor || c == SemanticClass::kWall || c == SemanticClass::kCeiling ||
         c == SemanticClass::kWindow || c == SemanticClass::kInfrastructure ||
         c == SemanticClass::kNone;
}

// Walls, end walls and roof around x in [0, length], y in [-width/2, width/2], z in [0, height].
void AddEnclosure(double length, double width, double height, MjcfWriter* writer) {
  const double t = 1.0;  // wall thickness
  const std::array<double, 4> rock = {0.45, 0.42, 0.38, 1};
  const double cx = 0.5 * length, h2 = 0.5 * height;
  for (int side : {-1, 1}) {
    writer->AddWorldGeom(
        Static(BoxGeom(side > 0 ? "wall_left" : "wall_right", Vec3(length + 2 * t, t, height),
                       Translation(Vec3(cx, side * (0.5 * width + 0.5 * t), h2))),
               kWallGroup, rock));
    writer->AddWorldGeom(
        Static(BoxGeom(side > 0 ? "wall_end" : "wall_start", Vec3(t, width, height),
                       Translation(Vec3(side > 0 ? length + 0.5 * t : -0.5 * t, 0, h2))),
               kWallGroup, rock));
  }
  writer->AddWorldGeom(Static(BoxGeom("roof", Vec3(length + 2 * t, width + 2 * t, t),
                                      Translation(Vec3(cx, 0, height + 0.5 * t))),
                              kRoofGroup, rock));
}

void AddPrimitives(const scenes::PrimitivesConfig& config, MjcfWriter* writer) {
  const std::array<double, 4> grey = {0.6, 0.6, 0.6, 1};
  for (const scenes::PrimitiveObjectConfig& o : config.objects) {
    const Transform X = core::MakeTransform(o.pose_m, o.rpy_deg);
    MjcfGeom g;
    if (o.shape == "box") {
      g = BoxGeom(o.name, o.size_m, X);
    } else if (o.shape == "sphere") {
      g = SphereGeom(o.name, 0.5 * o.size_m.x(), X);
    } else if (o.shape == "capsule") {
      g = CapsuleGeom(o.name, 0.5 * o.size_m.x(), std::max(1e-4, o.size_m.z() - o.size_m.x()), X);
    } else {
      // A plane (one-sided rectangle) as a 1 cm plate behind its face.
      g = BoxGeom(o.name, Vec3(o.size_m.x(), o.size_m.y(), 0.01),
                  X * Translation(Vec3(0, 0, -0.005)));
    }
    writer->AddWorldGeom(Static(g, kWallGroup, grey));
  }
}

// Boxes around the surface of a large piece: its triangles sampled at a fraction of the cell
// size and binned into cells of `cell_m`, one box per occupied cell (an arch set becomes a chain
// of boxes that leaves the drift open, where its bounding box would close it).
std::vector<scenes::Bounds> CellBounds(const scenes::TriangleMesh& mesh,
                                       const scenes::Bounds& piece, double cell_m) {
  std::map<std::array<int, 3>, scenes::Bounds> cells;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
               c = mesh.vertices[t[2]].cast<double>();
    if (!(piece.lo.x() <= a.x() && a.x() <= piece.hi.x() && piece.lo.y() <= a.y() &&
          a.y() <= piece.hi.y() && piece.lo.z() <= a.z() && a.z() <= piece.hi.z())) {
      continue;  // another piece of the same object
    }
    const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(2.0 * edge / cell_m)));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        const std::array<int, 3> key = {static_cast<int>(std::floor(p.x() / cell_m)),
                                        static_cast<int>(std::floor(p.y() / cell_m)),
                                        static_cast<int>(std::floor(p.z() / cell_m))};
        cells[key].Extend(p);
      }
    }
  }
  std::vector<scenes::Bounds> out;
  for (const auto& [key, b] : cells) out.push_back(b);
  return out;
}

// Static pieces go into jointless (fixed) bodies, one per kSlab_m of x: MuJoCo tests geom pairs
// only between bodies whose bounding boxes overlap, so the vehicle meets the few boxes near it
// instead of all of them.
void AddStaticPieces(const scenes::World& world, double max_height_m, MjcfWriter* writer) {
  constexpr double kSlab_m = 6.0;
  std::map<int, MjcfBody> slabs;
  const std::array<double, 4> colour = {0.55, 0.5, 0.35, 1};
  constexpr double kMinPiece_m = 0.1;    // smaller pieces (bolts) are left out
  constexpr double kLargePiece_m = 1.0;  // larger ones become cells of
  constexpr double kCell_m = 1.0;
  for (const scenes::StaticObject& object : world.statics) {
    if (IsEnclosure(object, world.materials)) continue;
    int k = 0;
    for (const scenes::Bounds& piece : PieceBounds(object.mesh)) {
      const Vec3 size = piece.hi - piece.lo;
      if (size.maxCoeff() < kMinPiece_m) continue;
      std::vector<scenes::Bounds> boxes = {piece};
      if (size.maxCoeff() > kLargePiece_m) boxes = CellBounds(object.mesh, piece, kCell_m);
      for (const scenes::Bounds& b : boxes) {
        if (b.lo.z() > max_height_m) continue;  // out of the vehicle's reach
        const Vec3 padded = (b.hi - b.lo).cwiseMax(Vec3::Constant(0.02));
        const Vec3 centre = 0.5 * (b.lo + b.hi);
        MjcfBody& slab = slabs[static_cast<int>(std::floor(centre.x() / kSlab_m))];
        slab.geoms.push_back(
            Static(BoxGeom(object.name + "_" + std::to_string(k++), padded, Translation(centre)),
                   kWallGroup, colour));
      }
    }
  }
  for (auto& [index, body] : slabs) {
    body.name = "statics_" + std::to_string(index);
    writer->AddBody(body);
  }
}

}  // namespace

VehicleMass VehicleMassOf(scenes::VehicleType type) {
  switch (type) {
    case scenes::VehicleType::kLhd:
      return {11000, 250, 0.9};
    case scenes::VehicleType::kUtility:
      return {3500, 60, 0.8};
    case scenes::VehicleType::kOfficeRobot:
      return {40, 1, 0.3};
  }
  return {};
}

ProxyCapsule FitCapsule(const scenes::TriangleMesh& mesh) {
  const scenes::Bounds b = MeshBounds(mesh);
  const Vec3 size = b.hi - b.lo, centre = 0.5 * (b.lo + b.hi);
  int axis = 0;
  size.maxCoeff(&axis);
  const double other = std::max(size[(axis + 1) % 3], size[(axis + 2) % 3]);
  ProxyCapsule c;
  c.radius_m = std::max(0.005, 0.5 * other);
  const double half = std::max(0.0, 0.5 * size[axis] - c.radius_m);
  Vec3 d = Vec3::Zero();
  d[axis] = half;
  c.p0 = centre - d;
  c.p1 = centre + d;
  return c;
}

namespace {

// The model's options and the offscreen buffer for rendering it.
void SetUpWriter(const SimModelOptions& options, MjcfWriter* writer) {
  writer->SetTimestep(options.timestep_s);
  writer->SetCone("elliptic");
  MjcfVisual visual;
  visual.offscreen_width = 1280;
  visual.offscreen_height = 720;
  visual.offscreen_samples = 4;
  visual.znear_m = 0.05;
  visual.zfar_m = 500;
  writer->SetVisual(visual);
}

// Ground, sized to the world with room to drive out of it.
void AddGround(const scenes::World& world, const core::Scenario& scenario, MjcfWriter* writer) {
  const scenes::Bounds bounds = world.ComputeBounds();
  const Vec3 lo = bounds.Empty() ? Vec3(-50, -50, 0) : bounds.lo;
  const Vec3 hi = bounds.Empty() ? Vec3(50, 50, 0) : bounds.hi;
  const double friction = scenario.vehicle ? scenario.vehicle->friction : 1.0;
  MjcfGeom ground =
      PlaneGeom("ground", hi.x() - lo.x() + 200, hi.y() - lo.y() + 200,
                Translation(Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0)));
  ground.contype = kGroundBit;
  ground.conaffinity = 0;
  ground.friction = {friction, 0.005, 0.0001};
  ground.rgba = {0.3, 0.3, 0.32, 1};
  writer->AddWorldGeom(ground);
}

// Static proxies: the enclosure of a tunnel or office (from the world config), the primitives
// of a primitives world, else boxes around the world's static pieces.
void AddStaticProxies(const scenes::World& world, const core::WorldConfig& wc, MjcfWriter* writer) {
  if (wc.type == "mine_tunnel") {
    const auto c = scenes::GeneratorConfigAs<scenes::MineTunnelConfig>(wc);
    AddEnclosure(c.length_m, c.width_m, c.height_m, writer);
  } else if (wc.type == "office") {
    const auto c = scenes::GeneratorConfigAs<scenes::OfficeConfig>(wc);
    AddEnclosure(c.size_m.x(), c.size_m.y(), c.size_m.z(), writer);
  }
  if (wc.type == "primitives") {
    AddPrimitives(scenes::GeneratorConfigAs<scenes::PrimitivesConfig>(wc), writer);
  } else {
    // Nothing but the vehicle collides with statics: boxes above it are left out.
    double reach_m = 0;
    if (world.vehicle_actor >= 0) {
      for (const scenes::ActorPart& part : world.actors[world.vehicle_actor].parts) {
        reach_m = std::max(reach_m, MeshBounds(part.mesh).hi.z());
      }
    }
    AddStaticPieces(world, reach_m + 0.5, writer);
  }
}

// A mocap body holding the capsule of one person part.
MjcfBody PersonPartBody(const std::string& name, const ProxyCapsule& c) {
  MjcfBody body;
  body.name = name;
  body.mocap = true;
  // The capsule's z axis along p0 -> p1.
  Transform X_PG = Transform::Identity();
  const Vec3 axis = c.p1 - c.p0;
  if (axis.norm() > 1e-9) {
    X_PG.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
  }
  X_PG.translation() = 0.5 * (c.p0 + c.p1);
  MjcfGeom g = CapsuleGeom(body.name, c.radius_m, std::max(1e-4, axis.norm()), X_PG);
  g.contype = kPersonBit;
  g.conaffinity = kVehicleBit;
  g.gap_m = kDetectOnlyGap_m;
  g.group = kPersonGroup;
  g.rgba = {0.95, 0.55, 0.1, 1};
  body.geoms.push_back(g);
  return body;
}

// People: a mocap body per part. Returns the body name prefix of each actor ("" for actors that
// are not people).
std::vector<std::string> AddPeople(const scenes::World& world, MjcfWriter* writer, SimModel* sim) {
  sim->part_mocap.resize(world.actors.size());
  sim->part_capsule.resize(world.actors.size());
  std::vector<std::string> person_body_prefix(world.actors.size());
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const scenes::Actor& actor = world.actors[a];
    if (actor.kind != scenes::ActorKind::kPerson) continue;
    person_body_prefix[a] = "person_" + actor.name + "_";
    for (const scenes::ActorPart& part : actor.parts) {
      const ProxyCapsule c = FitCapsule(part.mesh);
      writer->AddBody(PersonPartBody(person_body_prefix[a] + part.name, c));
      sim->part_capsule[a].push_back(c);
    }
  }
  return person_body_prefix;
}

// The chassis: a free body at the start pose, with the mass of the vehicle less its wheels.
// `front_caster_x`: where a two-wheeled robot's front caster sits.
MjcfBody ChassisBody(const core::VehicleConfig& vc, const scenes::VehicleModel& vm,
                     const VehicleMass& mass, double front_caster_x) {
  MjcfBody chassis;
  chassis.name = "vehicle";
  chassis.X_PB = Translation(Vec3(vc.start_m.x(), vc.start_m.y(), 0));
  chassis.X_PB.linear() =
      Eigen::AngleAxisd(core::DegToRad(vc.heading_deg), Vec3::UnitZ()).toRotationMatrix();
  chassis.free_joint = true;
  const int n_wheels = static_cast<int>(vm.wheels.size());
  chassis.mass_kg = mass.total_kg - n_wheels * mass.wheel_kg;
  const Vec3 extent = vm.bounds.hi - vm.bounds.lo;
  chassis.inertia_size_m = extent;
  // A two-wheeled robot balances on its axle (x = 0) and a caster: its centre of mass lies
  // between them, half way to the front caster, so that it rests on the caster; others have
  // it at the middle of their bounds (inside the wheelbase).
  const double com_x =
      n_wheels < 3 ? 0.5 * front_caster_x : 0.5 * (vm.bounds.lo.x() + vm.bounds.hi.x());
  chassis.inertia_pos_m = Vec3(com_x, 0, mass.com_height_m);
  return chassis;
}

// A collision box per part that is not a wheel; the boxes (uncut) also go to sim->vehicle_boxes.
void AddChassisBoxes(const scenes::VehicleModel& vm, MjcfBody* chassis, SimModel* sim) {
  for (std::size_t p = 0; p < vm.parts.size(); ++p) {
    if (std::find(vm.wheels.begin(), vm.wheels.end(), static_cast<int>(p)) != vm.wheels.end()) {
      continue;
    }
    const scenes::Bounds b = MeshBounds(vm.parts[p].mesh);
    ProxyBox box;
    box.X_BB = vm.X_VP[p] * Translation(0.5 * (b.lo + b.hi));
    box.size_m = (b.hi - b.lo).cwiseMax(Vec3::Constant(0.01));
    // The collision box stops kChassisClearance_m above the ground plane (the rendered
    // office robot's body reaches down to z = 0 around its caster), so that it touches the
    // ground only when the vehicle tips, never while it drives level.
    ProxyBox collide = box;
    const double bottom = box.X_BB.translation().z() - 0.5 * box.size_m.z();
    if (bottom < kChassisClearance_m) {
      const double top = bottom + box.size_m.z();
      const double lo = std::min(kChassisClearance_m, top - 0.01);
      collide.size_m.z() = top - lo;
      collide.X_BB.translation().z() = 0.5 * (top + lo);
    }
    MjcfGeom g = BoxGeom("vehicle_" + vm.parts[p].name, collide.size_m, collide.X_BB);
    g.contype = kVehicleBit;
    g.conaffinity = kStaticBit | kPersonBit | kGroundBit;
    g.group = kVehicleGroup;
    g.rgba = {0.9, 0.75, 0.1, 1};
    chassis->geoms.push_back(g);
    sim->vehicle_boxes.push_back(box);
  }
}

// A frictionless caster under the front, where the centre of mass rests, keeps a two-wheeled
// robot level; a second one under the rear, 1 cm clear of the ground, stops it tipping
// backwards when it accelerates hard.
void AddCasters(const scenes::VehicleModel& vm, double front_caster_x, MjcfBody* chassis) {
  MjcfGeom caster = SphereGeom("vehicle_caster", 0.05, Translation(Vec3(front_caster_x, 0, 0.05)));
  caster.contype = kVehicleBit;
  caster.conaffinity = kGroundBit;
  caster.friction = {0, 0, 0};
  caster.condim = 1;  // frictionless whatever the ground's friction (priority over it)
  caster.priority = 1;
  caster.group = kVehicleGroup;
  chassis->geoms.push_back(caster);
  MjcfGeom rear = caster;
  rear.name = "vehicle_rear_caster";
  rear.X_BG = Translation(Vec3(0.75 * vm.bounds.lo.x(), 0, 0.06));
  chassis->geoms.push_back(rear);
}

// A wheel: a body hinged on its axle (y) holding a cylinder tyre; its bounding box also goes to
// sim->vehicle_boxes.
MjcfBody WheelBody(const scenes::VehicleModel& vm, int w, const VehicleMass& mass, double friction,
                   SimModel* sim) {
  const scenes::Bounds b = MeshBounds(vm.parts[w].mesh);
  const double width = b.hi.y() - b.lo.y();
  MjcfBody wheel;
  wheel.name = "vehicle_" + vm.parts[w].name;
  wheel.X_PB = vm.X_VP[w];
  wheel.mass_kg = mass.wheel_kg;
  wheel.inertia_size_m = Vec3(2 * vm.wheel_radius_m, width, 2 * vm.wheel_radius_m);
  wheel.hinges.push_back({wheel.name + "_axle", Vec3::UnitY()});
  Transform X_BG = Transform::Identity();
  X_BG.linear() = Eigen::AngleAxisd(-0.5 * core::kPi, Vec3::UnitX()).toRotationMatrix();
  MjcfGeom tyre;
  tyre.name = wheel.name;
  tyre.type = "cylinder";
  tyre.size = Vec3(vm.wheel_radius_m, 0.5 * width, 0);
  tyre.X_BG = X_BG;
  tyre.contype = kVehicleBit;
  tyre.conaffinity = kStaticBit | kPersonBit | kGroundBit;
  tyre.friction = {friction, 0.005, 0.0001};
  tyre.group = kVehicleGroup;
  tyre.rgba = {0.1, 0.1, 0.1, 1};
  wheel.geoms.push_back(tyre);
  ProxyBox box;
  box.X_BB = vm.X_VP[w] * Translation(0.5 * (b.lo + b.hi));
  box.size_m = b.hi - b.lo;
  sim->vehicle_boxes.push_back(box);
  return wheel;
}

// A rig mounted on the vehicle: a site and a camera on the chassis.
void AddRigCamera(const core::RigConfig& rig, MjcfBody* chassis) {
  const Transform X_VR = core::MakeTransform(rig.pose_m, rig.rpy_deg);
  chassis->sites.push_back({"rig", X_VR, 0.05});
  MjcfCamera camera;
  camera.name = "rig";
  camera.X_BC = X_VR;
  camera.X_BC.linear() = X_VR.linear() * core::R_BodyCamera();
  camera.fovy_deg = 50;
  chassis->cameras.push_back(camera);
}

// The vehicle: a free chassis with collision boxes (and casters when it has two wheels), a
// hinged body per wheel, and the rig camera when the rig rides on it.
void AddVehicle(const core::Scenario& scenario, const scenes::World& world, MjcfWriter* writer,
                SimModel* sim) {
  const core::VehicleConfig& vc = *scenario.vehicle;
  const scenes::VehicleType type = scenes::ParseVehicleType(vc.type, vc.where);
  sim->vehicle = scenes::MakeVehicle(type, world.materials);
  const VehicleMass mass = VehicleMassOf(type);
  const scenes::VehicleModel& vm = sim->vehicle;
  const double front_caster_x = 0.75 * vm.bounds.hi.x();
  MjcfBody chassis = ChassisBody(vc, vm, mass, front_caster_x);
  AddChassisBoxes(vm, &chassis, sim);
  if (vm.wheels.size() < 3) AddCasters(vm, front_caster_x, &chassis);
  for (int w : vm.wheels) chassis.children.push_back(WheelBody(vm, w, mass, vc.friction, sim));
  if (scenario.rig.mount == "vehicle") AddRigCamera(scenario.rig, &chassis);
  writer->AddBody(chassis);
}

// Addresses of the chassis and wheels in the compiled model, and the vehicle's total mass.
void FindVehicle(const mjModel* m, SimModel* sim) {
  sim->chassis_body = mj_name2id(m, mjOBJ_BODY, "vehicle");
  TOFIR_CHECK(sim->chassis_body >= 0);
  const int joint = m->body_jntadr[sim->chassis_body];
  sim->chassis_qpos = m->jnt_qposadr[joint];
  sim->chassis_dof = m->jnt_dofadr[joint];
  sim->mass_kg = 0;
  for (int b = sim->chassis_body; b < m->nbody; ++b) {
    if (b == sim->chassis_body || m->body_parentid[b] == sim->chassis_body) {
      sim->mass_kg += m->body_mass[b];
    }
  }
  for (int w : sim->vehicle.wheels) {
    const std::string name = "vehicle_" + sim->vehicle.parts[w].name;
    const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
    TOFIR_CHECK(body >= 0);
    const int j = m->body_jntadr[body];
    sim->wheel_body.push_back(body);
    sim->wheel_qpos.push_back(m->jnt_qposadr[j]);
    sim->wheel_dof.push_back(m->jnt_dofadr[j]);
    sim->wheel_inertia_kgm2 = m->body_inertia[3 * body + 1];
  }
  sim->rig_camera = mj_name2id(m, mjOBJ_CAMERA, "rig");
}

// Which geoms belong to the vehicle, and to which person; the mocap id of every person part.
void MapGeomsAndMocap(const scenes::World& world,
                      const std::vector<std::string>& person_body_prefix, const mjModel* m,
                      SimModel* sim) {
  sim->geom_person_actor.assign(m->ngeom, -1);
  sim->geom_vehicle.assign(m->ngeom, false);
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (sim->chassis_body >= 0 &&
        (body == sim->chassis_body || m->body_parentid[body] == sim->chassis_body)) {
      sim->geom_vehicle[g] = true;
    }
  }
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    for (const scenes::ActorPart& part : world.actors[a].parts) {
      if (person_body_prefix[a].empty()) break;
      const std::string name = person_body_prefix[a] + part.name;
      const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
      TOFIR_CHECK(body >= 0 && m->body_mocapid[body] >= 0);
      sim->part_mocap[a].push_back(m->body_mocapid[body]);
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] == body) sim->geom_person_actor[g] = static_cast<int>(a);
      }
    }
  }
}

}  // namespace

SimModel BuildSimModel(const scenes::World& world, const core::Scenario& scenario,
                       const SimModelOptions& options) {
  SimModel sim;
  const bool has_vehicle = scenario.vehicle && world.vehicle_actor >= 0;

  // The MJCF document: options, ground, static proxies, people, vehicle.
  MjcfWriter writer("tofir_" + scenario.name);
  SetUpWriter(options, &writer);
  AddGround(world, scenario, &writer);
  AddStaticProxies(world, scenario.world, &writer);
  const std::vector<std::string> person_body_prefix = AddPeople(world, &writer, &sim);
  if (has_vehicle) AddVehicle(scenario, world, &writer, &sim);

  // Compiled by MuJoCo.
  sim.xml = writer.Xml();
  sim.model = LoadModelFromXml(sim.xml);
  const mjModel* m = sim.model.get();

  // Addresses in the compiled model.
  if (has_vehicle) FindVehicle(m, &sim);
  MapGeomsAndMocap(world, person_body_prefix, m, &sim);
  sim.ground_geom = mj_name2id(m, mjOBJ_GEOM, "ground");
  sim.roof_group = kRoofGroup;
  return sim;
}

void SetMocapPoses(const SimModel& model, const scenes::WorldPose& pose, mjData* d) {
  for (std::size_t a = 0; a < model.part_mocap.size(); ++a) {
    for (std::size_t p = 0; p < model.part_mocap[a].size(); ++p) {
      const int id = model.part_mocap[a][p];
      const core::Transform& X = pose.X_WP[a][p];
      const Eigen::Quaterniond q(X.linear());
      for (int i = 0; i < 3; ++i) d->mocap_pos[3 * id + i] = X.translation()[i];
      d->mocap_quat[4 * id + 0] = q.w();
      d->mocap_quat[4 * id + 1] = q.x();
      d->mocap_quat[4 * id + 2] = q.y();
      d->mocap_quat[4 * id + 3] = q.z();
    }
  }
}

}  // namespace tofir::sim
