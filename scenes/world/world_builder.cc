#include "scenes/world/world_builder.h"

#include <map>
#include <mutex>
#include <utility>

#include "core/config_reader.h"
#include "core/error.h"
#include "scenes/actors/person.h"
#include "scenes/actors/scripted_motion.h"
#include "scenes/actors/vehicle.h"
#include "scenes/generators/mine_tunnel.h"
#include "scenes/generators/office.h"
#include "scenes/generators/primitives_world.h"

namespace tofir::scenes {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, WorldGenerator> generators;
};

// The registry, with the built-in generators registered on first use (a function-local static,
// so nothing depends on static initialisation order or on the linker keeping an object file).
Registry& GetRegistry() {
  static Registry registry;
  static std::once_flag builtins;
  std::call_once(builtins, [] {
    registry.generators["mine_tunnel"] = MakeWorldGenerator<MineTunnelConfig>(
        [](const MineTunnelConfig& c, uint64_t seed, World* w) { GenerateMineTunnel(c, seed, w); });
    registry.generators["office"] = MakeWorldGenerator<OfficeConfig>(GenerateOffice);
    registry.generators["primitives"] =
        MakeWorldGenerator<PrimitivesConfig>(GeneratePrimitivesWorld);
  });
  return registry;
}

// The generator of world.type, or core::Error at the type key (the world map without one).
WorldGenerator FindGenerator(const core::WorldConfig& world) {
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.generators.find(world.type);
  if (it != r.generators.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& kv : r.generators) names.push_back(kv.first);
  const std::string message = core::NotOneOfMessage(world.type, names);
  if (world.section && world.section->Has("type")) world.section->FailKey("type", message);
  throw core::Error(world.where, "world.type " + message);
}

bool HasKey(const std::vector<ConfigKey>& schema, const std::string& key) {
  for (const ConfigKey& k : schema) {
    if (k.key == key) return true;
  }
  return false;
}

// Rejects a key of another type's generator (naming that type), then any other unknown key.
void AcceptGeneratorKeys(const core::WorldConfig& world, const WorldGenerator& own) {
  const core::ConfigNode& n = *world.section;
  for (const std::string& key : n.Keys()) {
    for (const std::string& other : WorldGeneratorNames()) {
      if (other == world.type || HasKey(own.schema, key)) continue;
      if (HasKey(WorldGeneratorSchema(other), key)) {
        n.FailKey(key, "is a parameter of world.type " + other + ", not of " + world.type);
      }
    }
  }
  for (const std::string& key : core::CommonWorldKeys()) n.Has(key);
  for (const ConfigKey& k : own.schema) n.Has(k.key);
  n.Finish();
}

// Every program that links the world builder reads generator keys while it loads a scenario.
const bool kWorldSectionReaderInstalled = [] {
  core::SetWorldSectionReader(&ResolveGeneratorConfig);
  return true;
}();

}  // namespace

void RegisterWorldGenerator(const std::string& type, WorldGenerator generator) {
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.generators[type] = std::move(generator);
}

std::vector<std::string> WorldGeneratorNames() {
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& kv : r.generators) names.push_back(kv.first);
  return names;
}

std::vector<ConfigKey> WorldGeneratorSchema(const std::string& type) {
  core::WorldConfig world;
  world.type = type;
  return FindGenerator(world).schema;
}

std::any ReadGeneratorConfig(const core::WorldConfig& world) {
  if (world.generator_config.has_value()) return world.generator_config;
  const WorldGenerator generator = FindGenerator(world);
  if (!world.section) return generator.defaults(world.where);
  AcceptGeneratorKeys(world, generator);
  return generator.read(*world.section);
}

void ResolveGeneratorConfig(core::WorldConfig* world) {
  world->generator_config = ReadGeneratorConfig(*world);
}

void SetGeneratorNumber(const std::string& key, double value, core::WorldConfig* world) {
  ResolveGeneratorConfig(world);
  if (!FindGenerator(*world).set_number(key, value, &world->generator_config)) {
    throw core::Error(world->where,
                      "world." + key + " is not a numeric key of world.type " + world->type);
  }
}

double RockTemperatureC(const core::WorldConfig& world) {
  // Worlds without rock keep the tunnel's default (rock only shows where materials use it).
  if (world.type != "mine_tunnel") return MineTunnelConfig{}.rock_temperature_c;
  return GeneratorConfigAs<MineTunnelConfig>(world).rock_temperature_c;
}

World BuildWorld(const core::Scenario& scenario, const MaterialLibrary& materials) {
  const std::any config = ReadGeneratorConfig(scenario.world);
  World world;
  world.type = scenario.world.type;
  world.seed = scenario.seed;
  world.materials = materials;
  world.air_temperature_K = core::CelsiusToKelvin(scenario.world.air_temperature_c);
  world.rock_temperature_K = core::CelsiusToKelvin(RockTemperatureC(scenario.world));
  FindGenerator(scenario.world).generate(config, scenario.seed, &world);
  AddScenarioActors(scenario, &world);
  return world;
}

void AddScenarioActors(const core::Scenario& scenario, World* out) {
  World& world = *out;
  world.actors.clear();
  world.vehicle_actor = -1;
  world.X_VMount = core::Transform::Identity();
  // Actors in scenario order: people first, then the vehicle.
  const std::size_t n_actors = scenario.people.size() + (scenario.vehicle ? 1 : 0);
  if (kFirstActorInstance + n_actors > 65535) {
    throw core::Error("too many people for the 16-bit instance ids");
  }
  for (std::size_t i = 0; i < scenario.people.size(); ++i) {
    const core::PersonConfig& p = scenario.people[i];
    ParsePersonPose(p.pose, p.where);  // reject unknown poses here, not at the first frame
    Actor actor;
    actor.name = p.name.empty() ? "person" + std::to_string(i) : p.name;
    actor.kind = ActorKind::kPerson;
    actor.instance_id = static_cast<uint16_t>(kFirstActorInstance + i);
    const PersonSpec spec = PersonSpecFromConfig(p);
    actor.parts = MakePersonParts(spec, world.materials);
    for (std::size_t k = 0; k < actor.parts.size(); ++k) {
      if (actor.parts[k].name != "cap_lamp") continue;
      actor.lamps.push_back(CapLampSource(spec.height_m));
      actor.lamp_parts.push_back(static_cast<int>(k));
    }
    actor.person_index = static_cast<int>(i);
    world.actors.push_back(std::move(actor));
  }
  if (scenario.vehicle) {
    const VehicleModel model = MakeVehicle(
        ParseVehicleType(scenario.vehicle->type, scenario.vehicle->where), world.materials);
    Actor actor;
    actor.name = "vehicle";
    actor.kind = ActorKind::kVehicle;
    actor.instance_id = static_cast<uint16_t>(kFirstActorInstance + scenario.people.size());
    actor.parts = model.parts;
    world.vehicle_actor = static_cast<int>(world.actors.size());
    world.X_VMount = model.X_VMount;
    world.actors.push_back(std::move(actor));
  }
}

std::unique_ptr<PoseSource> MakeScriptedMotion(const World& world, const core::Scenario& scenario) {
  return std::make_unique<ScriptedMotion>(world, scenario);
}

}  // namespace tofir::scenes
