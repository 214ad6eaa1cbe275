// Tests of the Embree ray scene: analytic scenes (a wall at a known distance, a moving actor),
// determinism of batch queries, error handling, and an independent cross-check against MuJoCo's
// own ray caster (mj_ray) on the same primitives.
#include "scenes/world/ray_scene.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/math.h"
#include "core/rng.h"
#include "scenes/world/mesh.h"
#include "scenes/world/shapes.h"
#include "scenes/world/world.h"
#include "sim/mjcf_writer.h"

namespace tofir::scenes {
namespace {

using core::MakeTransform;
using core::Transform;
using core::Vec3;
using core::Vec3f;

// A world with two materials: 0 = rock (class rock), 1 = skin (class person).
World MakeEmptyWorld() {
  World w;
  w.type = "primitives";
  Material rock;
  rock.name = "rock";
  rock.semantic_class = SemanticClass::kRock;
  w.materials.Add(rock);
  Material skin;
  skin.name = "skin";
  skin.semantic_class = SemanticClass::kPerson;
  w.materials.Add(skin);
  return w;
}

void AddStatic(World* w, const std::string& name, TriangleMesh mesh, const Transform& X_WO,
               int material, uint16_t instance_id) {
  mesh.Transform(X_WO);
  StaticObject s;
  s.name = name;
  s.mesh = std::move(mesh);
  s.material = material;
  s.instance_id = instance_id;
  w->statics.push_back(std::move(s));
}

Ray MakeRay(const Vec3& origin, const Vec3& direction, float time = 0) {
  Ray r;
  r.origin_W = origin.cast<float>();
  r.direction_W = direction.normalized().cast<float>();
  r.time = time;
  return r;
}

// Field-by-field identity of two hits (floats compared by bits; RayHit has padding bytes).
bool SameHit(const RayHit& a, const RayHit& b) {
  auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof(u));
    return u;
  };
  for (int k = 0; k < 3; ++k) {
    if (bits(a.normal_W[k]) != bits(b.normal_W[k])) return false;
    if (bits(a.shading_normal_W[k]) != bits(b.shading_normal_W[k])) return false;
  }
  return bits(a.distance_m) == bits(b.distance_m) && a.material == b.material &&
         a.instance_id == b.instance_id && a.static_index == b.static_index && a.actor == b.actor &&
         a.part == b.part && a.semantic_class == b.semantic_class && a.primitive == b.primitive;
}

// Two hits of one triangle agree up to rounding (one from the BVH, one without).
void ExpectNearHit(const RayHit& a, const RayHit& b) {
  EXPECT_NEAR(a.distance_m, b.distance_m, 1e-5 * std::max(1.0f, a.distance_m));
  EXPECT_LT((a.normal_W - b.normal_W).norm(), 1e-5);
  EXPECT_LT((a.shading_normal_W - b.shading_normal_W).norm(), 1e-5);
  EXPECT_EQ(a.primitive, b.primitive);
  EXPECT_EQ(a.static_index, b.static_index);
  EXPECT_EQ(a.actor, b.actor);
  EXPECT_EQ(a.part, b.part);
  EXPECT_EQ(a.instance_id, b.instance_id);
  EXPECT_EQ(a.material, b.material);
}

// Pose of a world with one actor of one part.
WorldPose OnePartPose(const Transform& X_WP) {
  WorldPose pose;
  pose.X_WP = {{X_WP}};
  return pose;
}

// A 0.1 m thick wall whose front face is the plane x = 2.000, seen from the origin.
TEST(RaySceneTest, WallAtTwoMetres) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "wall", MakeBox(Vec3(0.1, 8, 8)), MakeTransform(Vec3(2.05, 0, 0), Vec3::Zero()), 0,
            7);
  RayScene scene(w);
  EXPECT_EQ(scene.triangle_count(), 12u);

  const RayHit h = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX()));
  ASSERT_TRUE(h.Hit());
  // Front face at x = 2.000 stored in float: |error| <= ulp(2) = 2.4e-7 m.
  EXPECT_NEAR(h.distance_m, 2.0, 1e-6);
  EXPECT_EQ(h.instance_id, 7);
  EXPECT_EQ(h.static_index, 0);
  EXPECT_EQ(h.actor, -1);
  EXPECT_EQ(h.part, -1);
  EXPECT_EQ(h.material, 0);
  EXPECT_EQ(h.semantic_class, SemanticClass::kRock);
  // The outside of the front face looks towards the camera (-x).
  EXPECT_NEAR(h.normal_W.x(), -1.0, 1e-6);
  EXPECT_NEAR(h.normal_W.norm(), 1.0, 1e-6);
  // A flat mesh: the shading normal is the geometric one, bit for bit.
  EXPECT_EQ(h.shading_normal_W, h.normal_W);

  // An oblique ray: distance 2 / cos(angle).
  const Vec3 dir = Vec3(1, 0.5, -0.3).normalized();
  const RayHit oblique = scene.Intersect(MakeRay(Vec3::Zero(), dir));
  ASSERT_TRUE(oblique.Hit());
  EXPECT_NEAR(oblique.distance_m, 2.0 / dir.x(), 2e-6);

  // Away from the wall: nothing.
  const RayHit miss = scene.Intersect(MakeRay(Vec3::Zero(), -Vec3::UnitX()));
  EXPECT_FALSE(miss.Hit());
  EXPECT_EQ(miss.instance_id, kNoInstance);
  EXPECT_EQ(miss.semantic_class, SemanticClass::kNone);
  EXPECT_EQ(miss.material, -1);

  // t_far short of the wall: nothing.
  Ray short_ray = MakeRay(Vec3::Zero(), Vec3::UnitX());
  short_ray.t_far = 1.9f;
  EXPECT_FALSE(scene.Intersect(short_ray).Hit());
}

