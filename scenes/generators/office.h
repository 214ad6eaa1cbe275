// The office generator (docs/architecture.md): `world.type: office`.
//
// Layout. The office room spans x = 0 .. size_m.x, y = -size_m.y / 2 .. size_m.y / 2, floor at
// z = 0 and ceiling at z = size_m.z (inner wall surfaces lie exactly on these planes). Along its
// -y side runs a 2 m corridor (y = -size_m.y / 2 - 2 .. -size_m.y / 2) reached by an open door;
// when the room is at least 8 m long a kitchen takes its +x end behind a partition wall
// (kitchen depth 20 % of size_m.x, 2.5 to 4 m) with a counter and a hot coffee machine. The +y
// wall is the outside wall, with windows (sill 0.9 m) and a hot radiator under each.
//
// Desks (`desks`, exactly that many) stand in two rows facing a central aisle along y = 0:
// desk centres at y = +-1.9 m, chairs at y = +-2.6 m (seat top 0.43 m), the person sitting on
// such a chair faces the aisle (heading -90 deg on the +y side, +90 deg on the -y side). Desk
// columns are at x = 2, 2 + p, 2 + 2p, ... with the widest pitch p of 4, 3 or 2 m that fits all
// desks; desk k is in column k / 2, on the +y side for even k. Each desk has a warm monitor
// facing its chair and a warm PC under it. Further: ceiling lights on a 2.4 m grid, bookshelves
// on the x = 0 wall, plants in corners and in the corridor. The seed jitters furniture (a few
// cm, a few degrees), door angles and plant and book sizes.
//
// Names: "desk_00", "chair_00", "monitor_00", "pc_00", ... (each its own instance id).
#pragma once

#include <cstdint>
#include <optional>

#include "core/config_reader.h"
#include "core/math.h"
#include "scenes/world/generator_config.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// Reads parent[key] as a room size [x, y, height] with x, y in [2, 200] and height in [2, 10].
void ReadRoomSize(const core::ConfigNode& parent, const char* key, core::Vec3* size_m);

// The config of `world.type: office`: the keys of docs/scenario.md, listed once in Visit.
struct OfficeConfig {
  core::Vec3 size_m = core::Vec3(16, 10, 3);  // room extents x, y, height
  int desks = 6;
  core::Location where;  // of the world section: generation errors point here

  template <typename V>
  void Visit(V* v) {
    v->Custom("size_m", &size_m, ReadRoomSize, "m", "`" + VectorText(size_m) + "`",
              "x, y in [2, 200]; height in [2, 10]",
              "room extents: length (x), width (y), ceiling height");
    v->Integer("desks", &desks, 0, 200, "desks, each with chair, monitor and PC");
  }
  std::optional<ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

// Fills world->statics. Throws core::Error at config.where when size_m is out of range or the
// desks do not fit (the message gives the most that fit).
void GenerateOffice(const OfficeConfig& config, uint64_t seed, World* world);

}  // namespace tofir::scenes
