#include "scenes/generators/office.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/rng.h"
#include "scenes/world/shapes.h"
#include "scenes/world/static_builder.h"

namespace tofir::scenes {
namespace {

using core::Mat3;
using core::Transform;
using core::Vec3;

constexpr double kCorridorWidth = 2.0;
constexpr double kOuterWall = 0.2;
constexpr double kInnerWall = 0.1;
constexpr double kDeskRowY = 1.9;
constexpr double kChairRowY = 2.6;
constexpr double kDeskLength = 1.6;  // along x
constexpr double kDeskDepth = 0.8;   // along y
constexpr double kDeskHeight = 0.75;
constexpr double kFirstColumnX = 2.0;

enum Sub : uint64_t { kSubFurniture = 20, kSubDoors, kSubPlants, kSubBooks };

std::string Numbered(const char* stem, int k) {
  char name[48];
  std::snprintf(name, sizeof(name), "%s_%02d", stem, k);
  return name;
}

Transform Pose(const Vec3& t, double yaw_deg) {
  return core::MakeTransform(t, Vec3(0, 0, yaw_deg));
}

TriangleMesh Posed(TriangleMesh m, const Transform& X) {
  m.Transform(X);
  return m;
}

// An opening in a wall: [lo, hi] along the wall, [z_lo, z_hi] in height.
struct Opening {
  double lo, hi, z_lo, z_hi;
};

// A straight wall of height `height` as boxes around its openings. It runs along x when
// `along_x` (spanning [a0, a1] in x and [b0, b1] in y), else along y (a in y, b in x).
TriangleMesh Wall(bool along_x, double a0, double a1, double b0, double b1, double height,
                  std::vector<Opening> openings) {
  std::sort(openings.begin(), openings.end(),
            [](const Opening& p, const Opening& q) { return p.lo < q.lo; });
  TriangleMesh m;
  auto box = [&](double u0, double u1, double z0, double z1) {
    if (u1 - u0 < 1e-6 || z1 - z0 < 1e-6) return;
    if (along_x) {
      m.Append(MakeBoxBetween(Vec3(u0, b0, z0), Vec3(u1, b1, z1)));
    } else {
      m.Append(MakeBoxBetween(Vec3(b0, u0, z0), Vec3(b1, u1, z1)));
    }
  };
  double u = a0;
  for (const Opening& o : openings) {
    box(u, o.lo, 0, height);
    box(o.lo, o.hi, 0, o.z_lo);
    box(o.lo, o.hi, o.z_hi, height);
    u = o.hi;
  }
  box(u, a1, 0, height);
  return m;
}

TriangleMesh DeskMesh() {
  TriangleMesh m = MakeBoxAt(Vec3(0, 0, kDeskHeight - 0.015), Vec3(kDeskLength, kDeskDepth, 0.03));
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      m.Append(MakeBoxAt(Vec3(sx * (0.5 * kDeskLength - 0.05), sy * (0.5 * kDeskDepth - 0.05),
                              0.5 * (kDeskHeight - 0.03)),
                         Vec3(0.05, 0.05, kDeskHeight - 0.03)));
    }
  }
  return m;
}

// A swivel chair whose seat faces +x (the sitter looks along +x), centred on its column.
TriangleMesh ChairMesh() {
  TriangleMesh m = MakeBoxAt(Vec3(0, 0, 0.40), Vec3(0.48, 0.48, 0.06));         // seat
  m.Append(MakeBoxAt(Vec3(-0.25, 0, 0.74), Vec3(0.05, 0.45, 0.5)));             // back
  m.Append(MakeBoxAt(Vec3(-0.25, 0, 0.45), Vec3(0.04, 0.06, 0.1)));             // back post
  m.Append(MakeCylinderBetween(Vec3(0, 0, 0.08), Vec3(0, 0, 0.37), 0.03, 10));  // column
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * core::kPi * k / 5;
    const Vec3 dir(std::cos(a), std::sin(a), 0);
    m.Append(MakeBoxAt(0.15 * dir + Vec3(0, 0, 0.065), Vec3(0.3, 0.04, 0.03),
                       core::RotationFromRpyDeg(Vec3(0, 0, core::RadToDeg(a)))));
    TriangleMesh caster = MakeSphere(0.025, 8, 4);
    caster.Transform(Pose(0.29 * dir + Vec3(0, 0, 0.025), 0));
    m.Append(caster);
  }
  return m;
}