// Issue 20: a ray Embree cannot trace (an origin of 1e19 m, a NaN direction) is an internal
// error (std::logic_error) on every path into Embree, never its assertion's abort; the scene
// still traces good rays afterwards.
TEST(RaySceneTest, RaysEmbreeCannotTraceAreAnErrorNotAnAbort) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "wall", MakeBox(Vec3(0.1, 8, 8)), MakeTransform(Vec3(2.05, 0, 0), Vec3::Zero()), 0,
            7);
  RayScene scene(w);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Ray far = MakeRay(Vec3::Zero(), Vec3::UnitX());
  far.origin_W.y() = 1e19f;
  Ray not_a_number = MakeRay(Vec3::Zero(), Vec3::UnitX());
  not_a_number.direction_W.z() = nan;
  Ray bad_range = MakeRay(Vec3::Zero(), Vec3::UnitX());
  bad_range.t_far = nan;
  for (const Ray& bad : {far, not_a_number, bad_range}) {
    EXPECT_THROW(scene.Intersect(bad), std::logic_error);
    EXPECT_THROW(scene.Occluded(bad), std::logic_error);
    std::vector<Ray> batch(40, MakeRay(Vec3::Zero(), Vec3::UnitX()));
    batch[37] = bad;
    std::vector<RayHit> hits(batch.size());
    EXPECT_THROW(scene.IntersectBatch(batch.data(), batch.size(), hits.data(), 2),
                 std::logic_error);
    bool occluded[16];
    EXPECT_THROW(scene.Occluded16(batch.data() + 32, 8, occluded), std::logic_error);
  }
  try {
    scene.Intersect(far);
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("a ray that Embree cannot trace (origin 0 1e+19 0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NEAR(scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX())).distance_m, 2.0, 1e-6);
}

TEST(RaySceneTest, ActorPartFollowsSetPoseAndRotatesNormals) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "back_wall", MakeBox(Vec3(0.1, 20, 20)),
            MakeTransform(Vec3(10.05, 0, 0), Vec3::Zero()), 0, 1);
  Actor person;
  person.name = "p";
  person.instance_id = 1003;
  ActorPart torso;
  torso.name = "torso";
  torso.mesh = MakeBox(Vec3(0.4, 0.4, 0.4));
  torso.material = 1;
  person.parts.push_back(torso);
  w.actors.push_back(person);
  RayScene scene(w);

  // Box centre at x = 3: the ray along +x meets its face at x = 2.8.
  scene.SetPose(OnePartPose(MakeTransform(Vec3(3, 0, 0), Vec3::Zero())));
  RayHit h = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX()));
  ASSERT_TRUE(h.Hit());
  EXPECT_NEAR(h.distance_m, 2.8, 1e-6);
  EXPECT_EQ(h.instance_id, 1003);
  EXPECT_EQ(h.actor, 0);
  EXPECT_EQ(h.part, 0);
  EXPECT_EQ(h.static_index, -1);
  EXPECT_EQ(h.semantic_class, SemanticClass::kPerson);
  EXPECT_NEAR(h.normal_W.x(), -1.0, 1e-6);

  // Moved to x = 5 and turned 45 deg about z: the ray along +x meets the vertical edge at
  // x = 5 - 0.2 sqrt(2), and a ray slightly to the left (+y) hits a face whose outward normal is
  // (-1, 1, 0) / sqrt(2) in the world.
  scene.SetPose(OnePartPose(MakeTransform(Vec3(5, 0, 0), Vec3(0, 0, 45))));
  h = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX()));
  ASSERT_TRUE(h.Hit());
  EXPECT_NEAR(h.distance_m, 5 - 0.2 * std::sqrt(2.0), 2e-6);
  h = scene.Intersect(MakeRay(Vec3(0, 0.1, 0), Vec3::UnitX()));
  ASSERT_TRUE(h.Hit());
  // The face through the edge (5 - 0.2 sqrt 2, 0) with normal (-1, 1)/sqrt 2: at y = 0.1 it is at
  // x = 5 - 0.2 sqrt 2 + 0.1.
  EXPECT_NEAR(h.distance_m, 5 - 0.2 * std::sqrt(2.0) + 0.1, 2e-6);
  EXPECT_NEAR(h.normal_W.x(), -std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(h.normal_W.y(), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(h.normal_W.z(), 0.0, 1e-6);

  // Moved out of the way: the static back wall is seen.
  scene.SetPose(OnePartPose(MakeTransform(Vec3(5, 10, 0), Vec3::Zero())));
  h = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX()));
  ASSERT_TRUE(h.Hit());
  EXPECT_NEAR(h.distance_m, 10.0, 2e-6);
  EXPECT_EQ(h.instance_id, 1);
}

