// Writing MJCF (MuJoCo's XML model format) from tofir geometry, and loading it back into MuJoCo
// 2.2.2 from memory. Used by the simulation (the MuJoCo model generated from the World) and by
// the independent cross-checks of the ray scene (mj_ray, MuJoCo's OpenGL renderer).
//
// Conventions: tofir primitives (scenes/world/mesh.h) give full extents; MJCF sizes are
// half-extents. The helpers below (BoxGeom, SphereGeom, ...) take tofir's convention and convert.
// Transforms are written as pos + quat (w x y z) with 17 significant digits, mesh vertices with 9
// (exact for float), so what MuJoCo sees is bit-for-bit the geometry Embree sees.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "scenes/world/mesh.h"

namespace tofir::sim {

struct MjcfGeom {
  std::string name;                      // optional
  std::string type = "box";              // box | sphere | capsule | cylinder | plane | mesh
  core::Vec3 size = core::Vec3::Zero();  // MJCF `size` (half-extents; unused entries ignored)
  core::Transform X_BG = core::Transform::Identity();  // geom in its body (or world)
  std::string mesh;                                    // mesh asset name when type == mesh
  std::array<double, 4> rgba = {0.7, 0.7, 0.7, 1.0};
  int group = 0;    // visibility group
  int contype = 1;  // collision bitmasks
  int conaffinity = 1;
  std::array<double, 3> friction = {1.0, 0.005, 0.0001};  // sliding, torsional, rolling
  double margin_m = 0;  // contacts are detected below this distance
  double gap_m = 0;     // ... and act only below margin - gap (gap > margin: never, detect only)
  // Contact dimensionality (1: frictionless) and priority: of two touching geoms, the one with
  // the higher priority sets the contact's condim and friction (MuJoCo otherwise takes the
  // larger of each). 0 / 0: not written (MuJoCo's defaults, condim 3, priority 0).
  int condim = 0;
  int priority = 0;
};

// A hinge joint of a body (rotation about `axis` through the body origin).
struct MjcfHinge {
  std::string name;
  core::Vec3 axis = core::Vec3::UnitZ();  // in the body frame
};

// A named point on a body (e.g. the rig on the vehicle).
struct MjcfSite {
  std::string name;
  core::Transform X_BS = core::Transform::Identity();
  double size_m = 0.05;
};

struct MjcfCamera {
  std::string name;
  // The camera in its body (or world), in tofir's OpenCV convention (x right, y down, z
  // forward); the writer converts to MuJoCo's (x right, y up, looking along -z).
  core::Transform X_BC = core::Transform::Identity();
  double fovy_deg = 45.0;  // vertical field of view; MuJoCo uses fx = fy
};

struct MjcfBody {
  std::string name;
  core::Transform X_PB = core::Transform::Identity();  // body in its parent
  bool mocap = false;       // kinematic body driven through mjData::mocap_pos/quat
  bool free_joint = false;  // a 6-DoF free joint
  double mass_kg = 0;       // > 0: explicit inertial (box-like inertia of `inertia_size_m`)
  core::Vec3 inertia_size_m = core::Vec3(0.1, 0.1, 0.1);
  core::Vec3 inertia_pos_m = core::Vec3::Zero();  // centre of mass in the body frame
  std::vector<MjcfHinge> hinges;
  std::vector<MjcfSite> sites;
  std::vector<MjcfGeom> geoms;
  std::vector<MjcfCamera> cameras;
  std::vector<MjcfBody> children;
};

// Rendering settings written into <visual> and <statistic>.
struct MjcfVisual {
  int offscreen_width = 640;  // size of MuJoCo's offscreen framebuffer
  int offscreen_height = 480;
  int offscreen_samples = 0;  // 0: no multisampling, so depth is sampled at pixel centres
  double znear_m = 0.05;      // clip planes in metres (written relative to extent_m)
  double zfar_m = 100.0;
  double extent_m = 1.0;  // <statistic extent>; MuJoCo scales znear/zfar by it
  bool headlight = true;
};

class MjcfWriter {
 public:
  explicit MjcfWriter(std::string model_name);

  void SetVisual(const MjcfVisual& visual) { visual_ = visual; }
  void SetTimestep(double timestep_s) { timestep_s_ = timestep_s; }
  // Friction cone: "pyramidal" (MuJoCo's default) or "elliptic" (exact Coulomb).
  void SetCone(const std::string& cone) { cone_ = cone; }
  // A mesh asset from a triangle mesh (vertices in the mesh frame). MuJoCo needs a closed mesh
  // with positive volume (it computes the inertia); tofir meshes are counter-clockwise outside.
  void AddMesh(const std::string& name, const scenes::TriangleMesh& mesh);
  // A geom fixed in the world (on <worldbody>).
  void AddWorldGeom(const MjcfGeom& geom) { world_geoms_.push_back(geom); }
  void AddWorldCamera(const MjcfCamera& camera) { world_cameras_.push_back(camera); }
  void AddBody(const MjcfBody& body) { bodies_.push_back(body); }

  std::string Xml() const;

 private:
  struct MeshAsset {
    std::string name;
    scenes::TriangleMesh mesh;
  };
  std::string model_name_;
  MjcfVisual visual_;
  double timestep_s_ = 0.002;
  std::string cone_ = "pyramidal";
  std::vector<MeshAsset> meshes_;
  std::vector<MjcfGeom> world_geoms_;
  std::vector<MjcfCamera> world_cameras_;
  std::vector<MjcfBody> bodies_;
};

// Geoms in tofir's size conventions (scenes/world/mesh.h), placed by X_BG.
MjcfGeom BoxGeom(const std::string& name, const core::Vec3& size_m, const core::Transform& X_BG);
MjcfGeom SphereGeom(const std::string& name, double radius_m, const core::Transform& X_BG);
// Capsule along the geom's z: `length_m` between the hemisphere centres (as MakeCapsule).
MjcfGeom CapsuleGeom(const std::string& name, double radius_m, double length_m,
                     const core::Transform& X_BG);
// Rectangle in the geom's z = 0 plane facing +z, size x by y (as MakePlane). MuJoCo planes are
// one-sided for mj_ray: only rays coming from +z hit them.
MjcfGeom PlaneGeom(const std::string& name, double size_x_m, double size_y_m,
                   const core::Transform& X_BG);
MjcfGeom MeshGeom(const std::string& name, const std::string& mesh, const core::Transform& X_BG);

// Owning pointers for MuJoCo's C structures.
struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles an MJCF document held in memory (through MuJoCo's virtual file system, no temporary
// files). Compiler errors become core::Error carrying MuJoCo's message.
ModelPtr LoadModelFromXml(const std::string& xml);
DataPtr MakeData(const mjModel* model);

}  // namespace tofir::sim
