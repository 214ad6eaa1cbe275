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
    registry.generators["mine_tunnel"] = [](const core::WorldConfig& c, uint64_t seed, World* w) {
      GenerateMineTunnel(c, seed, w);
    };
    registry.generators["office"] = GenerateOffice;
    registry.generators["primitives"] = GeneratePrimitivesWorld;
  });
  return registry;
}

WorldGenerator FindGenerator(const core::WorldConfig& config) {
  Registry& r = GetRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.generators.find(config.type);
  if (it != r.generators.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& kv : r.generators) names.push_back(kv.first);
  std::string message = "world.type must be one of";
  for (std::size_t i = 0; i < names.size(); ++i) message += (i ? " | " : " ") + names[i];
  message += ", got '" + config.type + "'";
  const std::string nearest = core::NearestWord(config.type, names);
  if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
  throw core::Error(config.where, message);
}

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

World BuildWorld(const core::Scenario& scenario, const MaterialLibrary& materials) {
  World world;
  world.type = scenario.world.type;
  world.seed = scenario.seed;
  world.materials = materials;
  world.air_temperature_K = core::CelsiusToKelvin(scenario.world.air_temperature_c);
  world.rock_temperature_K = core::CelsiusToKelvin(scenario.world.rock_temperature_c);
  FindGenerator(scenario.world)(scenario.world, scenario.seed, &world);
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