// A monitor whose screen faces +x, standing on the desk top (z = 0 at the desk surface).
TriangleMesh MonitorMesh() {
  TriangleMesh m = MakeBoxAt(Vec3(0, 0, 0.005), Vec3(0.15, 0.2, 0.01));  // base
  m.Append(MakeBoxAt(Vec3(-0.02, 0, 0.1), Vec3(0.03, 0.04, 0.18)));      // stand
  m.Append(MakeBoxAt(Vec3(0.0, 0, 0.33), Vec3(0.03, 0.56, 0.34)));       // screen
  return m;
}

TriangleMesh RadiatorMesh(double length) {
  TriangleMesh m;
  // Vertical panels 5 cm apart, as on a column radiator.
  const int n = std::max(2, static_cast<int>(length / 0.05));
  for (int k = 0; k < n; ++k) {
    const double x = -0.5 * length + (k + 0.5) * length / n;
    m.Append(MakeBoxAt(Vec3(x, 0, 0.45), Vec3(0.03, 0.08, 0.6)));
  }
  m.Append(MakeBoxAt(Vec3(0, 0, 0.2), Vec3(length, 0.04, 0.04)));
  m.Append(MakeBoxAt(Vec3(0, 0, 0.7), Vec3(length, 0.04, 0.04)));
  return m;
}

// A bookshelf 0.9 m wide (along y), 0.35 m deep (along x, open towards +x), 1.9 m tall.
TriangleMesh ShelfMesh() {
  TriangleMesh m;
  const double w = 0.9, d = 0.35, h = 1.9, t = 0.02;
  for (double sy : {-1.0, 1.0}) {
    m.Append(MakeBoxAt(Vec3(0.5 * d, sy * (0.5 * w - 0.5 * t), 0.5 * h), Vec3(d, t, h)));
  }
  m.Append(MakeBoxAt(Vec3(0.5 * t, 0, 0.5 * h), Vec3(t, w, h)));  // back
  for (int k = 0; k < 5; ++k) {
    m.Append(MakeBoxAt(Vec3(0.5 * d, 0, 0.05 + k * 0.45), Vec3(d, w - 2 * t, t)));
  }
  return m;
}

// Books on the four upper boards of a shelf (same frame as ShelfMesh).
TriangleMesh BooksMesh(core::Rng* rng) {
  TriangleMesh m;
  for (int board = 0; board < 4; ++board) {
    const double z0 = 0.06 + board * 0.45;
    double y = -0.42;
    while (true) {
      const double thick = rng->Uniform(0.025, 0.06);
      if (y + thick > 0.42) break;
      const double tall = rng->Uniform(0.2, 0.32), deep = rng->Uniform(0.18, 0.28);
      if (rng->Uniform() < 0.85) {
        m.Append(MakeBoxBetween(Vec3(0.03, y, z0), Vec3(0.03 + deep, y + thick, z0 + tall)));
      }
      y += thick + 0.002;
    }
  }
  return m;
}

void AddPlant(StaticBuilder* out, const std::string& name, const Vec3& at, core::Rng* rng) {
  const uint16_t id = out->NewId(name);
  const double pot_r = 0.18, pot_h = 0.35;
  out->Add(name + "_pot", MakeCylinderBetween(at, at + Vec3(0, 0, pot_h), pot_r, 16), "plant_pot",
           id);
  TriangleMesh leaves;
  const double size = rng->Uniform(0.8, 1.2);
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * core::kPi * (k + rng->Uniform(0, 0.5)) / 6;
    const double r = 0.12 * size, z = pot_h + (0.25 + 0.12 * k) * size;
    TriangleMesh leaf = MakeEllipsoid(Vec3(0.22, 0.16, 0.14) * size, 12, 6);
    leaf.Transform(Pose(at + Vec3(r * std::cos(a), r * std::sin(a), z), core::RadToDeg(a)));
    leaves.Append(leaf);
  }
  out->Add(name, std::move(leaves), "plant_leaves", id);
}

// The room's dimensions and desk layout (what every step below reads); core::Error at
// config.where for a size out of range or desks that do not fit.
struct OfficeLayout {
  double Lx, Ly, H, hy;  // room extents and half width
  bool kitchen;          // a kitchen behind a partition at the +x end
  double room_end;       // x of the office room's end (the partition, or the east wall)
  int rows;              // desk rows: 2, 1 or 0
  double pitch;          // desk column pitch, m
};