// The shading normal of a smooth cylinder (scenes/world/shapes.h: corner normals radial, caps
// flat). Linear interpolation of radial corner normals across a side triangle is exactly radial to
// the hit point (the hit is the same blend of the corner points), so it must be the unit vector
// from the axis to the hit, on the geometric normal's (outer) side whether the ray comes from
// outside or from inside the tube, within half a facet angle of the geometric normal; cap hits keep
// the geometric normal bit for bit; single rays and packets agree.
TEST(RaySceneTest, SmoothCylinderShadingNormalsAreRadialUnitAndOnTheOuterSide) {
  World w = MakeEmptyWorld();
  const Vec3 a(3, -2, 0.2), b(3, 2, -0.1);
  const double radius = 0.5;
  const int segments = 16;
  AddStatic(&w, "duct", MakeCylinderBetween(a, b, radius, segments), Transform::Identity(), 0, 1);
  RayScene scene(w);
  const Vec3 axis = (b - a).normalized();
  auto radial = [&](const Vec3& p) {
    const Vec3 q = p - a;
    return Vec3(q - q.dot(axis) * axis).normalized();
  };
  core::Rng rng(7);
  std::vector<Ray> rays;
  for (int i = 0; i < 400; ++i) {
    // Half from the origin (outside), half from points on the axis (inside the tube).
    const bool inside = i % 2 == 1;
    const Vec3 origin = inside ? Vec3(a + rng.Uniform(0.3, 0.7) * (b - a)) : Vec3::Zero();
    const double angle = rng.Uniform(0, 2 * core::kPi);  // inside: across the tube, not to a cap
    const Vec3 dir = inside ? Vec3(std::cos(angle), rng.Uniform(-0.5, 0.5), std::sin(angle))
                            : Vec3(3, rng.Uniform(-1.5, 1.5), rng.Uniform(-0.35, 0.35));
    rays.push_back(MakeRay(origin, dir));
  }
  std::vector<RayHit> packets(rays.size());
  scene.IntersectBatch(rays.data(), rays.size(), packets.data(), 1);
  const double half_facet = core::kPi / segments;
  int outside_hits = 0, inside_hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit h = scene.Intersect(rays[i]);
    ASSERT_TRUE(h.Hit());
    EXPECT_TRUE(SameHit(h, packets[i]));
    const Vec3 d = rays[i].direction_W.cast<double>();
    const Vec3 p = rays[i].origin_W.cast<double>() + h.distance_m * d;
    const Vec3 n = h.normal_W.cast<double>(), ns = h.shading_normal_W.cast<double>();
    EXPECT_NEAR(ns.norm(), 1.0, 1e-6);
    EXPECT_GT(ns.dot(n), std::cos(half_facet) - 1e-6);
    EXPECT_LT((ns - radial(p)).norm(), 2e-5) << "ray " << i;
    (n.dot(d) < 0 ? outside_hits : inside_hits)++;
    // The same hit without the BVH, up to rounding; and the next ray's triangle is another one.
    RayHit same;
    ASSERT_TRUE(scene.IntersectSameTriangle(h, rays[i], &same));
    ExpectNearHit(h, same);
    const RayHit next = scene.Intersect(rays[(i + 2) % rays.size()]);
    if (next.primitive != h.primitive) {
      EXPECT_FALSE(scene.IntersectSameTriangle(h, rays[(i + 2) % rays.size()], &same));
    }
  }
  EXPECT_EQ(outside_hits, 200);
  EXPECT_EQ(inside_hits, 200);
  // Along the axis from outside: the flat cap.
  const RayHit cap = scene.Intersect(MakeRay(a - 2 * axis, axis));
  ASSERT_TRUE(cap.Hit());
  EXPECT_NEAR(cap.distance_m, 2.0, 1e-5);
  EXPECT_EQ(cap.shading_normal_W, cap.normal_W);
}

// An actor part's shading normals turn with its pose: a unit sphere (corner normals along the
// vertices' directions, so the interpolated normal points from the centre to the hit) moved to
// x = 4 and turned still gives (hit - centre), in the world.
TEST(RaySceneTest, ActorPartShadingNormalsFollowItsPose) {
  World w = MakeEmptyWorld();
  Actor ball;
  ball.name = "ball";
  ActorPart part;
  part.mesh = MakeSphere(1.0, 24, 12);
  part.material = 1;
  ball.parts.push_back(part);
  w.actors.push_back(ball);
  RayScene scene(w);
  const Vec3 centre(4, 0.2, -0.1);
  scene.SetPose(OnePartPose(MakeTransform(centre, Vec3(30, -20, 75))));
  for (double y : {-0.6, -0.2, 0.0, 0.35, 0.7}) {
    const Ray ray = MakeRay(Vec3::Zero(), Vec3(4, y, 0.3 * y));
    const RayHit h = scene.Intersect(ray);
    ASSERT_TRUE(h.Hit());
    const Vec3 p = ray.origin_W.cast<double>() + h.distance_m * ray.direction_W.cast<double>();
    EXPECT_LT((h.shading_normal_W.cast<double>() - (p - centre).normalized()).norm(), 2e-5);
    EXPECT_NEAR(h.shading_normal_W.norm(), 1.0, 1e-6);
    RayHit same;
    ASSERT_TRUE(scene.IntersectSameTriangle(h, ray, &same));
    ExpectNearHit(h, same);
  }
}

// TriangleMesh normals: smooth shapes carry one per triangle corner, flat ones none; appending a
// flat mesh to a smooth one (or the reverse) gives flat (zero) corners to the flat triangles;
// Transform turns normals with the rotation, ScaleMesh with the inverse scale; a mesh whose
// normals do not match its triangles is refused.
TEST(TriangleMeshTest, NormalsFollowAppendTransformAndScale) {
  EXPECT_TRUE(MakeBox(Vec3(1, 1, 1)).normals.empty());
  EXPECT_TRUE(
      MakeSweptBeam({Vec3(0, 0, 0), Vec3(0, 1, 0)}, Vec3::UnitX(), 0.1, 0.2).normals.empty());
  const TriangleMesh tube = MakeTube({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)}, 0.1, 12);
  ASSERT_EQ(tube.normals.size(), tube.triangles.size());
  TriangleMesh mixed = MakeBox(Vec3(1, 1, 1));
  const std::size_t box_triangles = mixed.triangles.size();
  TriangleMesh cylinder = MakeCylinder(0.5, 1.0, 8);
  mixed.Append(cylinder, MakeTransform(Vec3(0, 0, 3), Vec3(90, 0, 0)));
  mixed.Append(MakeBox(Vec3(1, 1, 1)));
  ASSERT_EQ(mixed.normals.size(), mixed.triangles.size());
  for (std::size_t t = 0; t < mixed.triangles.size(); ++t) {
    const bool from_cylinder = t >= box_triangles && t < box_triangles + cylinder.triangles.size();
    for (int k = 0; k < 3; ++k) {
      const Vec3f& n = mixed.normals[t][k];
      if (!from_cylinder) {
        EXPECT_EQ(n, Vec3f::Zero());
        continue;
      }
      const Vec3f& n0 = cylinder.normals[t - box_triangles][k];
      if (n0 == Vec3f::Zero()) {  // a cap stays flat
        EXPECT_EQ(n, Vec3f::Zero());
        continue;
      }
      // Rotated 90 deg about x: (x, y, z) -> (x, -z, y); a side normal has no axial part.
      EXPECT_LT((n - Vec3f(n0.x(), -n0.z(), n0.y())).norm(), 1e-6);
      EXPECT_NEAR(n.norm(), 1.0, 1e-6);
    }
  }
  // An ellipsoid's normal at (a, 0, 0)-ward vertices is along x, and in general along
  // (x / a^2, y / b^2, z / c^2): the gradient of its implicit function.
  const Vec3 semi(2.0, 1.0, 0.5);
  const TriangleMesh ellipsoid = MakeEllipsoid(semi, 20, 10);
  for (std::size_t t = 0; t < ellipsoid.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = ellipsoid.vertices[ellipsoid.triangles[t][k]].cast<double>();
      const Vec3 grad = v.cwiseQuotient(semi.cwiseProduct(semi)).normalized();
      EXPECT_LT((ellipsoid.normals[t][k].cast<double>() - grad).norm(), 1e-5);
    }
  }
  World w = MakeEmptyWorld();
  TriangleMesh bad = MakeCylinder(0.5, 1.0, 8);
  bad.normals.pop_back();
  AddStatic(&w, "bad", bad, Transform::Identity(), 0, 1);
  EXPECT_THROW(RayScene{w}, core::Error);
}

