// Tests of the ground-truth camera: an analytic wall (inline primitives YAML), the distortion
// model, range limits, determinism across thread counts, the millimetre conversion, and an
// independent cross-check of the whole depth image against an OpenGL depth buffer rendered by
// MuJoCo through OSMesa.
#include "sensor_models/ground_truth/ground_truth_camera.h"
#include "tests/inline_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"
#include "scenes/world/mesh.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sim/mjcf_writer.h"
#include "sim/offscreen_renderer.h"

namespace tofir::sensors {
namespace {

using core::CameraIntrinsics;
using core::MakeTransform;
using core::Transform;
using core::Vec2;
using core::Vec3;
using scenes::MakeBox;
using scenes::MakePlane;
using scenes::MakeSphere;
using scenes::SemanticClass;
using scenes::World;

World MakeEmptyWorld() {
  World w;
  w.type = "primitives";
  scenes::Material rock;
  rock.name = "rock";
  rock.semantic_class = SemanticClass::kRock;
  w.materials.Add(rock);
  scenes::Material skin;
  skin.name = "skin";
  skin.semantic_class = SemanticClass::kPerson;
  w.materials.Add(skin);
  return w;
}

void AddStatic(World* w, const std::string& name, scenes::TriangleMesh mesh, const Transform& X_WO,
               int material, uint16_t instance_id) {
  mesh.Transform(X_WO);
  scenes::StaticObject s;
  s.name = name;
  s.mesh = std::move(mesh);
  s.material = material;
  s.instance_id = instance_id;
  w->statics.push_back(std::move(s));
}

// A camera at the world origin looking along +x (a body frame looking along +x carries the
// OpenCV camera through R_BodyCamera), optionally turned by rpy.
Transform CameraPose(const Vec3& position, const Vec3& rpy_deg) {
  Transform X = MakeTransform(position, rpy_deg);
  X.linear() = X.linear() * core::R_BodyCamera();
  return X;
}

// The SR4000's 176 x 144 camera.
CameraIntrinsics Sr4000() { return CameraIntrinsics::FromFov(176, 144, 43.6, 34.6); }

// A rock wall whose front face is at exactly x = 2.000 (a 0.1 m box centred at 2.05), far wider
// than the view; its instance id is 1 (the first object).
World WallWorld() {
  return testing::PrimitivesWorld(R"(
  objects:
    - {name: wall, shape: box, size_m: [0.1, 8, 8], pose_m: [2.05, 0, 0], material: rock}
)");
}

TEST(GroundTruthCameraTest, WallAtTwoMetres) {
  const World world = WallWorld();
  scenes::RayScene scene(world);
  const CameraIntrinsics k = Sr4000();
  GroundTruthCamera camera(k, 20.0);
  GroundTruthImages gt;
  camera.Render(scene, CameraPose(Vec3::Zero(), Vec3::Zero()), 2, &gt);
  ASSERT_EQ(gt.depth_m.width(), 176);
  ASSERT_EQ(gt.depth_m.height(), 144);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      // z-depth is 2.000 everywhere; radial distance 2 sqrt(1 + x^2 + y^2) with (x, y) the
      // normalised coordinates. Float32 distances of ~2.3 m: a few ulp (2.4e-7 m) of error.
      const double x = (u - k.cx) / k.fx, y = (v - k.cy) / k.fy;
      ASSERT_NEAR(gt.depth_m.at(u, v), 2.0, 2e-6) << u << "," << v;
      ASSERT_NEAR(gt.distance_m.at(u, v), 2.0 * std::sqrt(1 + x * x + y * y), 2e-6);
      ASSERT_EQ(gt.instance.at(u, v), 1);
      ASSERT_EQ(gt.semantic_class.at(u, v), static_cast<uint8_t>(SemanticClass::kRock));
      // The wall faces the camera: normal (0, 0, -1) in the camera frame.
      ASSERT_NEAR(gt.normal_C.at(u, v, 2), -1.0, 1e-6);
    }
  }
  const core::ImageU16 mm = MetresToMillimetres(gt.depth_m);
  for (uint16_t value : mm.values()) ASSERT_EQ(value, 2000);
}

