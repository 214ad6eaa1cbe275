// `world.type: primitives`: exact sizes, poses and bounds of each shape, the documented
// conventions (plane facing local +z, capsule along local z), derived materials and errors.
#include "scenes/generators/primitives_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "scenes/world/material.h"

namespace tofir::scenes {
namespace {

using core::Vec3;

// Vertices are floats: coordinates of a few metres are exact to ~1e-6 m.
constexpr double kEps = 2e-6;

PrimitiveObjectConfig Object(const std::string& shape, const Vec3& size, const Vec3& pose,
                             const Vec3& rpy = Vec3::Zero()) {
  PrimitiveObjectConfig o;
  o.shape = shape;
  o.size_m = size;
  o.pose_m = pose;
  o.rpy_deg = rpy;
  return o;
}

World Generate(const std::vector<PrimitiveObjectConfig>& objects) {
  PrimitivesConfig c;
  c.objects = objects;
  World w;
  w.materials = MaterialLibrary::Default();
  GeneratePrimitivesWorld(c, 1, &w);
  return w;
}

void ExpectBounds(const TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const Bounds b = m.ComputeBounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.lo[k], lo[k], kEps) << "axis " << k;
    EXPECT_NEAR(b.hi[k], hi[k], kEps) << "axis " << k;
  }
}

// Unit normal of triangle t (counter-clockwise = front).
Vec3 Normal(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3 a = m.vertices[tri[0]].cast<double>(), b = m.vertices[tri[1]].cast<double>(),
             c = m.vertices[tri[2]].cast<double>();
  return (b - a).cross(c - a).normalized();
}

TEST(PrimitivesWorld, BoxFullExtentsAtItsPose) {
  const World w = Generate({Object("box", Vec3(0.5, 1, 2), Vec3(1, 2, 3)),
                            Object("box", Vec3(0.5, 1, 2), Vec3(-1, 0, 0), Vec3(0, 0, 90))});
  ASSERT_EQ(w.statics.size(), 2u);
  ExpectBounds(w.statics[0].mesh, Vec3(0.75, 1.5, 2), Vec3(1.25, 2.5, 4));
  // Yaw 90: the box's x extent now lies along world y.
  ExpectBounds(w.statics[1].mesh, Vec3(-1.5, -0.25, -1), Vec3(-0.5, 0.25, 1));
  EXPECT_EQ(w.statics[0].instance_id, 1);
  EXPECT_EQ(w.statics[1].instance_id, 2);
  EXPECT_EQ(w.statics[0].name, "object0");
  EXPECT_EQ(w.statics[1].name, "object1");
  EXPECT_EQ(w.materials[w.statics[0].material].name, "concrete");
}

// The wall_2m scenario's wall: a 0.1 m box centred at x = 2.05 has its front face at 2.000.
TEST(PrimitivesWorld, WallTwoMetresAway) {
  const World w = Generate({Object("box", Vec3(0.1, 8, 8), Vec3(2.05, 0, 1))});
  EXPECT_NEAR(w.statics[0].mesh.ComputeBounds().lo.x(), 2.0, kEps);
}

TEST(PrimitivesWorld, PlaneFacesLocalZAndRotatesToFaceACamera) {
  const World w = Generate({Object("plane", Vec3(2, 3, 99), Vec3(0, 0, 1)),
                            Object("plane", Vec3(2, 3, 99), Vec3(4, 0, 1), Vec3(0, -90, 0))});
  const TriangleMesh& flat = w.statics[0].mesh;
  ExpectBounds(flat, Vec3(-1, -1.5, 1), Vec3(1, 1.5, 1));
  for (std::size_t t = 0; t < flat.triangles.size(); ++t) {
    EXPECT_NEAR(Normal(flat, t).z(), 1.0, 1e-6);
  }
  // Pitch -90: local +z turns to world -x (towards a camera at the origin looking along +x);
  // local x (2 m) lies along world z, local y (3 m) along world y.
  const TriangleMesh& wall = w.statics[1].mesh;
  ExpectBounds(wall, Vec3(4, -1.5, 0), Vec3(4, 1.5, 2));
  for (std::size_t t = 0; t < wall.triangles.size(); ++t) {
    EXPECT_NEAR(Normal(wall, t).x(), -1.0, 1e-6);
  }
}