OfficeLayout MakeLayout(const OfficeConfig& config) {
  const double Lx = config.size_m.x(), Ly = config.size_m.y(), H = config.size_m.z();
  if (!(Lx >= 2 && Lx <= 200 && Ly >= 2 && Ly <= 200 && H >= 2 && H <= 10)) {
    throw core::Error(config.where, "world.size_m must be x, y in [2, 200] and z in [2, 10] m");
  }
  if (config.desks < 0) throw core::Error(config.where, "world.desks must be >= 0");
  const double hy = 0.5 * Ly;
  const bool kitchen = Lx >= 8;
  const double kitchen_depth = std::clamp(0.2 * Lx, 2.5, 4.0);
  const double room_end = kitchen ? Lx - kitchen_depth - kInnerWall : Lx;

  // Desk layout: columns at the widest pitch that fits them all, two rows when the room is
  // wide enough for desk, chair and a passage behind it.
  const int rows = hy >= kChairRowY + 0.6 ? 2 : (hy >= 0.5 * kDeskDepth + 1.2 ? 1 : 0);
  auto columns_at = [&](double pitch) {
    int n = 0;
    while (kFirstColumnX + n * pitch + 0.5 * kDeskLength <= room_end - 0.5) ++n;
    return n;
  };
  double pitch = 0;
  for (double p : {4.0, 3.0, 2.0}) {
    if (columns_at(p) * rows >= config.desks) {
      pitch = p;
      break;
    }
  }
  if (config.desks > 0 && pitch == 0) {
    throw core::Error(config.where, "world.desks: " + std::to_string(config.desks) +
                                        " desks do not fit in a room of size_m [" +
                                        std::to_string(Lx) + ", " + std::to_string(Ly) +
                                        "]; at most " + std::to_string(columns_at(2.0) * rows) +
                                        " fit");
  }
  return {Lx, Ly, H, hy, kitchen, room_end, rows, pitch};
}

// Shell: floor and ceiling slabs over room and corridor, walls outside the room's planes.
void AddShell(const OfficeLayout& l, StaticBuilder* out) {
  const double Lx = l.Lx, H = l.H, hy = l.hy;
  const double y_min = -hy - kCorridorWidth - kOuterWall, y_max = hy + kOuterWall;
  out->Add("floor",
           MakeBoxBetween(Vec3(-kOuterWall, y_min, -0.05), Vec3(Lx + kOuterWall, y_max, 0)),
           "carpet");
  out->Add("ceiling",
           MakeBoxBetween(Vec3(-kOuterWall, y_min, H), Vec3(Lx + kOuterWall, y_max, H + 0.05)),
           "ceiling_tile");
  out->Add("wall_west", Wall(false, y_min, y_max, -kOuterWall, 0, H, {}), "wall_paint");
  out->Add("wall_east", Wall(false, y_min, y_max, Lx, Lx + kOuterWall, H, {}), "wall_paint");
  out->Add("wall_corridor_outer",
           Wall(true, 0, Lx, -hy - kCorridorWidth - kOuterWall, -hy - kCorridorWidth, H, {}),
           "wall_paint");
}

// Outside wall with windows (and a radiator under each).
void AddOutsideWall(const OfficeLayout& l, StaticBuilder* out) {
  const double Lx = l.Lx, H = l.H, hy = l.hy, room_end = l.room_end;
  const bool kitchen = l.kitchen;
  const double sill = 0.9, head = std::min(2.2, H - 0.3), window_width = 1.6;
  std::vector<Opening> windows;
  {
    const int n = std::max(1, static_cast<int>((Lx - 1.0) / 3.0));
    for (int k = 0; k < n; ++k) {
      const double xc = Lx * (k + 0.5) / n;
      if (kitchen && std::abs(xc - (room_end + 0.5 * kInnerWall)) < 0.5 * window_width + 0.2) {
        continue;  // keep the partition wall clear of window openings
      }
      windows.push_back({xc - 0.5 * window_width, xc + 0.5 * window_width, sill, head});
    }
    out->Add("wall_north", Wall(true, 0, Lx, hy, hy + kOuterWall, H, windows), "wall_paint");
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const Opening& w = windows[k];
      out->Add(Numbered("window", static_cast<int>(k)),
               MakeBoxBetween(Vec3(w.lo, hy + 0.095, w.z_lo), Vec3(w.hi, hy + 0.105, w.z_hi)),
               "window_glass");
      out->Add(
          Numbered("radiator", static_cast<int>(k)),
          Posed(RadiatorMesh(window_width - 0.4), Pose(Vec3(0.5 * (w.lo + w.hi), hy - 0.1, 0), 0)),
          "radiator");
    }
  }
}