// Motion blur: a box moving from x = 2 to x = 4 (and turning 90 deg) during the exposure is hit
// at its first position at ray.time 0, its second at 1, and half way at 0.5.
TEST(RaySceneTest, MotionBlurInterpolatesBetweenTwoPoses) {
  World w = MakeEmptyWorld();
  Actor a;
  a.name = "mover";
  a.instance_id = 1000;
  ActorPart part;
  part.name = "block";
  part.mesh = MakeBox(Vec3(0.2, 1.0, 1.0));  // thin in x: its -x face is 0.1 before the centre
  part.material = 1;
  a.parts.push_back(part);
  w.actors.push_back(a);
  RayScene scene(w);

  const WorldPose t0 = OnePartPose(MakeTransform(Vec3(2, 0, 0), Vec3::Zero()));
  const WorldPose t1 = OnePartPose(MakeTransform(Vec3(4, 0, 0), Vec3(0, 0, 90)));
  scene.SetPose(t0, &t1);
  EXPECT_TRUE(scene.motion_blur());

  const RayHit h0 = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX(), 0.0f));
  const RayHit h1 = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX(), 1.0f));
  const RayHit hm = scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX(), 0.5f));
  ASSERT_TRUE(h0.Hit() && h1.Hit() && hm.Hit());
  // Float transforms and quaternion interpolation: errors of a few ulp of 4 m.
  EXPECT_NEAR(h0.distance_m, 1.9, 1e-5);
  // At t = 1 the block is turned 90 deg: its 1.0 m side faces the ray, front at x = 4 - 0.5.
  EXPECT_NEAR(h1.distance_m, 3.5, 1e-5);
  // At t = 0.5: centre at x = 3 (translation lerps), turned 45 deg (rotation slerps). Through the
  // centre, the ray leaves a rectangle of half-extents (0.1, 0.5) turned 45 deg after
  // min(0.1, 0.5) / cos 45 = 0.1 sqrt 2, through the thin (-x) face.
  EXPECT_NEAR(hm.distance_m, 3 - 0.1 * std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(h0.normal_W.x(), -1, 1e-5);
  EXPECT_NEAR(h1.normal_W.x(), -1, 1e-5);
  // Normals follow the rotation at the ray's time: at 0.5 the face hit is turned 45 deg.
  EXPECT_NEAR(std::abs(hm.normal_W.y()), std::sqrt(0.5), 1e-5);
  EXPECT_EQ(h1.instance_id, 1000);

  // Back to a single time step: the time no longer matters.
  scene.SetPose(t1);
  EXPECT_FALSE(scene.motion_blur());
  EXPECT_NEAR(scene.Intersect(MakeRay(Vec3::Zero(), Vec3::UnitX(), 0.0f)).distance_m, 3.5, 1e-5);
}

TEST(RaySceneTest, BatchMatchesSingleRaysAndIsThreadCountIndependent) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "sphere", MakeSphere(1.0, 48, 24), MakeTransform(Vec3(5, 0, 0), Vec3::Zero()), 0,
            1);
  AddStatic(&w, "box", MakeBox(Vec3(1, 1, 1)), MakeTransform(Vec3(4, 1.5, 0.3), Vec3(10, 20, 30)),
            0, 2);
  AddStatic(&w, "floor", MakePlane(40, 40), MakeTransform(Vec3(0, 0, -1), Vec3::Zero()), 0, 3);
  RayScene scene(w);

  core::Rng rng(42);
  std::vector<Ray> rays;
  for (int i = 0; i < 5003; ++i) {  // not a multiple of 16: the last packet is partial
    const Vec3 target(rng.Uniform(3, 7), rng.Uniform(-3, 3), rng.Uniform(-2, 2));
    rays.push_back(MakeRay(Vec3::Zero(), target));
  }
  std::vector<RayHit> one(rays.size()), two(rays.size());
  scene.IntersectBatch(rays.data(), rays.size(), one.data(), 1);
  scene.IntersectBatch(rays.data(), rays.size(), two.data(), 2);
  int hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_TRUE(SameHit(one[i], two[i])) << "ray " << i;
    const RayHit single = scene.Intersect(rays[i]);
    ASSERT_EQ(single.Hit(), one[i].Hit()) << "ray " << i;
    if (!single.Hit()) continue;
    ++hits;
    // Packet and single-ray kernels use the same intersection test but may round differently.
    EXPECT_NEAR(single.distance_m, one[i].distance_m, 1e-5) << "ray " << i;
    EXPECT_EQ(single.instance_id, one[i].instance_id) << "ray " << i;
  }
  // The exposed Embree scene answers a bare rtcIntersect1 exactly as Intersect does, and
  // DecodeHit turns the raw result into the same RayHit.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (std::size_t i = 0; i < rays.size(); i += 7) {
    RTCRayHit raw;
    ToEmbreeRay(rays[i], &raw);
    rtcIntersect1(scene.embree_scene(), &context, &raw);
    RayHit decoded;
    scene.DecodeHit(raw, &decoded);
    const RayHit single = scene.Intersect(rays[i]);
    ASSERT_TRUE(SameHit(decoded, single)) << "ray " << i;
  }
  // The floor catches the downward rays, the sphere and box some of the others (this seed: 3093).
  EXPECT_GT(hits, 2500);
}