TEST(PrimitivesWorld, SphereDiameterIsSizeX) {
  const World w = Generate({Object("sphere", Vec3(0.6, 0, 0), Vec3(1, -2, 0.5))});
  const TriangleMesh& m = w.statics[0].mesh;
  ExpectBounds(m, Vec3(0.7, -2.3, 0.2), Vec3(1.3, -1.7, 0.8));
  for (const core::Vec3f& v : m.vertices) {
    EXPECT_NEAR((v.cast<double>() - Vec3(1, -2, 0.5)).norm(), 0.3, kEps);
  }
  // Facets lie within 0.25 % of the radius inside the sphere (the closest facet plane is at
  // 0.9976 r); their centroids are on the facets.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 c = (m.vertices[tri[0]].cast<double>() + m.vertices[tri[1]].cast<double>() +
                    m.vertices[tri[2]].cast<double>()) /
                   3;
    EXPECT_GT((c - Vec3(1, -2, 0.5)).norm(), 0.3 * (1 - 0.0025));
  }
}

TEST(PrimitivesWorld, CapsuleDiameterXTotalLengthZ) {
  const World w = Generate({Object("capsule", Vec3(0.4, 0, 1.8), Vec3(0, 0, 0.9)),
                            Object("capsule", Vec3(0.4, 0, 1.8), Vec3(5, 0, 1), Vec3(90, 0, 0))});
  ExpectBounds(w.statics[0].mesh, Vec3(-0.2, -0.2, 0), Vec3(0.2, 0.2, 1.8));
  // Roll 90 turns local z onto world -y.
  ExpectBounds(w.statics[1].mesh, Vec3(4.8, -0.9, 0.8), Vec3(5.2, 0.9, 1.2));
}

TEST(PrimitivesWorld, OverridesMakeADerivedMaterial) {
  PrimitiveObjectConfig plate = Object("box", Vec3(0.01, 1, 1), Vec3(1, 0, 1));
  plate.name = "plate";
  plate.material = "matte_white";
  plate.emissivity = 0.95;
  plate.temperature_c = 37.0;
  PrimitiveObjectConfig wall = Object("box", Vec3(0.1, 4, 4), Vec3(3, 0, 1));
  wall.name = "wall";
  wall.reflectance_nir = 0.2;
  PrimitiveObjectConfig plain = Object("sphere", Vec3(1, 1, 1), Vec3(0, 3, 1));
  plain.material = "skin";
  const World w = Generate({plate, wall, plain});
  const Material& p = w.materials[w.statics[0].material];
  EXPECT_EQ(p.name, "matte_white#plate");
  EXPECT_DOUBLE_EQ(p.emissivity, 0.95);
  EXPECT_DOUBLE_EQ(
      p.reflectance_nir,
      MaterialLibrary::Default()[MaterialLibrary::Default().Id("matte_white")].reflectance_nir);
  EXPECT_EQ(p.temperature_source, TemperatureSource::kFixed);
  EXPECT_DOUBLE_EQ(p.temperature_K, 310.15);
  const Material& c = w.materials[w.statics[1].material];
  EXPECT_EQ(c.name, "concrete#wall");
  EXPECT_DOUBLE_EQ(c.reflectance_nir, 0.2);
  EXPECT_DOUBLE_EQ(c.emissivity, 0.92);
  EXPECT_EQ(c.temperature_source, TemperatureSource::kAir);
  // No overrides: the library material itself.
  EXPECT_EQ(w.materials[w.statics[2].material].name, "skin");
  EXPECT_EQ(w.materials.Find("concrete"), MaterialLibrary::Default().Find("concrete"));
}

void ExpectError(const PrimitiveObjectConfig& o, const std::string& fragment) {
  try {
    Generate({Object("box", Vec3(1, 1, 1), Vec3(0, 0, 0)), o});
    FAIL() << "expected an error with '" << fragment << "'";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().file, "scene.yaml");
    EXPECT_EQ(e.where().line, 12);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("world.objects[1]"), std::string::npos) << e.what();
  }
}

TEST(PrimitivesWorld, ErrorsNameTheObjectsLocation) {
  PrimitiveObjectConfig o = Object("box", Vec3(1, 1, 1), Vec3(0, 0, 0));
  o.where = core::Location{"scene.yaml", 12, 7};
  o.material = "concret";
  ExpectError(o, "unknown material 'concret' (did you mean 'concrete'?); known: rock");
  o.material = "concrete";
  o.shape = "cube";
  ExpectError(o, "shape must be one of box | plane | sphere | capsule, got 'cube'");
  o.shape = "capsule";
  o.size_m = Vec3(0.5, 0, 0.3);
  ExpectError(o, "must be at least its diameter");
  o.shape = "box";
  o.size_m = Vec3(1, 0, 1);
  ExpectError(o, "size_m y must be > 0");
  o.size_m = Vec3(1, 1, 1);
  o.emissivity = 1.5;
  ExpectError(o, "emissivity must be in [0, 1]");
}

}  // namespace
}  // namespace tofir::scenes