// Corridor wall with the door into the office; the kitchen partition with its door, its counter
// and the coffee machine.
void AddDoorsAndKitchen(const OfficeLayout& l, core::Rng* doors, StaticBuilder* out) {
  const double Lx = l.Lx, H = l.H, hy = l.hy, room_end = l.room_end;
  const bool kitchen = l.kitchen;
  const double door_width = 0.9, door_height = std::min(2.1, H - 0.1);
  auto add_door = [&](const std::string& name, const Vec3& hinge, double closed_yaw_deg,
                      double swing_sign) {
    // The leaf turns about its hinge by 70..100 degrees.
    const double yaw = closed_yaw_deg + swing_sign * doors->Uniform(70, 100);
    TriangleMesh leaf =
        MakeBoxBetween(Vec3(0, -0.02, 0), Vec3(door_width - 0.02, 0.02, door_height - 0.01));
    out->Add(name, Posed(std::move(leaf), Pose(hinge, yaw)), "door");
  };
  {
    const double door_x = std::min(0.25 * Lx, room_end - 1.5);
    out->Add("wall_corridor",
             Wall(true, 0, Lx, -hy - kInnerWall, -hy, H,
                  {{door_x, door_x + door_width, 0, door_height}}),
             "wall_paint");
    add_door("door_00", Vec3(door_x + 0.01, -hy - 0.5 * kInnerWall, 0), 0, -1);
  }
  if (kitchen) {
    const double door_y = -hy + 0.6;
    out->Add("wall_kitchen",
             Wall(false, -hy, hy, room_end, room_end + kInnerWall, H,
                  {{door_y, door_y + door_width, 0, door_height}}),
             "wall_paint");
    add_door("door_01", Vec3(room_end + 0.5 * kInnerWall, door_y + 0.01, 0), 90, 1);
    // Counter along the east wall with the coffee machine on it.
    const double counter_y0 = -hy + 1.8, counter_y1 = hy - 0.4;
    if (counter_y1 - counter_y0 > 1.0) {
      out->Add("counter", MakeBoxBetween(Vec3(Lx - 0.65, counter_y0, 0), Vec3(Lx, counter_y1, 0.9)),
               "desk_laminate");
      const double yc = 0.5 * (counter_y0 + counter_y1);
      TriangleMesh machine =
          MakeBoxBetween(Vec3(Lx - 0.45, yc - 0.15, 0.9), Vec3(Lx - 0.1, yc + 0.15, 1.3));
      out->Add("coffee_machine", std::move(machine), "coffee_machine");
    }
  }
}

// Ceiling lights on a 2.4 m grid in each room and along the corridor.
void AddCeilingLights(const OfficeLayout& l, StaticBuilder* out) {
  const double Lx = l.Lx, H = l.H, hy = l.hy, room_end = l.room_end;
  const bool kitchen = l.kitchen;
  int k = 0;
  auto light = [&](double x, double y) {
    out->Add(Numbered("ceiling_light", k++),
             MakeBoxBetween(Vec3(x - 0.3, y - 0.3, H - 0.04), Vec3(x + 0.3, y + 0.3, H)),
             "ceiling_light");
  };
  auto grid = [&](double x0, double x1, double y0, double y1) {
    const int nx = std::max(1, static_cast<int>(std::round((x1 - x0) / 2.4)));
    const int ny = std::max(1, static_cast<int>(std::round((y1 - y0) / 2.4)));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        light(x0 + (x1 - x0) * (i + 0.5) / nx, y0 + (y1 - y0) * (j + 0.5) / ny);
      }
    }
  };
  grid(0, room_end, -hy, hy);
  if (kitchen) grid(room_end + kInnerWall, Lx, -hy, hy);
  const int nc = std::max(1, static_cast<int>(std::round(Lx / 3.0)));
  for (int i = 0; i < nc; ++i) light(Lx * (i + 0.5) / nc, -hy - 0.5 * kCorridorWidth);
}

// Bookshelves against the west wall, from the corridor side.
void AddBookshelves(const OfficeLayout& l, core::Rng* books, StaticBuilder* out) {
  const double Ly = l.Ly, hy = l.hy;
  const int n = std::clamp(static_cast<int>((Ly - 3.0) / 2.0), 1, 3);
  for (int k = 0; k < n; ++k) {
    const double yc = -hy + 0.9 + k * 1.0;
    if (yc + 0.45 > hy - 0.8) break;
    const uint16_t id = out->NewId("shelf");
    const Transform X = Pose(Vec3(0.0, yc, 0), 0);
    out->Add(Numbered("shelf", k), Posed(ShelfMesh(), X), "shelf", id);
    out->Add(Numbered("books", k), Posed(BooksMesh(books), X), "books", id);
  }
}