// One actor ("mover", instance 1000) of one box part ("block", material 1) of size `size`.
void AddMovingBlock(World* w, const Vec3& size) {
  Actor a;
  a.name = "mover";
  a.instance_id = 1000;
  ActorPart part;
  part.name = "block";
  part.mesh = MakeBox(size);
  part.material = 1;
  a.parts.push_back(part);
  w->actors.push_back(a);
}

// A small turn within the blurred pose (below 0.05 rad: Embree blends the two matrices) stays
// within the stated theta^2 / 8 of the lever arm of the rigid (slerp) pose at every ray time.
TEST(RaySceneTest, MotionBlurOfASmallTurnStaysRigidWithinItsBound) {
  World w = MakeEmptyWorld();
  AddMovingBlock(&w, Vec3(0.2, 2.0, 1.0));
  RayScene scene(w);
  const double turn = 0.04;  // rad
  const WorldPose t0 = OnePartPose(MakeTransform(Vec3(2, 0, 0), Vec3::Zero()));
  const WorldPose t1 =
      OnePartPose(MakeTransform(Vec3(2.1, 0, 0), Vec3(0, 0, turn * 180 / core::kPi)));
  scene.SetPose(t0, &t1);
  for (const double y : {-0.8, 0.0, 0.3, 0.8}) {
    for (const float t : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
      const RayHit h = scene.Intersect(MakeRay(Vec3(0, y, 0), Vec3::UnitX(), t));
      ASSERT_TRUE(h.Hit());
      // The rigid pose at t: centre (2 + 0.1 t, 0), turned t * turn; the ray along +x at height y
      // meets its -x face, the plane (p - c) . n = -0.1 with n = (cos, sin).
      const double a_t = t * turn, cx = 2 + 0.1 * t;
      const double x = cx + (-0.1 - y * std::sin(a_t)) / std::cos(a_t);
      EXPECT_NEAR(h.distance_m, x, turn * turn / 8 * std::abs(y) + 2e-5) << y << " " << t;
    }
  }
}

// Occlusion queries agree with the nearest-hit queries: occluded exactly when Intersect16 hits
// within t_far (random t_far, so that many rays end short of their hit), for single rays and
// packets, static geometry and a motion-blurred actor at random ray times.
TEST(RaySceneTest, OccludedAgreesWithIntersect) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "sphere", MakeSphere(1.0, 48, 24), MakeTransform(Vec3(5, 0, 0), Vec3::Zero()), 0,
            1);
  AddStatic(&w, "floor", MakePlane(40, 40), MakeTransform(Vec3(0, 0, -1), Vec3::Zero()), 0, 3);
  AddMovingBlock(&w, Vec3(0.2, 2.0, 1.0));
  RayScene scene(w);
  const WorldPose t0 = OnePartPose(MakeTransform(Vec3(2, 1, 0), Vec3::Zero()));
  const WorldPose t1 = OnePartPose(MakeTransform(Vec3(3.5, -1, 0), Vec3(0, 0, 40)));
  scene.SetPose(t0, &t1);

  core::Rng rng(7);
  std::vector<Ray> rays;
  for (int i = 0; i < 4003; ++i) {  // the last packet is partial
    const Vec3 target(rng.Uniform(3, 7), rng.Uniform(-3, 3), rng.Uniform(-2, 2));
    Ray r = MakeRay(Vec3::Zero(), target, static_cast<float>(rng.Uniform(0, 1)));
    r.t_far = static_cast<float>(rng.Uniform(1, 8));
    rays.push_back(r);
  }
  int occluded_count = 0, short_count = 0, compared = 0;
  for (std::size_t i = 0; i < rays.size(); i += 16) {
    const int count = static_cast<int>(std::min<std::size_t>(16, rays.size() - i));
    RayHit hits[16];
    bool occluded[16];
    scene.Intersect16(&rays[i], count, hits);
    scene.Occluded16(&rays[i], count, occluded);
    for (int k = 0; k < count; ++k) {
      const std::size_t j = i + k;
      // Hits within float rounding of t_far may go either way.
      Ray unbounded = rays[j];
      unbounded.t_far = std::numeric_limits<float>::infinity();
      const RayHit nearest = scene.Intersect(unbounded);
      if (nearest.Hit() && std::abs(nearest.distance_m - rays[j].t_far) < 1e-4f) continue;
      ++compared;
      ASSERT_EQ(occluded[k], hits[k].Hit()) << "ray " << j;
      ASSERT_EQ(scene.Occluded(rays[j]), hits[k].Hit()) << "ray " << j;
      occluded_count += occluded[k];
      short_count += nearest.Hit() && !occluded[k];
    }
  }
  EXPECT_GT(compared, 3990);
  // Both outcomes occur often, including rays whose hit lies beyond t_far.
  EXPECT_GT(occluded_count, 1000);
  EXPECT_GT(short_count, 500);

  // The actor's time matters: a ray along +x with t_far = 3 m meets the block's face at
  // x = 1.9 at time 0; at time 1 the block has moved out of the ray's path (centre y = -1,
  // turned 40 deg: it covers y in about [-1.83, -0.17] at x = 3.5) and nothing lies within 3 m.
  Ray along = MakeRay(Vec3(0, 0.5, 0), Vec3::UnitX(), 0.0f);
  along.t_far = 3.0f;
  Ray later = along;
  later.time = 1.0f;
  EXPECT_TRUE(scene.Occluded(along));
  EXPECT_FALSE(scene.Occluded(later));
  const Ray pair[2] = {along, later};
  bool occluded[2];
  scene.Occluded16(pair, 2, occluded, RayQueryOptions{false});
  EXPECT_TRUE(occluded[0]);
  EXPECT_FALSE(occluded[1]);
  RayHit hits[2];
  scene.Intersect16(pair, 2, hits);
  EXPECT_NEAR(hits[0].distance_m, 1.9, 1e-5);
  EXPECT_FALSE(hits[1].Hit());
}