// Rays go through the distorted pinhole model: the hit point of pixel (u, v) projects back to
// (u, v). The tolerance is the convergence of the fixed-point undistortion (20 iterations for
// this moderate barrel distortion converge to < 1e-6 px) plus float32 hit distances.
TEST(GroundTruthCameraTest, RaysFollowTheDistortionModel) {
  const World world = WallWorld();
  scenes::RayScene scene(world);
  CameraIntrinsics k = Sr4000();
  k.distortion = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  GroundTruthCamera camera(k, 20.0);
  GroundTruthImages gt;
  camera.Render(scene, CameraPose(Vec3::Zero(), Vec3::Zero()), 1, &gt);
  double worst_px = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 dir = k.RayDirection(Vec2(u, v));
      const Vec3 p_C = dir * gt.distance_m.at(u, v);
      // On the wall z = 2 (depth), whatever the distortion.
      ASSERT_NEAR(gt.depth_m.at(u, v), 2.0, 2e-6);
      Vec2 pixel;
      ASSERT_TRUE(k.Project(p_C, &pixel));
      worst_px = std::max(worst_px, (pixel - Vec2(u, v)).norm());
    }
  }
  EXPECT_LT(worst_px, 1e-3);
  // Barrel distortion widens the view: the corner pixel sees farther out than without it.
  const CameraIntrinsics ideal = Sr4000();
  EXPECT_GT(k.RayDirection(Vec2(0, 0)).head<2>().norm() / k.RayDirection(Vec2(0, 0)).z(),
            ideal.RayDirection(Vec2(0, 0)).head<2>().norm() / ideal.RayDirection(Vec2(0, 0)).z());
}

TEST(GroundTruthCameraTest, NothingBeyondMaxRange) {
  const World world = WallWorld();
  scenes::RayScene scene(world);
  GroundTruthCamera camera(Sr4000(), 1.5);  // the wall is at 2 m
  GroundTruthImages gt;
  camera.Render(scene, CameraPose(Vec3::Zero(), Vec3::Zero()), 2, &gt);
  for (std::size_t i = 0; i < gt.depth_m.size(); ++i) {
    ASSERT_TRUE(std::isnan(gt.depth_m.data()[i]));
    ASSERT_TRUE(std::isnan(gt.distance_m.data()[i]));
    ASSERT_EQ(gt.instance.data()[i], scenes::kNoInstance);
    ASSERT_EQ(gt.semantic_class.data()[i], 0);
  }
  const core::ImageU16 mm = MetresToMillimetres(gt.distance_m);
  for (uint16_t value : mm.values()) ASSERT_EQ(value, 0);
}