// Desks with chairs, monitors and PCs.
void AddDesks(const OfficeConfig& config, const OfficeLayout& l, core::Rng* furniture,
              StaticBuilder* out) {
  const int rows = l.rows;
  const double pitch = l.pitch;
  for (int k = 0; k < config.desks; ++k) {
    const int column = k / rows;
    const double side = (rows == 1 || k % rows == 0) ? 1.0 : -1.0;
    const double desk_y = rows == 2 ? side * kDeskRowY : 0.5 * kDeskDepth + 0.1;
    const double chair_y = rows == 2 ? side * kChairRowY : desk_y + 0.7;
    const double x = kFirstColumnX + column * pitch;
    // The chair's sitter faces the desk: towards -y on the +y side.
    const double facing = side > 0 ? -90.0 : 90.0;
    const Transform X_desk =
        Pose(Vec3(x + furniture->Uniform(-0.03, 0.03), desk_y + furniture->Uniform(-0.03, 0.03), 0),
             furniture->Uniform(-2, 2));
    out->Add(Numbered("desk", k), Posed(DeskMesh(), X_desk), "desk_laminate");
    const Transform X_chair = Pose(
        Vec3(x + furniture->Uniform(-0.05, 0.05), chair_y + furniture->Uniform(-0.03, 0.03), 0),
        facing + furniture->Uniform(-10, 10));
    out->Add(Numbered("chair", k), Posed(ChairMesh(), X_chair), "chair");
    // Monitor at the far edge of the desk, screen towards the chair.
    const double mx = furniture->Uniform(-0.3, 0.3);
    const Transform X_monitor =
        X_desk * Pose(Vec3(mx, -side * (0.5 * kDeskDepth - 0.2), kDeskHeight), facing + 180);
    out->Add(Numbered("monitor", k), Posed(MonitorMesh(), X_monitor), "monitor");
    // PC tower on the floor under one end of the desk.
    const double px = (furniture->Uniform() < 0.5 ? -1 : 1) * (0.5 * kDeskLength - 0.25);
    const Transform X_pc = X_desk * Pose(Vec3(px, 0, 0), 0);
    out->Add(Numbered("pc", k),
             Posed(MakeBoxBetween(Vec3(-0.1, -0.22, 0.02), Vec3(0.1, 0.23, 0.44)), X_pc),
             "pc_case");
  }
}

}  // namespace

void ReadRoomSize(const core::ConfigNode& parent, const char* key, core::Vec3* size_m) {
  if (!parent.Has(key)) return;
  const core::ConfigNode size = parent.Child(key);
  const Vec3 v = size.As<Vec3>();
  const core::Range xy = core::Range::Closed(2, 200), height = core::Range::Closed(2, 10);
  if (!xy.Contains(v.x()) || !xy.Contains(v.y()) || !height.Contains(v.z())) {
    size.Fail("must be [x, y, height] with x, y in [2, 200] and height in [2, 10], got [" +
              core::FormatNumber(v.x()) + ", " + core::FormatNumber(v.y()) + ", " +
              core::FormatNumber(v.z()) + "]");
  }
  *size_m = v;
}

void GenerateOffice(const OfficeConfig& config, uint64_t seed, World* world) {
  ValidateConfigOrThrow(config);
  // The room and where its desks go.
  const OfficeLayout l = MakeLayout(config);
  const double Lx = l.Lx, hy = l.hy, room_end = l.room_end;
  StaticBuilder out(world, config.where);
  // One stream per feature (core::Stream::kWorld sub-streams).
  core::Rng furniture(seed, core::Stream::kWorld, kSubFurniture);
  core::Rng doors(seed, core::Stream::kWorld, kSubDoors);
  core::Rng plants(seed, core::Stream::kWorld, kSubPlants);
  core::Rng books(seed, core::Stream::kWorld, kSubBooks);

  // Walls, floor and ceiling; the windows; the doors and the kitchen.
  AddShell(l, &out);
  AddOutsideWall(l, &out);
  AddDoorsAndKitchen(l, &doors, &out);
  // Ceiling lights and bookshelves.
  AddCeilingLights(l, &out);
  AddBookshelves(l, &books, &out);
  // Plants: the two far corners of the office room and one in the corridor.
  AddPlant(&out, "plant_00", Vec3(0.4, hy - 0.4, 0), &plants);
  AddPlant(&out, "plant_01", Vec3(room_end - 0.4, hy - 0.4, 0), &plants);
  AddPlant(&out, "plant_02", Vec3(plants.Uniform(0.5, Lx - 0.5), -hy - kCorridorWidth + 0.3, 0),
           &plants);
  // Desks with chairs, monitors and PCs.
  AddDesks(config, l, &furniture, &out);
}

}  // namespace tofir::scenes
