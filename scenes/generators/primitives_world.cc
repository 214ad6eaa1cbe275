#include "scenes/generators/primitives_world.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/message_text.h"
#include "core/scenario.h"

namespace tofir::scenes {
namespace {

std::string ObjectName(const PrimitiveObjectConfig& object, std::size_t index) {
  return object.name.empty() ? "object" + std::to_string(index) : object.name;
}

[[noreturn]] void Fail(const PrimitiveObjectConfig& object, std::size_t index,
                       const std::string& message) {
  throw core::Error(object.where, "world.objects[" + std::to_string(index) + "] (" +
                                      ObjectName(object, index) + "): " + message);
}

void CheckObject(const PrimitiveObjectConfig& object, std::size_t index) {
  const core::Vec3& s = object.size_m;
  auto positive = [&](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) {
      Fail(object, index, std::string("size_m ") + what + " must be > 0, got " + std::to_string(v));
    }
  };
  if (object.shape == "box") {
    positive(s.x(), "x");
    positive(s.y(), "y");
    positive(s.z(), "z");
  } else if (object.shape == "plane") {
    positive(s.x(), "x");
    positive(s.y(), "y");
  } else if (object.shape == "sphere") {
    positive(s.x(), "x (diameter)");
  } else if (object.shape == "capsule") {
    positive(s.x(), "x (diameter)");
    positive(s.z(), "z (length)");
    if (s.z() < s.x()) {
      Fail(object, index,
           "a capsule's length size_m.z (" + std::to_string(s.z()) +
               ") must be at least its diameter size_m.x (" + std::to_string(s.x()) + ")");
    }
  } else {
    Fail(object, index,
         "shape must be one of box | plane | sphere | capsule, got '" + object.shape + "'");
  }
}

const core::Range kUnit = core::Range::Closed(0, 1);
const core::Range kAngleDeg = core::Range::Closed(-360, 360);
// Fixed surface temperatures in Celsius up to hot objects such as engines and exhausts.
const core::Range kObjectTemperatureC = core::Range::Closed(-50, 200);

PrimitiveObjectConfig ReadObject(const core::ConfigNode& n, std::size_t index) {
  for (const char* key : {"name", "shape", "size_m", "pose_m", "rpy_deg", "material",
                          "reflectance_nir", "emissivity", "temperature_c"}) {
    n.Has(key);
  }
  n.Finish();
  PrimitiveObjectConfig o;
  o.where = n.location();
  o.name =
      n.Has("name") ? core::ReadIdentifier(n, "name", "name") : "object" + std::to_string(index);
  if (!n.Has("shape")) n.FailKey("shape", "is required (box | plane | sphere | capsule)");
  o.shape = n.GetEnum("shape", "", {"box", "plane", "sphere", "capsule"});
  if (n.Has("size_m")) {
    const core::ConfigNode size = n.Child("size_m");
    const core::Vec3 s = n.GetVector3("size_m", o.size_m, core::Range::NonNegative());
    // Which extents a shape uses, and so which must be positive.
    bool ok = true;
    std::string need;
    if (o.shape == "box") {
      ok = s.x() > 0 && s.y() > 0 && s.z() > 0;
      need = "all three extents > 0";
    } else if (o.shape == "plane") {
      ok = s.x() > 0 && s.y() > 0;
      need = "x and y extents > 0";
    } else if (o.shape == "sphere") {
      ok = s.x() > 0;
      need = "a diameter (first component) > 0";
    } else {
      ok = s.x() > 0 && s.z() >= s.x();
      need = "a diameter (first component) > 0 and a total length (third) >= the diameter";
    }
    if (!ok) size.Fail("of a " + o.shape + " needs " + need);
    o.size_m = s;
  }
  o.pose_m = n.GetVector3("pose_m", o.pose_m, core::CoordinateRange());
  o.rpy_deg = n.GetVector3("rpy_deg", o.rpy_deg, kAngleDeg);
  if (n.Has("material")) o.material = core::ReadIdentifier(n, "material", "material name");
  if (n.Has("reflectance_nir")) o.reflectance_nir = n.GetDouble("reflectance_nir", kUnit);
  if (n.Has("emissivity")) o.emissivity = n.GetDouble("emissivity", kUnit);
  if (n.Has("temperature_c")) o.temperature_c = n.GetDouble("temperature_c", kObjectTemperatureC);
  return o;
}

}  // namespace