TEST(GroundTruthCameraTest, MillimetreConversion) {
  core::ImageF m(7, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float values[7] = {nan, -1.0f, 0.0004f, 1.2344f, 1.2346f, 65.535f, 70.0f};
  for (int i = 0; i < 7; ++i) m.at(i, 0) = values[i];
  const core::ImageU16 mm = MetresToMillimetres(m);
  const uint16_t expected[7] = {0, 0, 0, 1234, 1235, 65535, 65535};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(mm.at(i, 0), expected[i]) << i;
}

// A scene with statics and an actor, seen by a distorted camera: rendering with 1 and with 2
// threads gives identical bytes in every product.
TEST(GroundTruthCameraTest, DeterministicAcrossThreadCounts) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "floor", MakePlane(30, 30), MakeTransform(Vec3(0, 0, -1), Vec3::Zero()), 0, 1);
  AddStatic(&w, "sphere", MakeSphere(0.7, 40, 20), MakeTransform(Vec3(4, 0.8, 0), Vec3::Zero()), 0,
            2);
  AddStatic(&w, "box", MakeBox(Vec3(1, 1, 1)), MakeTransform(Vec3(6, -1, 0.2), Vec3(5, 10, 35)), 0,
            3);
  scenes::Actor person;
  person.name = "person";
  person.instance_id = 1000;
  scenes::ActorPart torso;
  torso.name = "torso";
  torso.mesh = scenes::MakeCapsule(0.2, 0.8, 16, 6);
  torso.material = 1;
  person.parts.push_back(torso);
  w.actors.push_back(person);
  scenes::RayScene scene(w);
  scenes::WorldPose t0, t1;
  t0.X_WP = {{MakeTransform(Vec3(3, -0.5, 0), Vec3::Zero())}};
  t1.X_WP = {{MakeTransform(Vec3(3, -0.3, 0), Vec3(0, 0, 20))}};
  scene.SetPose(t0, &t1);

  CameraIntrinsics k = CameraIntrinsics::FromFov(181, 97, 70, 40);  // not multiples of 4
  k.distortion = {-0.1, 0.01, 0, 0, 0};
  GroundTruthCamera camera(k, 12.0);
  const Transform X_WC = CameraPose(Vec3(0, 0, 0.3), Vec3(0, 8, -4));
  GroundTruthImages a, b;
  camera.Render(scene, X_WC, 1, &a, 0.4f);
  camera.Render(scene, X_WC, 2, &b, 0.4f);
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), x.size() * sizeof(*x.data())) == 0;
  };
  EXPECT_TRUE(same(a.depth_m, b.depth_m));
  EXPECT_TRUE(same(a.distance_m, b.distance_m));
  EXPECT_TRUE(same(a.normal_C, b.normal_C));
  EXPECT_TRUE(same(a.instance, b.instance));
  EXPECT_TRUE(same(a.semantic_class, b.semantic_class));
  EXPECT_TRUE(same(MetresToMillimetres(a.depth_m), MetresToMillimetres(b.depth_m)));

  // The scene is really in view: every instance, and some pixels with nothing.
  std::set<uint16_t> seen(a.instance.values().begin(), a.instance.values().end());
  EXPECT_EQ(seen, (std::set<uint16_t>{0, 1, 2, 3, 1000}));
  // MakeRays returns exactly the rays Render traces.
  std::vector<scenes::Ray> rays;
  std::vector<int> pixels;
  camera.MakeRays(X_WC, 0.4f, &rays, &pixels);
  ASSERT_EQ(rays.size(), static_cast<std::size_t>(k.width * k.height));
  for (std::size_t i = 0; i < rays.size(); i += 97) {
    const scenes::RayHit h = scene.Intersect(rays[i]);
    const float d = a.distance_m.data()[pixels[i]];
    if (std::isnan(d)) {
      EXPECT_FALSE(h.Hit());
    } else {
      EXPECT_NEAR(h.distance_m, d, 1e-5);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Cross-check against OpenGL: MuJoCo renders the same triangles (as mesh geoms) through OSMesa
// from a camera with the GT camera's intrinsics, and the linearised depth buffer is compared with
// the Embree z-depth pixel by pixel.
//
// Conventions that must agree: OpenGL samples depth at pixel centres (x + 0.5, y + 0.5) of a
// window spanning [0, W]; OpenCV puts pixel u's centre at u with cx = W/2 - 0.5 — the same
// points. MuJoCo's fixed camera has fx = fy (fovy sets fy, the aspect sets x), so the GT camera
// is built with the same fy and hfov = 2 atan((W/2) / fy). Multisampling is off, so the depth is
// the centre sample, and rows come back bottom-up (flipped by OffscreenRenderer).
//
// Tolerance: the depth buffer stores d = (1/n - 1/z) / (1/n - 1/f) in 24 bits, a step of 2^-24;
// dz/dd = z^2 (f - n) / (f n), so one step is z^2 (f - n) / (f n) 2^-24 (4.3e-5 m at z = 6 m for
// n = 0.05 m, f = 20 m). The rasteriser interpolates d in float32 (another ulp of ~1, 6e-8) and
// vertices are float32 on both sides (<1e-6 m here), so 4 steps + 1e-5 m bounds the difference.
// Pixels whose 3 x 3 neighbourhood sees another object or nothing are silhouette pixels, where a
// sub-pixel difference in edge rules flips the object seen; they are excluded.
TEST(GroundTruthCameraOpenGlCrossCheck, DepthMatchesMujocoOsmesaDepthBuffer) {
  constexpr int W = 160, H = 120;
  constexpr double kFovyDeg = 45.0;
  constexpr double kNear = 0.05, kFar = 20.0;
  const double fy = 0.5 * H / std::tan(0.5 * core::DegToRad(kFovyDeg));
  const double hfov_deg = core::RadToDeg(2 * std::atan(0.5 * W / fy));
  const CameraIntrinsics k = CameraIntrinsics::FromFov(W, H, hfov_deg, kFovyDeg);
  ASSERT_NEAR(k.fx, fy, 1e-9);

  // The scene: a wall that does not fill the view (so some pixels see nothing), a floor seen at
  // grazing angles (sensitive to half-pixel errors), a rotated box, a sphere and a capsule.
  World w = MakeEmptyWorld();
  AddStatic(&w, "wall", MakeBox(Vec3(0.1, 4, 2.5)), MakeTransform(Vec3(6, 0.8, 0.4), Vec3::Zero()),
            0, 1);
  AddStatic(&w, "floor", MakeBox(Vec3(12, 8, 0.1)), MakeTransform(Vec3(5, 0, -1.05), Vec3::Zero()),
            0, 2);
  AddStatic(&w, "box", MakeBox(Vec3(0.8, 0.6, 0.9)),
            MakeTransform(Vec3(3.2, 0.6, -0.3), Vec3(10, 15, 35)), 0, 3);
  AddStatic(&w, "sphere", MakeSphere(0.5, 32, 16), MakeTransform(Vec3(4, -1.1, 0), Vec3::Zero()), 0,
            4);
  AddStatic(&w, "capsule", scenes::MakeCapsule(0.2, 0.7, 24, 6),
            MakeTransform(Vec3(2.4, -0.2, -0.5), Vec3(40, 20, 0)), 0, 5);
  scenes::RayScene scene(w);
  const Transform X_WC = CameraPose(Vec3(0, 0, 0.2), Vec3(2, 6, 4));

  GroundTruthCamera camera(k, 100.0);
  GroundTruthImages gt;
  camera.Render(scene, X_WC, 2, &gt);

  // The same triangles (world frame) as MuJoCo mesh geoms at the identity pose.
  sim::MjcfWriter writer("gl_cross_check");
  sim::MjcfVisual visual;
  visual.offscreen_width = W;
  visual.offscreen_height = H;
  visual.znear_m = kNear;
  visual.zfar_m = kFar;
  writer.SetVisual(visual);
  for (const scenes::StaticObject& s : w.statics) {
    writer.AddMesh(s.name, s.mesh);
    writer.AddWorldGeom(sim::MeshGeom(s.name, s.name, Transform::Identity()));
  }
  sim::MjcfCamera mj_camera;
  mj_camera.name = "gt";
  mj_camera.X_BC = X_WC;
  mj_camera.fovy_deg = kFovyDeg;
  writer.AddWorldCamera(mj_camera);
  sim::ModelPtr model = sim::LoadModelFromXml(writer.Xml());
  sim::DataPtr data = sim::MakeData(model.get());
  mj_forward(model.get(), data.get());
  sim::OffscreenRenderer renderer(model.get(), W, H);
  sim::RenderedImage gl;
  renderer.RenderCamera(data.get(), 0, &gl);
  ASSERT_NEAR(gl.znear_m, kNear, 1e-6);
  ASSERT_NEAR(gl.zfar_m, kFar, 1e-4);

  int compared = 0, background = 0, silhouette = 0;
  double worst_steps = 0, worst_m = 0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      bool edge = false;
      for (int dv = -1; dv <= 1 && !edge; ++dv) {
        for (int du = -1; du <= 1 && !edge; ++du) {
          const int uu = std::clamp(u + du, 0, W - 1), vv = std::clamp(v + dv, 0, H - 1);
          edge = gt.instance.at(uu, vv) != gt.instance.at(u, v);
        }
      }
      if (edge) {
        ++silhouette;
        continue;
      }
      const float z_embree = gt.depth_m.at(u, v);
      const float z_gl = gl.depth_m.at(u, v);
      if (std::isnan(z_embree)) {
        ASSERT_TRUE(std::isnan(z_gl)) << "GL sees depth " << z_gl << " at " << u << "," << v;
        ++background;
        continue;
      }
      ASSERT_FALSE(std::isnan(z_gl)) << "GL sees nothing at " << u << "," << v;
      const double z = z_embree;
      const double step = z * z * (kFar - kNear) / (kFar * kNear) * std::ldexp(1.0, -24);
      const double diff = std::abs(static_cast<double>(z_gl) - z);
      EXPECT_LE(diff, 4 * step + 1e-5) << "pixel " << u << "," << v << " z " << z;
      worst_steps = std::max(worst_steps, diff / step);
      worst_m = std::max(worst_m, diff);
      ++compared;
    }
  }
  RecordProperty("worst_depth_steps", std::to_string(worst_steps));
  RecordProperty("worst_depth_m", std::to_string(worst_m));
  std::printf(
      "GL cross-check: %d pixels compared, %d background, %d silhouette; worst %.3g m "
      "(%.2f depth steps)\n",
      compared, background, silhouette, worst_m, worst_steps);
  EXPECT_GT(compared, W * H / 2);
  EXPECT_GT(background, 100);
}

}  // namespace
}  // namespace tofir::sensors
