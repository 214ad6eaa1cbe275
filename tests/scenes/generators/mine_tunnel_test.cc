// The mine drift generator: determinism, dimensions, roughness statistics, features at their
// spacings, and the 200 m performance figures.
#include "scenes/generators/mine_tunnel.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/math.h"
#include "scenes/world/material.h"
#include "tests/scenes/scene_test_util.h"

namespace tofir::scenes {
namespace {

using testing::CountPrefix;
using testing::FindStatic;
using testing::HashStatics;

// The config reader: defaults for absent keys, and located errors.
core::Error ReadError(const std::string& text) {
  try {
    ReadConfig<MineTunnelConfig>(core::ConfigNode::LoadString(text, "w.yaml"));
  } catch (const core::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return core::Error("no error");
}

TEST(MineTunnelConfig, ReaderDefaultsRangesAndCrossKeyRules) {
  const MineTunnelConfig c =
      ReadConfig<MineTunnelConfig>(core::ConfigNode::LoadString("width_m: 6\n", "w.yaml"));
  EXPECT_EQ(c.width_m, 6.0);
  EXPECT_EQ(c.length_m, 120.0);
  EXPECT_EQ(c.support_type, "steel");
  EXPECT_EQ(c.where.ToString(), "w.yaml:1:1");
  core::Error e = ReadError("length_m: 4\n");
  EXPECT_EQ(std::string(e.what()), "w.yaml:1:11: length_m must be in [10, 2000], got 4");
  e = ReadError("height_m: 12\n");  // the intersection of the reader's and generator's ranges
  EXPECT_EQ(e.message(), "height_m must be in [2, 10], got 12");
  e = ReadError("support_type: timbre\n");
  EXPECT_EQ(e.message(),
            "support_type must be one of steel | timber, got 'timbre' (did you mean 'timber'?)");
  e = ReadError("width_m: 2\nheight_m: 2\nroughness_m: 0.2\n");
  EXPECT_EQ(std::string(e.what()),
            "w.yaml:3:14: roughness_m must be in [0, 0.05 * min(width_m, height_m)] (the rock is "
            "displaced by up to 3 x roughness)");
  // A config set in code is checked against the same list.
  MineTunnelConfig wide;
  wide.width_m = 25;
  wide.where = core::Location{"s.yaml", 2, 3};
  World w;
  w.materials = MaterialLibrary::Default();
  try {
    GenerateMineTunnel(wide, 1, &w);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& err) {
    EXPECT_EQ(std::string(err.what()), "s.yaml:2:3: world.width_m must be in [2, 20], got 25");
  }
}

// A short, coarse drift keeps the tests fast; the features are the same as in long ones.
MineTunnelConfig SmallTunnel() {
  MineTunnelConfig c;
  c.length_m = 40;
  c.mesh_resolution_m = 0.1;
  c.support_spacing_m = 8;
  c.lamp_spacing_m = 10;
  c.cubby_spacing_m = 0;
  c.muck_piles = 1;
  c.parked_machines = 1;
  c.rails = true;
  return c;
}

World Generate(const MineTunnelConfig& c, uint64_t seed, int threads = 0) {
  World w;
  w.materials = MaterialLibrary::Default();
  GenerateMineTunnel(c, seed, &w, threads);
  return w;
}

TEST(MineTunnel, SameSeedSameWorldBitForBitOnAnyThreadCount) {
  MineTunnelConfig c = SmallTunnel();
  c.cubby_spacing_m = 15;
  const World a = Generate(c, 5, 1), b = Generate(c, 5, 2), d = Generate(c, 5, 0);
  EXPECT_EQ(HashStatics(a), HashStatics(b));
  EXPECT_EQ(HashStatics(a), HashStatics(d));
  EXPECT_EQ(a.TriangleCount(), b.TriangleCount());
  const World other = Generate(c, 6, 2);
  EXPECT_NE(HashStatics(a), HashStatics(other));
}

TEST(MineTunnel, EveryObjectNamedValidAndWithAStaticInstanceId) {
  MineTunnelConfig c = SmallTunnel();
  c.cubby_spacing_m = 12;
  const World w = Generate(c, 3);
  std::set<std::string> names;
  for (const StaticObject& s : w.statics) {
    EXPECT_TRUE(names.insert(s.name).second) << "duplicate " << s.name;
    EXPECT_GE(s.instance_id, 1);
    EXPECT_LE(s.instance_id, 999);
    EXPECT_TRUE(testing::MeshValid(s.mesh)) << s.name;
    EXPECT_GT(s.mesh.TriangleCount(), 0u) << s.name;
  }
  for (const char* name :
       {"rock", "floor", "back_wall", "face", "roof_bolts", "roof_mesh", "vent_duct", "air_pipe",
        "water_pipe", "cable_a", "cable_b", "rails", "sleepers"}) {
    EXPECT_NE(FindStatic(w, name), nullptr) << name;
  }
  EXPECT_EQ(w.materials[FindStatic(w, "rock")->material].semantic_class, SemanticClass::kRock);
  EXPECT_EQ(w.materials[FindStatic(w, "floor")->material].semantic_class, SemanticClass::kFloor);
  EXPECT_EQ(w.materials[FindStatic(w, "vent_duct")->material].semantic_class,
            SemanticClass::kInfrastructure);
  EXPECT_EQ(w.materials[FindStatic(w, "support_001")->material].semantic_class,
            SemanticClass::kSupport);
  EXPECT_EQ(w.materials[FindStatic(w, "lamp_0")->material].name, "lamp_glass");
}

// Bounds of the rock: x runs 0..length (plus the end faces' roughness and the hidden overlap of
// 3 sigma + 2 resolution), |y| <= width/2 + 3 sigma, crown at height +- 3 sigma: displacements
// are clipped at 3 x roughness.
TEST(MineTunnel, BoundsMatchLengthWidthHeightWithinRoughness) {
  MineTunnelConfig c = SmallTunnel();
  const World w = Generate(c, 11);
  const double sigma = c.roughness_m, clip = 3 * sigma, ext = clip + 2 * c.mesh_resolution_m;
  const Bounds rock = FindStatic(w, "rock")->mesh.ComputeBounds();
  const float eps = 1e-4f;
  EXPECT_NEAR(rock.lo.x(), -ext, eps);
  EXPECT_NEAR(rock.hi.x(), c.length_m + ext, eps);
  EXPECT_LE(rock.hi.y(), 0.5 * c.width_m + clip + eps);
  EXPECT_GE(rock.lo.y(), -0.5 * c.width_m - clip - eps);
  EXPECT_GT(rock.hi.y(), 0.5 * c.width_m + 0.5 * clip);  // the walls really are rough
  EXPECT_LE(rock.hi.z(), c.height_m + clip + eps);
  EXPECT_GE(rock.hi.z(), c.height_m - clip);
  const Bounds face = FindStatic(w, "face")->mesh.ComputeBounds();
  EXPECT_GE(face.lo.x(), c.length_m - clip - eps);
  EXPECT_LE(face.hi.x(), c.length_m + clip + eps);
  const Bounds back = FindStatic(w, "back_wall")->mesh.ComputeBounds();
  EXPECT_GE(back.lo.x(), -clip - eps);
  EXPECT_LE(back.hi.x(), clip + eps);
  // The floor is at z = 0 within its ruts (5 cm), puddle bowls (5 cm), berm (4 cm) and noise.
  const Bounds floor = FindStatic(w, "floor")->mesh.ComputeBounds();
  EXPECT_GT(floor.lo.z(), -0.15);
  EXPECT_LT(floor.hi.z(), 0.08);
  EXPECT_GT(floor.hi.y(), 0.5 * c.width_m + clip);  // reaches under the rock
}

// roughness_m is the RMS displacement: on the vertical walls |y| - width/2 is the displacement
// itself. The field's lowest octave (4 m) carries 75 % of the variance, so a 100 m drift gives
// about 2 x 25 x 2 independent 4 m cells per wall band: the RMS estimate has a ~10 % standard
// error; 25 % is a 2.5-sigma bound.
TEST(MineTunnel, WallDisplacementRmsIsTheRoughness) {
  MineTunnelConfig c = SmallTunnel();
  c.length_m = 100;
  c.roughness_m = 0.1;
  const World w = Generate(c, 21);
  const TriangleMesh& rock = FindStatic(w, "rock")->mesh;
  const double spring = MineTunnelSpringHeight(c);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const core::Vec3f& v : rock.vertices) {
    if (v.z() < 0.2 || v.z() > spring - 0.2 || v.x() < 1 || v.x() > c.length_m - 1) continue;
    const double d = std::abs(v.y()) - 0.5 * c.width_m;
    sum += d;
    sum2 += d * d;
    ++n;
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n, rms = std::sqrt(sum2 / n);
  EXPECT_NEAR(rms, c.roughness_m, 0.25 * c.roughness_m);
  EXPECT_LT(std::abs(mean), 0.3 * c.roughness_m);
}

TEST(MineTunnel, SmoothWallsWithoutRoughness) {
  MineTunnelConfig c = SmallTunnel();
  c.roughness_m = 0;
  const World w = Generate(c, 1);
  const Bounds rock = FindStatic(w, "rock")->mesh.ComputeBounds();
  EXPECT_NEAR(rock.hi.y(), 0.5 * c.width_m, 1e-5);
  EXPECT_NEAR(rock.hi.z(), c.height_m, 1e-5);
}

// Supports stand at x = k * spacing (k >= 1, up to length - 0.5) and are 0.15 m (steel) or
// 0.25 m (timber) thick along x; they stay inside the rock's innermost point.
TEST(MineTunnel, SupportsAtTheSpacing) {
  for (const char* type : {"steel", "timber"}) {
    MineTunnelConfig c = SmallTunnel();
    c.support_type = type;
    c.support_spacing_m = 7.5;
    const World w = Generate(c, 2);
    const int expected = static_cast<int>((c.length_m - 0.5) / c.support_spacing_m);
    ASSERT_EQ(CountPrefix(w, "support_"), expected) << type;
    const double thickness = std::string(type) == "steel" ? 0.15 : 0.25;
    for (int k = 1; k <= expected; ++k) {
      char name[32];
      std::snprintf(name, sizeof(name), "support_%03d", k);
      const StaticObject* s = FindStatic(w, name);
      ASSERT_NE(s, nullptr) << name;
      const Bounds b = s->mesh.ComputeBounds();
      EXPECT_NEAR(0.5 * (b.lo.x() + b.hi.x()), k * c.support_spacing_m, 1e-4) << name;
      EXPECT_NEAR(b.hi.x() - b.lo.x(), thickness, 1e-4) << name;
      EXPECT_LE(b.hi.y(), 0.5 * c.width_m - 3 * c.roughness_m) << name;
      EXPECT_LE(b.hi.z(), c.height_m - 3 * c.roughness_m) << name;
      EXPECT_EQ(w.materials[s->material].name,
                std::string(type) == "steel" ? "steel_support" : "timber");
    }
  }
}

TEST(MineTunnel, LampsAtTheirSpacingAreHotAndUnderTheRoof) {
  MineTunnelConfig c = SmallTunnel();
  c.support_spacing_m = 0;
  c.lamp_spacing_m = 10;
  const World w = Generate(c, 2);
  for (int k = 0; k < 4; ++k) {
    const StaticObject* lamp = FindStatic(w, "lamp_" + std::to_string(k));
    ASSERT_NE(lamp, nullptr) << k;
    const Bounds b = lamp->mesh.ComputeBounds();
    EXPECT_NEAR(0.5 * (b.lo.x() + b.hi.x()), (k + 0.5) * c.lamp_spacing_m, 1e-4);
    EXPECT_GT(b.lo.z(), MineTunnelSpringHeight(c));
    const Material& m = w.materials[lamp->material];
    EXPECT_EQ(m.temperature_source, TemperatureSource::kFixed);
    // Housing and glass are one lamp: one instance id.
    EXPECT_EQ(FindStatic(w, "lamp_" + std::to_string(k) + "_housing")->instance_id,
              lamp->instance_id);
  }
  EXPECT_EQ(FindStatic(w, "lamp_4"), nullptr);
  // Each fixture is a downward near-infrared source just below its glass.
  ASSERT_EQ(w.lamps.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const Bounds glass = FindStatic(w, "lamp_" + std::to_string(k))->mesh.ComputeBounds();
    EXPECT_NEAR(w.lamps[k].position_m.x(), 0.5 * (glass.lo.x() + glass.hi.x()), 1e-4);
    EXPECT_LT(w.lamps[k].position_m.z(), glass.lo.z());
    EXPECT_GT(w.lamps[k].position_m.z(), glass.lo.z() - 0.05);
    EXPECT_EQ(w.lamps[k].axis, -core::Vec3::UnitZ());
    EXPECT_GT(w.lamps[k].intensity_w_sr, 0);
  }
  c.lamp_spacing_m = 0;
  EXPECT_EQ(CountPrefix(Generate(c, 2), "lamp_"), 0);
  EXPECT_TRUE(Generate(c, 2).lamps.empty());
}

// Services and the duct stay inside the supports, so nothing pierces the steel sets.
TEST(MineTunnel, InfrastructureInsideTheSupports) {
  MineTunnelConfig c = SmallTunnel();
  const World w = Generate(c, 4);
  const double inner = 0.5 * c.width_m - 3 * c.roughness_m - 0.03 - 0.15;
  for (const char* name : {"air_pipe", "water_pipe", "cable_a", "cable_b", "vent_duct"}) {
    const Bounds b = FindStatic(w, name)->mesh.ComputeBounds();
    EXPECT_LE(std::max(std::abs(b.lo.y()), std::abs(b.hi.y())), inner + 1e-4) << name;
    EXPECT_GE(b.lo.x(), 0.0) << name;
    EXPECT_LE(b.hi.x(), c.length_m) << name;
  }
  EXPECT_LT(FindStatic(w, "air_pipe")->mesh.ComputeBounds().hi.y(), 0);  // right wall
  EXPECT_GT(FindStatic(w, "cable_a")->mesh.ComputeBounds().lo.y(), 0);   // left wall
  // The duct hangs under the crown, clear of the LHD's 2.12 m cab roof.
  const Bounds duct = FindStatic(w, "vent_duct")->mesh.ComputeBounds();
  EXPECT_GT(duct.lo.z(), 2.2);
  EXPECT_LT(duct.hi.z(), c.height_m - 3 * c.roughness_m - 0.15);
  c.duct = false;
  c.rails = false;
  const World bare = Generate(c, 4);
  EXPECT_EQ(FindStatic(bare, "vent_duct"), nullptr);
  EXPECT_EQ(FindStatic(bare, "rails"), nullptr);
}

// Cubbies alternate left and right and every third opening is a cross-cut through both walls;
// the rock is pushed out by the cubby depth there, and a parked machine with a hot engine
// stands in the first cubby.
TEST(MineTunnel, CubbiesCrossCutsAndParkedMachine) {
  MineTunnelConfig c = SmallTunnel();
  c.length_m = 70;
  c.cubby_spacing_m = 20;  // openings at x = 10 (left), 30 (right), 50 (cross-cut)
  c.muck_piles = 1;
  c.parked_machines = 1;
  const World w = Generate(c, 8);
  const TriangleMesh& rock = FindStatic(w, "rock")->mesh;
  double max_left_10 = -1e9, min_right_10 = 1e9, min_right_30 = 1e9, max_left_30 = -1e9;
  double max_left_50 = -1e9, min_right_50 = 1e9;
  for (const core::Vec3f& v : rock.vertices) {
    if (std::abs(v.x() - 10) < 0.5) {
      max_left_10 = std::max<double>(max_left_10, v.y());
      min_right_10 = std::min<double>(min_right_10, v.y());
    }
    if (std::abs(v.x() - 30) < 0.5) {
      max_left_30 = std::max<double>(max_left_30, v.y());
      min_right_30 = std::min<double>(min_right_30, v.y());
    }
    if (std::abs(v.x() - 50) < 0.5) {
      max_left_50 = std::max<double>(max_left_50, v.y());
      min_right_50 = std::min<double>(min_right_50, v.y());
    }
  }
  const double hw = 0.5 * c.width_m, clip = 3 * c.roughness_m;
  EXPECT_NEAR(max_left_10, hw + 3.5, clip + 1e-3);
  EXPECT_LE(-min_right_10, hw + clip + 1e-3);
  EXPECT_NEAR(-min_right_30, hw + 3.5, clip + 1e-3);
  EXPECT_LE(max_left_30, hw + clip + 1e-3);
  EXPECT_NEAR(max_left_50, hw + 2 * c.width_m, clip + 1e-3);
  EXPECT_NEAR(-min_right_50, hw + 2 * c.width_m, clip + 1e-3);
  EXPECT_NE(FindStatic(w, "cubby_floor_0_l"), nullptr);
  EXPECT_NE(FindStatic(w, "cubby_floor_2_r"), nullptr);
  // The machine: class machine, a hot engine, all parts one instance, inside the first cubby.
  const StaticObject* engine = FindStatic(w, "machine_0_machine_engine");
  const StaticObject* body = FindStatic(w, "machine_0_machine_paint");
  ASSERT_NE(engine, nullptr);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(engine->instance_id, body->instance_id);
  const Material& hot = w.materials[engine->material];
  EXPECT_EQ(hot.semantic_class, SemanticClass::kMachine);
  EXPECT_EQ(hot.temperature_source, TemperatureSource::kFixed);
  EXPECT_GT(hot.temperature_K, core::CelsiusToKelvin(50));
  const Bounds mb = body->mesh.ComputeBounds();
  EXPECT_GT(mb.lo.y(), hw);  // parked beyond the drift wall, clear of traffic
  EXPECT_GT(mb.lo.x(), 10 - 3.5);
  EXPECT_LT(mb.hi.x(), 10 + 3.5);
  // The muck pile took the next free opening (the right cubby at x = 30).
  const Bounds muck = FindStatic(w, "muck_pile_0")->mesh.ComputeBounds();
  EXPECT_NEAR(0.5 * (muck.lo.x() + muck.hi.x()), 30, 0.01);
  EXPECT_LT(muck.hi.y(), -hw);
}

TEST(MineTunnel, OutOfRangeParametersAreLocatedErrors) {
  MineTunnelConfig c = SmallTunnel();
  c.where = core::Location{"scenario.yaml", 4, 3};
  c.mesh_resolution_m = 0.002;
  try {
    Generate(c, 1);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(std::string(e.what()).find("mesh_resolution_m"), std::string::npos) << e.what();
  }
  c = SmallTunnel();
  c.support_type = "concrete";
  EXPECT_THROW(Generate(c, 1), core::Error);
  c = SmallTunnel();
  c.length_m = 5000;
  c.mesh_resolution_m = 0.02;  // ~180 M triangles
  EXPECT_THROW(Generate(c, 1), core::Error);
}

// The corners of the scenario reader's ranges (width 2..20 m, height 2..10 m, roughness up to
// 5 % of the smaller of the two, any spacing >= 1 m) all give valid meshes inside the drift's box.
TEST(MineTunnel, ExtremeParametersGiveValidMeshes) {
  for (double width : {2.0, 20.0}) {
    for (double height : {2.0, 10.0}) {
      for (double rough : {0.0, 0.05 * std::min(width, height)}) {
        MineTunnelConfig c;
        c.length_m = 12;
        c.width_m = width;
        c.height_m = height;
        c.roughness_m = rough;
        c.mesh_resolution_m = 0.25;
        c.support_spacing_m = 1;
        c.lamp_spacing_m = 1;
        c.cubby_spacing_m = width > 10 ? 0 : 1;
        c.rails = true;
        c.muck_piles = 3;
        c.parked_machines = width > 10 && height > 5 ? 1 : 0;
        const World w = Generate(c, 1);
        // Displacement plus the hidden overlaps (ends: 2 x resolution; muck pile skirts reach
        // 1.5 m into the wall), plus float rounding.
        const double clip = 3 * rough + 0.5 + 1e-4;
        const double reach = 0.5 * width + clip + 1.5 + (c.cubby_spacing_m > 0 ? 2 * width : 0);
        for (const StaticObject& s : w.statics) {
          ASSERT_TRUE(testing::MeshValid(s.mesh)) << s.name;
          const Bounds b = s.mesh.ComputeBounds();
          EXPECT_GE(b.lo.x(), -clip) << s.name;
          EXPECT_LE(b.hi.x(), c.length_m + clip) << s.name;
          EXPECT_LE(std::max(-b.lo.y(), b.hi.y()), reach) << s.name;
          EXPECT_GE(b.lo.z(), -0.5) << s.name;
          EXPECT_LE(b.hi.z(), height + clip) << s.name;
        }
      }
    }
  }
  // A machine that fits nowhere is an error, not a machine in the wall.
  MineTunnelConfig narrow;
  narrow.length_m = 20;
  narrow.width_m = 3;
  narrow.cubby_spacing_m = 0;
  narrow.parked_machines = 1;
  try {
    Generate(narrow, 1);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("parked_machines: 0"), std::string::npos) << e.what();
  }
}

// The performance contract: a 200 m drift at the default 5 cm resolution, all default features.
// Reported, not asserted on time (machines differ); memory is asserted under 1 GB.
TEST(MineTunnel, Default200mTunnelSizeTimeAndMemory) {
  MineTunnelConfig c;  // defaults: 5 x 4 m, 8 cm roughness, 5 cm mesh, all features
  c.length_m = 200;
  World w;
  w.materials = MaterialLibrary::Default();
  const auto t0 = std::chrono::steady_clock::now();
  GenerateMineTunnel(c, 1, &w);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t bytes = 0;
  for (const StaticObject& s : w.statics) {
    bytes += s.mesh.vertices.capacity() * sizeof(core::Vec3f) +
             s.mesh.triangles.capacity() * sizeof(s.mesh.triangles[0]);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_mb = usage.ru_maxrss / 1024.0;
  std::cout << "200 m tunnel: " << w.TriangleCount() << " triangles, " << w.statics.size()
            << " objects, " << seconds << " s, mesh " << bytes / 1048576.0 << " MiB, peak RSS "
            << peak_mb << " MiB\n";
  RecordProperty("triangles", std::to_string(w.TriangleCount()));
  RecordProperty("seconds", std::to_string(seconds));
  RecordProperty("peak_rss_mib", std::to_string(peak_mb));
  EXPECT_GT(w.TriangleCount(), 2000000u);
  EXPECT_LT(w.TriangleCount(), 3500000u);
  EXPECT_LT(peak_mb, 1024.0);
}

}  // namespace
}  // namespace tofir::scenes