void ReadPrimitiveObjects(const core::ConfigNode& parent, const char* key,
                          std::vector<PrimitiveObjectConfig>* objects) {
  const std::string need = "must list at least one object for world.type primitives";
  if (!parent.Has(key)) parent.FailKey(key, need);
  const std::vector<core::ConfigNode> items =
      core::ItemsWithin(parent, key, core::kMaxPrimitiveObjects, "objects");
  if (items.empty()) parent.FailKey(key, need);
  std::set<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    objects->push_back(ReadObject(items[i], i));
    if (!names.insert(objects->back().name).second) {
      items[i].FailKey("name", "'" + objects->back().name + "' is used by an earlier object");
    }
  }
}

TriangleMesh MakePrimitiveMesh(const PrimitiveObjectConfig& object) {
  const core::Vec3& s = object.size_m;
  TriangleMesh mesh;
  if (object.shape == "box") {
    mesh = MakeBox(s);
  } else if (object.shape == "plane") {
    mesh = MakePlane(s.x(), s.y());
  } else if (object.shape == "sphere") {
    mesh = MakeSphere(0.5 * s.x(), 64, 32);
  } else if (object.shape == "capsule") {
    mesh = MakeCapsule(0.5 * s.x(), s.z() - s.x(), 48, 12);
  } else {
    throw core::Error(object.where, "unknown shape '" + object.shape + "'");
  }
  mesh.Transform(core::MakeTransform(object.pose_m, object.rpy_deg));
  return mesh;
}

void GeneratePrimitivesWorld(const PrimitivesConfig& config, uint64_t /*seed*/, World* world) {
  if (config.objects.size() > 999) {
    throw core::Error(config.where, "world.objects holds " + std::to_string(config.objects.size()) +
                                        " objects; at most 999 fit the static instance ids");
  }
  for (std::size_t i = 0; i < config.objects.size(); ++i) {
    const PrimitiveObjectConfig& object = config.objects[i];
    CheckObject(object, i);
    const std::string name = ObjectName(object, i);
    int material = world->materials.Find(object.material);
    if (material < 0) {
      std::string message = "unknown material " + core::Quoted(object.material);
      std::vector<std::string> names;
      for (const Material& m : world->materials.all()) names.push_back(m.name);
      const std::string nearest = core::NearestWord(object.material, names);
      if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
      message += "; known:";
      for (const auto& n : names) message += " " + n;
      Fail(object, i, message);
    }
    // Overrides make a material of this object's own.
    if (object.reflectance_nir || object.emissivity || object.temperature_c) {
      Material derived = world->materials[material];
      derived.name = object.material + "#" + name;
      if (object.reflectance_nir) {
        if (!(*object.reflectance_nir >= 0 && *object.reflectance_nir <= 1)) {
          Fail(object, i, "reflectance_nir must be in [0, 1]");
        }
        derived.reflectance_nir = *object.reflectance_nir;
      }
      if (object.emissivity) {
        if (!(*object.emissivity >= 0 && *object.emissivity <= 1)) {
          Fail(object, i, "emissivity must be in [0, 1]");
        }
        derived.emissivity = *object.emissivity;
      }
      if (object.temperature_c) {
        derived.temperature_source = TemperatureSource::kFixed;
        derived.temperature_K = core::CelsiusToKelvin(*object.temperature_c);
        derived.offset_K = 0;
      }
      if (world->materials.Find(derived.name) >= 0) {
        Fail(object, i,
             "two objects are named '" + name +
                 "' with overrides of the same material; give them distinct names");
      }
      material = world->materials.Add(derived);
    }
    StaticObject s;
    s.name = name;
    s.mesh = MakePrimitiveMesh(object);
    s.material = material;
    s.instance_id = static_cast<uint16_t>(i + 1);
    world->statics.push_back(std::move(s));
  }
}

}  // namespace tofir::scenes