// A packet of shadow rays from a wall turned 70 deg towards a projector beside the camera (from
// StructuredLightCameraTest.GrazingAndOutOfRangeAreInvalid), on which Embree 3.13.5's coherent
// rtcOccluded16 never returns: Occluded16 must answer it, like the single-ray query.
// Camera tiles (4 x 4 neighbouring pixel rays from one origin, one time) through a motion-
// blurred scene: every packet hit equals rtcIntersect1's (Intersect16 takes the incoherent
// kernel under motion blur, see ray_scene.cc).
TEST(RaySceneTest, CoherentCameraPacketsUnderMotionBlurEqualSingleRays) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "wall", MakeBox(Vec3(0.1, 20, 20)), MakeTransform(Vec3(6, 0, 0), Vec3::Zero()), 0,
            1);
  AddStatic(&w, "floor", MakePlane(40, 40), MakeTransform(Vec3(0, 0, -1), Vec3::Zero()), 0, 3);
  AddMovingBlock(&w, Vec3(0.4, 0.6, 1.5));
  RayScene scene(w);
  const WorldPose t0 = OnePartPose(MakeTransform(Vec3(3, -0.3, 0), Vec3::Zero()));
  const WorldPose t1 = OnePartPose(MakeTransform(Vec3(3, 0.3, 0), Vec3(0, 0, 10)));
  scene.SetPose(t0, &t1);
  int compared = 0, hits_seen = 0;
  for (float time : {0.0f, 0.5f, 1.0f}) {
    for (int ty = 0; ty < 24; ++ty) {
      for (int tx = 0; tx < 32; ++tx) {
        Ray rays[16];
        for (int k = 0; k < 16; ++k) {
          const double u = (4 * tx + k % 4 - 64) / 100.0, v = (4 * ty + k / 4 - 48) / 100.0;
          rays[k] = MakeRay(Vec3(0, 0, 0.2), Vec3(1, -u, -v), time);
          rays[k].t_far = 20;
        }
        RayHit packet[16];
        scene.Intersect16(rays, 16, packet);
        for (int k = 0; k < 16; ++k) {
          const RayHit single = scene.Intersect(rays[k]);
          ASSERT_TRUE(SameHit(packet[k], single))
              << "tile " << tx << "," << ty << " ray " << k << " time " << time;
          hits_seen += single.Hit();
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 24 * 32 * 16);
  EXPECT_GT(hits_seen, compared / 2);
}

TEST(RaySceneTest, OccludedPacketThatHangsCoherentEmbree) {
  World w = MakeEmptyWorld();
  AddStatic(&w, "wall", MakeBox(Vec3(0.1, 200, 60)),
            MakeTransform(Vec3(2.05, 0, 0), Vec3(0, 0, 70)), 0, 1);
  RayScene scene(w);
  // origin, direction, t_near, t_far (hexadecimal floats, exactly as traced)
  const float packet[16][8] = {{0x1.9a35dep-1, 0x1.9ad6dcp-2, 0x1.02de4p-3, -0x1.b421cap-1,
                                -0x1.033a12p-1, -0x1.1339ecp-3, 0x0p+0, 0x1.e191b8p-1},
                               {0x1.9b07a6p-1, 0x1.9a3e28p-2, 0x1.0362a2p-3, -0x1.b47dc2p-1,
                                -0x1.029b3cp-1, -0x1.1373f6p-3, 0x0p+0, 0x1.e22254p-1},
                               {0x1.9bda46p-1, 0x1.99a4d4p-2, 0x1.03e78cp-3, -0x1.b4d9a8p-1,
                                -0x1.01fcp-1, -0x1.13adf2p-3, 0x0p+0, 0x1.e2b3c2p-1},
                               {0x1.9cadcp-1, 0x1.990ae6p-2, 0x1.046cfep-3, -0x1.b5357cp-1,
                                -0x1.015c62p-1, -0x1.13e7e4p-3, 0x0p+0, 0x1.e34606p-1},
                               {0x1.9d820ep-1, 0x1.987056p-2, 0x1.04f2f8p-3, -0x1.b5913cp-1,
                                -0x1.00bc6p-1, -0x1.1421cap-3, 0x0p+0, 0x1.e3d91cp-1},
                               {0x1.9e573cp-1, 0x1.97d528p-2, 0x1.05797ap-3, -0x1.b5ececp-1,
                                -0x1.001bf6p-1, -0x1.145ba2p-3, 0x0p+0, 0x1.e46d0cp-1},
                               {0x1.9f2d44p-1, 0x1.97395ap-2, 0x1.06008ep-3, -0x1.b64886p-1,
                                -0x1.fef652p-2, -0x1.149572p-3, 0x0p+0, 0x1.e501d4p-1},
                               {0x1.a0042ap-1, 0x1.969ceap-2, 0x1.068828p-3, -0x1.b6a40ep-1,
                                -0x1.fdb3eep-2, -0x1.14cf32p-3, 0x0p+0, 0x1.e59776p-1},
                               {0x1.a0dbfp-1, 0x1.95ffdap-2, 0x1.071052p-3, -0x1.b6ff82p-1,
                                -0x1.fc70bep-2, -0x1.1508e8p-3, 0x0p+0, 0x1.e62df4p-1},
                               {0x1.a1b494p-1, 0x1.956224p-2, 0x1.079908p-3, -0x1.b75ae2p-1,
                                -0x1.fb2cc6p-2, -0x1.15429p-3, 0x0p+0, 0x1.e6c54ep-1},
                               {0x1.a28e1cp-1, 0x1.94c3cep-2, 0x1.08224cp-3, -0x1.b7b62ep-1,
                                -0x1.f9e804p-2, -0x1.157c2ap-3, 0x0p+0, 0x1.e75d88p-1},
                               {0x1.a36886p-1, 0x1.9424cep-2, 0x1.08ac1ep-3, -0x1.b81166p-1,
                                -0x1.f8a276p-2, -0x1.15b5bap-3, 0x0p+0, 0x1.e7f6ap-1},
                               {0x1.a443d4p-1, 0x1.93852ap-2, 0x1.093682p-3, -0x1.b86c88p-1,
                                -0x1.f75c1ep-2, -0x1.15ef3ap-3, 0x0p+0, 0x1.e8909ap-1},
                               {0x1.a52008p-1, 0x1.92e4dep-2, 0x1.09c178p-3, -0x1.b8c794p-1,
                                -0x1.f614fcp-2, -0x1.1628bp-3, 0x0p+0, 0x1.e92b78p-1},
                               {0x1.a5fd26p-1, 0x1.9243ecp-2, 0x1.0a4dp-3, -0x1.b9228ap-1,
                                -0x1.f4cd0ep-2, -0x1.166214p-3, 0x0p+0, 0x1.e9c73cp-1},
                               {0x1.a6db28p-1, 0x1.91a24ep-2, 0x1.0ad918p-3, -0x1.b97d6ap-1,
                                -0x1.f38456p-2, -0x1.169b6ap-3, 0x0p+0, 0x1.ea63e4p-1}};
  Ray rays[16];
  for (int i = 0; i < 16; ++i) {
    const float* d = packet[i];
    rays[i].origin_W = Vec3f(d[0], d[1], d[2]);
    rays[i].direction_W = Vec3f(d[3], d[4], d[5]);
    rays[i].t_near = d[6];
    rays[i].t_far = d[7];
  }
  bool occluded[16];
  scene.Occluded16(rays, 16, occluded);  // the coherent hint (default) included
  RayHit hits[16];
  scene.Intersect16(rays, 16, hits);
  for (int i = 0; i < 16; ++i) {
    // The rays leave the wall's lit side towards the projector: nothing blocks them.
    EXPECT_FALSE(occluded[i]) << i;
    EXPECT_FALSE(scene.Occluded(rays[i])) << i;
    EXPECT_FALSE(hits[i].Hit()) << i;
  }
}

TEST(RaySceneTest, ErrorsBecomeCoreErrors) {
  World w = MakeEmptyWorld();
  Actor a;
  a.name = "a";
  ActorPart part;
  part.mesh = MakeBox(Vec3(1, 1, 1));
  a.parts = {part, part};
  w.actors.push_back(a);
  RayScene scene(w);
  // One transform for an actor of two parts.
  EXPECT_THROW(scene.SetPose(OnePartPose(Transform::Identity())), core::Error);

  // A triangle referring to a vertex that does not exist.
  World bad = MakeEmptyWorld();
  TriangleMesh mesh = MakeBox(Vec3(1, 1, 1));
  mesh.triangles.push_back({0, 1, 999});
  AddStatic(&bad, "bad", mesh, Transform::Identity(), 0, 1);
  EXPECT_THROW(RayScene{bad}, core::Error);

  // A material id the world does not have.
  World no_material = MakeEmptyWorld();
  AddStatic(&no_material, "x", MakeBox(Vec3(1, 1, 1)), Transform::Identity(), 5, 1);
  EXPECT_THROW(RayScene{no_material}, core::Error);

  // Embree's own error callback: an invalid geometry type is reported and rethrown.
  rtcNewGeometry(SharedEmbreeDevice(), static_cast<RTCGeometryType>(12345));
  try {
    CheckEmbree("rtcNewGeometry(invalid)");
    FAIL() << "expected core::Error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Embree error"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(CheckEmbree("nothing pending"));
}

// ---------------------------------------------------------------------------------------------
// Cross-check against MuJoCo's mj_ray on the same primitives.
//
// MuJoCo intersects the exact analytic shapes in double precision; Embree intersects float32
// triangles. Float32 storage puts every surface within delta = 2e-6 m of its exact place along
// the ray's view (vertex coordinates within 1 m of the origin: ulp 1.2e-7 m; ray origins 4 m out:
// ulp 4.8e-7 m; direction rounding 6e-8 rad over 4 m: 2.4e-7 m), and a surface offset delta moves
// the hit along the ray by delta / |cos(incidence)|. Tolerance(): 1e-5 m for ordinary incidence
// (the agreement boxes and planes should reach), growing as 2e-6 m / |cos| for grazing rays.
// For boxes and planes the triangles are the exact surface, so this is the whole comparison.
// Spheres and capsules are tessellated with their vertices on the true surface: the mesh is a
// convex polytope P inside the true shape S(r). P contains the shape S(r_in) of the same axis and
// a smaller radius r_in = min over facets of (facet offset - support of the axis segment along
// the facet normal), computed below from the mesh itself. A ray from outside that hits S(r_in)
// therefore enters P no earlier than S(r) (mj_ray) and no later than S(r_in) (mju_rayGeom with
// radius r_in): t_mj - tol <= t_embree <= t_in + tol.

double Tolerance(double cos_incidence) {
  return std::max(1e-5, 2e-6 / std::max(cos_incidence, 1e-9));
}

struct CrossCheckShape {
  std::string name;
  sim::MjcfGeom geom;  // MuJoCo's analytic shape
  TriangleMesh mesh;   // the same shape as triangles, in the geom frame
  Vec3 axis_a = Vec3::Zero(), axis_b = Vec3::Zero();  // core segment (geom frame), round shapes
  bool round = false;
  bool one_sided_plane = false;
};

// Smallest radius r_in such that the rounded shape of radius r_in about the segment [a, b] lies
// inside every facet's half-space (see the comment above).
double InscribedRadius(const TriangleMesh& mesh, const Vec3& a, const Vec3& b) {
  double r_in = 1e300;
  for (const auto& t : mesh.triangles) {
    const Vec3 v0 = mesh.vertices[t[0]].cast<double>(), v1 = mesh.vertices[t[1]].cast<double>(),
               v2 = mesh.vertices[t[2]].cast<double>();
    const Vec3 n = (v1 - v0).cross(v2 - v0).normalized();
    r_in = std::min(r_in, n.dot(v0) - std::max(n.dot(a), n.dot(b)));
  }
  return r_in;
}

void CrossCheck(const CrossCheckShape& shape, const Transform& X_WG, int rays_wanted) {
  SCOPED_TRACE(shape.name);
  sim::MjcfWriter writer("cross_check_" + shape.name);
  sim::MjcfGeom geom = shape.geom;
  geom.X_BG = X_WG;
  writer.AddWorldGeom(geom);
  sim::ModelPtr model = sim::LoadModelFromXml(writer.Xml());
  sim::DataPtr data = sim::MakeData(model.get());
  mj_forward(model.get(), data.get());

  World w = MakeEmptyWorld();
  AddStatic(&w, shape.name, shape.mesh, X_WG, 0, 1);
  RayScene scene(w);

  double r_in = 0;
  if (shape.round) {
    r_in = InscribedRadius(shape.mesh, shape.axis_a, shape.axis_b);
    ASSERT_GT(r_in, 0.99 * shape.geom.size[0]);  // the tessellation is fine enough to matter
    ASSERT_LE(r_in, shape.geom.size[0]);
  }
  mjtNum inner_size[3] = {r_in, shape.geom.size[1], shape.geom.size[2]};

  core::Rng rng(core::HashKey({7, static_cast<uint64_t>(shape.geom.type.size())}));
  const Vec3 centre = X_WG.translation();
  int compared = 0, misses = 0;
  double max_band = 0, max_error = 0;
  for (int i = 0; i < rays_wanted; ++i) {
    // Origin on a sphere of radius 4 around the shape (upper half for one-sided planes), aimed at
    // a random point of a 0.8 m cube around its centre: hits and near-misses both occur.
    Vec3 u(rng.Normal(), rng.Normal(), rng.Normal());
    u.normalize();
    if (shape.one_sided_plane) u = X_WG.linear() * Vec3(u.x(), u.y(), 0.3 + std::abs(u.z()));
    const Vec3 origin = centre + 4.0 * u.normalized();
    const Vec3 target =
        centre + Vec3(rng.Uniform(-0.8, 0.8), rng.Uniform(-0.8, 0.8), rng.Uniform(-0.8, 0.8));
    const Vec3 dir = (target - origin).normalized();

    int geom_id = -1;
    const mjtNum t_mj =
        mj_ray(model.get(), data.get(), origin.data(), dir.data(), nullptr, 1, -1, &geom_id);
    const RayHit h = scene.Intersect(MakeRay(origin, dir));
    if (!shape.round) {
      if (t_mj < 0) {
        // A miss by MuJoCo must be a miss by Embree unless the ray grazes an edge.
        if (h.Hit()) ADD_FAILURE() << "Embree hit at " << h.distance_m << " where mj_ray missed";
        ++misses;
        continue;
      }
      ASSERT_TRUE(h.Hit()) << "mj_ray hit at " << t_mj;
      const double cos_incidence = std::abs(h.normal_W.cast<double>().dot(dir));
      EXPECT_NEAR(h.distance_m, t_mj, Tolerance(cos_incidence)) << "cos " << cos_incidence;
      max_error = std::max(max_error, std::abs(h.distance_m - t_mj));
      ++compared;
      continue;
    }
    // Round shapes: compare where the ray hits the inscribed shape; elsewhere only check that
    // Embree does not hit where MuJoCo sees nothing.
    const mjtNum t_in = mju_rayGeom(data->geom_xpos, data->geom_xmat, inner_size, origin.data(),
                                    dir.data(), model->geom_type[0]);
    if (t_in < 0) {
      if (t_mj < 0) {
        EXPECT_FALSE(h.Hit()) << "Embree hit at " << h.distance_m << " where mj_ray missed";
        ++misses;
      }
      continue;
    }
    ASSERT_GE(t_mj, 0);
    ASSERT_TRUE(h.Hit()) << "mj_ray hit at " << t_mj;
    const double tol = Tolerance(std::abs(h.normal_W.cast<double>().dot(dir)));
    EXPECT_GE(h.distance_m, t_mj - tol);
    EXPECT_LE(h.distance_m, t_in + tol);
    max_error = std::max(max_error, std::abs(h.distance_m - t_mj));
    max_band = std::max(max_band, t_in - t_mj);
    ++compared;
  }
  // Enough of both kinds for the comparison to mean something.
  EXPECT_GT(compared, rays_wanted / 5);
  EXPECT_GT(misses, 0);
  std::printf(
      "%s: %d rays compared, %d misses; max |t_embree - t_mj| = %.3g m%s\n", shape.name.c_str(),
      compared, misses, max_error,
      shape.round ? (", max band t_in - t_mj = " + std::to_string(max_band) + " m").c_str() : "");
}

TEST(RaySceneMujocoCrossCheck, Box) {
  CrossCheckShape s;
  s.name = "box";
  s.geom = sim::BoxGeom("box", Vec3(0.6, 0.4, 0.8), Transform::Identity());
  s.mesh = MakeBox(Vec3(0.6, 0.4, 0.8));
  CrossCheck(s, MakeTransform(Vec3(0.3, -0.2, 0.5), Vec3(10, 20, 30)), 3000);
}

TEST(RaySceneMujocoCrossCheck, Plane) {
  CrossCheckShape s;
  s.name = "plane";
  s.geom = sim::PlaneGeom("plane", 1.2, 1.0, Transform::Identity());
  s.mesh = MakePlane(1.2, 1.0);
  s.one_sided_plane = true;
  CrossCheck(s, MakeTransform(Vec3(0.1, 0.2, -0.3), Vec3(-15, 5, 40)), 3000);
}

TEST(RaySceneMujocoCrossCheck, Sphere) {
  CrossCheckShape s;
  s.name = "sphere";
  s.geom = sim::SphereGeom("sphere", 0.5, Transform::Identity());
  s.mesh = MakeSphere(0.5, 256, 128);
  s.round = true;
  CrossCheck(s, MakeTransform(Vec3(-0.2, 0.1, 0.4), Vec3(0, 0, 0)), 3000);
}

TEST(RaySceneMujocoCrossCheck, Capsule) {
  CrossCheckShape s;
  s.name = "capsule";
  s.geom = sim::CapsuleGeom("capsule", 0.25, 0.8, Transform::Identity());
  s.mesh = MakeCapsule(0.25, 0.8, 256, 64);
  s.axis_a = Vec3(0, 0, -0.4);
  s.axis_b = Vec3(0, 0, 0.4);
  s.round = true;
  CrossCheck(s, MakeTransform(Vec3(0.2, 0.3, -0.1), Vec3(30, -20, 60)), 3000);
}

}  // namespace
}  // namespace tofir::scenes
