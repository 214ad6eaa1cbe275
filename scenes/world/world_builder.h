// Builds the World a scenario describes, through a string-keyed registry of generators
// (mine_tunnel, office, primitives), then adds the scenario's people and vehicle as actors.
//
// Each generator owns its config (scenes/generators/<name>.h): a struct whose keys are listed
// once (scenes/world/generator_config.h), read from the scenario's world section here — core
// reads only `type` and `air_temperature_c` and keeps the section — so a bad key is still a
// core::Error at file:line:col with the key path, the allowed range and the nearest key.
// docs/scenario.md "Adding a world generator" says how to add one.
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenes/world/generator_config.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// A registered generator: its config's schema, reader, numeric-key setter and generation. The
// config travels type-erased (std::any) between them.
struct WorldGenerator {
  std::vector<ConfigKey> schema;
  // Reads and validates the generator's keys of a world section (its keys already accepted).
  std::function<std::any(const core::ConfigNode& section)> read;
  // A config of defaults, for a world written without a section.
  std::function<std::any(const core::Location& where)> defaults;
  // Sets a numeric key; false when the config has no such key.
  std::function<bool(const std::string& key, double value, std::any* config)> set_number;
  std::function<void(const std::any& config, uint64_t seed, World* world)> generate;
};

// A WorldGenerator for a config type with Visit/CrossKeyProblem (scenes/world/generator_config.h)
// and its generation function.
template <typename Config>
WorldGenerator MakeWorldGenerator(std::function<void(const Config&, uint64_t, World*)> generate) {
  WorldGenerator g;
  g.schema = ConfigSchema<Config>();
  g.read = [](const core::ConfigNode& section) { return std::any(ReadConfig<Config>(section)); };
  g.defaults = [](const core::Location& where) {
    Config config;
    config.where = where;
    return std::any(config);
  };
  g.set_number = [](const std::string& key, double value, std::any* config) {
    ConfigNumberSetter setter(key, value);
    std::any_cast<Config&>(*config).Visit(&setter);
    return setter.found();
  };
  g.generate = [generate](const std::any& config, uint64_t seed, World* world) {
    generate(std::any_cast<const Config&>(config), seed, world);
  };
  return g;
}

void RegisterWorldGenerator(const std::string& type, WorldGenerator generator);
std::vector<std::string> WorldGeneratorNames();
// The keys of a registered generator's config; core::Error for an unknown type.
std::vector<ConfigKey> WorldGeneratorSchema(const std::string& type);

// The generator config of a world: the one set in code (world.generator_config), else read and
// validated from world.section (the generator's defaults without a section). core::Error at
// file:line:col for an unknown type, a key of another type's generator, an unknown key or a
// value out of range.
std::any ReadGeneratorConfig(const core::WorldConfig& world);
// Reads the world's generator config and keeps it in world->generator_config (a no-op when set).
void ResolveGeneratorConfig(core::WorldConfig* world);
// The world's config as its type: GeneratorConfigAs<MineTunnelConfig>(scenario.world).
template <typename Config>
Config GeneratorConfigAs(const core::WorldConfig& world) {
  return std::any_cast<Config>(ReadGeneratorConfig(world));
}
// Sets a numeric key of the world's generator config (resolving it first); core::Error when the
// generator has no such numeric key.
void SetGeneratorNumber(const std::string& key, double value, core::WorldConfig* world);
// The rock temperature of the world in Celsius: a mine tunnel's rock_temperature_c, else its
// default (24).
double RockTemperatureC(const core::WorldConfig& world);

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
