// Builds the World a scenario describes, through a string-keyed registry of generators
// (mine_tunnel, office, primitives), then adds the scenario's people and vehicle as actors.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// A generator fills world.statics (and may add props) from the world config; same seed, same
// world bit for bit.
using WorldGenerator = std::function<void(const core::WorldConfig&, uint64_t seed, World* world)>;

void RegisterWorldGenerator(const std::string& type, WorldGenerator generator);
std::vector<std::string> WorldGeneratorNames();

// The whole world of a scenario: generator + people + vehicle, materials from `materials`.
World BuildWorld(const core::Scenario& scenario, const MaterialLibrary& materials);

// Replaces the actors of `world` by the scenario's people and vehicle (what BuildWorld adds after
// the generator), leaving statics and materials alone.
void AddScenarioActors(const core::Scenario& scenario, World* world);

// Kinematic motion straight from the scenario: people walk their waypoints at their speed with a
// gait whose phase follows the distance walked; the vehicle drives along its heading at its
// speed. sim/ replaces this with MuJoCo for closed-loop runs.
std::unique_ptr<PoseSource> MakeScriptedMotion(const World& world, const core::Scenario& scenario);

}  // namespace tofir::scenes
