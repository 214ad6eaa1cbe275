// Tests of the MJCF writer and in-memory loading: what is written is what MuJoCo compiles, with
// tofir's size and frame conventions converted to MuJoCo's.
#include "sim/mjcf_writer.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/math.h"
#include "scenes/world/mesh.h"

namespace tofir::sim {
namespace {

using core::MakeTransform;
using core::Transform;
using core::Vec3;

TEST(MjcfWriterTest, PrimitivesBodiesAndCamerasCompile) {
  MjcfWriter writer("test \"model\" <&>");  // names are escaped
  writer.AddWorldGeom(
      BoxGeom("box", Vec3(1.0, 0.4, 0.2), MakeTransform(Vec3(1, 2, 3), Vec3(0, 0, 90))));
  writer.AddWorldGeom(PlaneGeom("floor", 10, 6, Transform::Identity()));
  writer.AddMesh("cube", scenes::MakeBox(Vec3(0.5, 0.5, 0.5)));
  writer.AddWorldGeom(MeshGeom("cube", "cube", MakeTransform(Vec3(-1, 0, 0.25), Vec3::Zero())));
  MjcfBody cart;
  cart.name = "cart";
  cart.X_PB = MakeTransform(Vec3(0, 0, 1), Vec3::Zero());
  cart.free_joint = true;
  cart.mass_kg = 20;
  cart.geoms.push_back(CapsuleGeom("pole", 0.05, 0.8, Transform::Identity()));
  MjcfBody walker;
  walker.name = "walker";
  walker.mocap = true;
  walker.geoms.push_back(SphereGeom("head", 0.1, Transform::Identity()));
  MjcfCamera cam;
  cam.name = "front";
  // An OpenCV camera looking along world +x.
  cam.X_BC.linear() = core::R_BodyCamera();
  cam.fovy_deg = 40;
  writer.AddWorldCamera(cam);
  writer.AddBody(cart);
  writer.AddBody(walker);
  ModelPtr m = LoadModelFromXml(writer.Xml());
  EXPECT_EQ(m->ngeom, 5);  // box, floor, cube, pole, head
  EXPECT_EQ(m->nbody, 3);  // world, cart, walker
  EXPECT_EQ(m->nmocap, 1);
  EXPECT_EQ(m->njnt, 1);
  EXPECT_NEAR(m->body_mass[1], 20, 1e-9);
  ASSERT_EQ(m->ncam, 1);
  EXPECT_NEAR(m->cam_fovy[0], 40, 1e-9);

  DataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());
  // Half-extents: tofir's full size (1.0, 0.4, 0.2) is MuJoCo's (0.5, 0.2, 0.1).
  EXPECT_NEAR(m->geom_size[0], 0.5, 1e-12);
  EXPECT_NEAR(m->geom_size[1], 0.2, 1e-12);
  EXPECT_NEAR(m->geom_size[2], 0.1, 1e-12);
  // Capsule: radius and half-length.
  EXPECT_NEAR(m->geom_size[3 * 3 + 0], 0.05, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * 3 + 1], 0.4, 1e-12);
  // The box is at (1, 2, 3) turned 90 deg: its local x runs along world y.
  EXPECT_NEAR(d->geom_xpos[0], 1, 1e-12);
  EXPECT_NEAR(d->geom_xpos[2], 3, 1e-12);
  EXPECT_NEAR(d->geom_xmat[3], 1, 1e-12);  // row 1 (world y), column 0 (local x)
  // MuJoCo's camera looks along its -z with y up: -z is world +x, y is world +z.
  EXPECT_NEAR(d->cam_xmat[2], -1, 1e-12);  // row 0 (world x), column 2 (camera z)
  EXPECT_NEAR(d->cam_xmat[7], 1, 1e-12);   // row 2 (world z), column 1 (camera y)
  // A mesh geom keeps its world placement although MuJoCo recentres the mesh.
  EXPECT_NEAR(d->geom_xpos[2 * 3 + 0], -1, 1e-6);
  EXPECT_NEAR(d->geom_xpos[2 * 3 + 2], 0.25, 1e-6);
}

TEST(MjcfWriterTest, CompilerErrorsBecomeCoreErrors) {
  try {
    LoadModelFromXml("<mujoco><worldbody><geom type=\"box\" size=\"1 1\"/></wrongtag></mujoco>");
    FAIL() << "expected core::Error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo cannot compile the model"), std::string::npos)
        << e.what();
  }
  MjcfWriter writer("w");
  scenes::TriangleMesh open = scenes::MakePlane(1, 1);  // two triangles: not a closed mesh
  EXPECT_THROW(writer.AddMesh("open", open), core::Error);
}

}  // namespace
}  // namespace tofir::sim
