#include "eval/dataset/dataset_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/math.h"
#include "io/png_io.h"

namespace tofir::eval {
namespace {

using core::ConfigNode;
using core::Range;
using Kind = NumberDistribution::Kind;

// The words the scenario reader accepts (core/scenario.cc), so that every drawn scenario is one
// the reader would accept too.
const std::vector<std::string> kPoses = {"standing",  "walking",     "sitting",
                                         "crouching", "arms_raised", "bending"};
const std::vector<std::string> kClothing = {"overalls", "reflective_vest", "office", "coat"};
const std::vector<std::string> kCarrying = {"none", "tripod", "toolbox"};
const std::vector<std::string> kMediaTypes = {"mist", "dust"};

// The tunnel wall mesh budget of core/scenario.cc (ReadMineTunnel): (length / res) rings of
// (perimeter / res) vertices, two triangles each, at most 20 M.
constexpr double kMaxTunnelTriangles = 2e7;

double TunnelTriangles(const core::WorldConfig& w) {
  const double perimeter_m = 2.0 * (w.width_m + w.height_m);
  return 2.0 * (w.length_m / w.mesh_resolution_m) * (perimeter_m / w.mesh_resolution_m);
}

void AcceptKeys(const ConfigNode& node, const std::vector<std::string>& keys) {
  for (const std::string& key : keys) node.Has(key);
  node.Finish();
}

// Choice weights: as many as values, not negative, not all zero.
std::vector<double> ReadWeights(const ConfigNode& n, std::size_t count) {
  if (!n.Has("weights")) return {};
  const std::vector<double> w = n.Get<std::vector<double>>("weights");
  if (w.size() != count) {
    n.FailKey("weights", "needs one weight per choice (" + std::to_string(count) + "), got " +
                             std::to_string(w.size()));
  }
  double sum = 0;
  for (double x : w) {
    if (!(x >= 0) || !std::isfinite(x)) n.FailKey("weights", "must be finite and >= 0");
    sum += x;
  }
  if (sum <= 0) n.FailKey("weights", "must not all be 0");
  return w;
}

// Index drawn from weights (equal when empty).
std::size_t DrawIndex(core::Rng& rng, std::size_t n, const std::vector<double>& weights) {
  if (weights.empty()) return static_cast<std::size_t>(rng.Below(n));
  double total = 0;
  for (double w : weights) total += w;
  double u = rng.Uniform() * total;
  for (std::size_t i = 0; i < n; ++i) {
    if (u < weights[i]) return i;
    u -= weights[i];
  }
  return n - 1;
}

bool IsInteger(double v) { return std::isfinite(v) && v == std::floor(v); }

// A number distribution at parent[key] whose every draw lies in `range` (integers only when
// `integer`).
NumberDistribution ReadNumber(const ConfigNode& parent, const std::string& key, const Range& range,
                              bool integer = false) {
  const ConfigNode n = parent.Child(key);
  NumberDistribution d;
  if (!n.IsMap()) {
    d = NumberDistribution::Fixed(n.As<double>());
  } else {
    static const std::vector<std::string> kKinds = {"uniform", "log_uniform", "int_uniform",
                                                    "normal", "choice"};
    AcceptKeys(
        n, {"uniform", "log_uniform", "int_uniform", "normal", "choice", "weights", "min", "max"});
    std::vector<std::string> given;
    for (const std::string& k : kKinds) {
      if (n.Has(k)) given.push_back(k);
    }
    if (given.size() != 1) {
      n.Fail(
          "must be a number or a map with exactly one of uniform, log_uniform, int_uniform, "
          "normal, choice");
    }
    const std::string& kind = given[0];
    if (kind == "choice") {
      d.kind = Kind::kChoice;
      d.values = n.Get<std::vector<double>>("choice");
      if (d.values.empty()) n.FailKey("choice", "needs at least one value");
      d.weights = ReadWeights(n, d.values.size());
    } else {
      if (n.Has("weights")) n.FailKey("weights", "is only allowed with choice");
      const std::vector<double> ab = n.Get<std::vector<double>>(kind);
      if (ab.size() != 2) n.FailKey(kind, "must be a list of two numbers");
      d.a = ab[0];
      d.b = ab[1];
      if (kind == "normal") {
        d.kind = Kind::kNormal;
        if (!(d.b >= 0))
          n.FailKey(kind, "needs a standard deviation >= 0, got " + core::FormatNumber(d.b));
        if (!n.Has("min") || !n.Has("max")) {
          n.Fail("normal needs min and max (draws are clamped to [min, max])");
        }
        d.lo = n.Get<double>("min");
        d.hi = n.Get<double>("max");
        if (!(d.lo <= d.hi)) n.FailKey("max", "must be >= min");
      } else {
        if (!(d.a <= d.b)) {
          n.FailKey(kind, "needs [low, high] with low <= high, got [" + core::FormatNumber(d.a) +
                              ", " + core::FormatNumber(d.b) + "]");
        }
        d.kind = kind == "uniform"       ? Kind::kUniform
                 : kind == "log_uniform" ? Kind::kLogUniform
                                         : Kind::kIntUniform;
        if (d.kind == Kind::kLogUniform && !(d.a > 0)) n.FailKey(kind, "needs low > 0");
        if (d.kind == Kind::kIntUniform && (!IsInteger(d.a) || !IsInteger(d.b))) {
          n.FailKey(kind, "needs integer bounds");
        }
      }
      if (kind != "normal" && (n.Has("min") || n.Has("max"))) {
        n.Fail("min and max are only allowed with normal");
      }
    }
  }
  if (integer) {
    const bool ok =
        d.kind == Kind::kIntUniform || (d.kind == Kind::kFixed && IsInteger(d.a)) ||
        (d.kind == Kind::kChoice && std::all_of(d.values.begin(), d.values.end(), IsInteger));
    if (!ok) {
      parent.FailKey(key, "must be an integer, {int_uniform: [a, b]} or a choice of integers");
    }
  }
  if (!range.Contains(d.Min()) || !range.Contains(d.Max())) {
    parent.FailKey(key, "draws must lie " + range.ToString() + ", but they range over [" +
                            core::FormatNumber(d.Min()) + ", " + core::FormatNumber(d.Max()) + "]");
  }
  return d;
}

// A word distribution at parent[key] over `allowed`.
WordDistribution ReadWord(const ConfigNode& parent, const std::string& key,
                          const std::vector<std::string>& allowed) {
  const ConfigNode n = parent.Child(key);
  WordDistribution d;
  ConfigNode values_node = n;
  if (n.IsMap()) {
    AcceptKeys(n, {"choice", "weights"});
    if (!n.Has("choice")) n.Fail("must be a word or {choice: [...], weights: [...]}");
    d.values = n.Get<std::vector<std::string>>("choice");
    if (d.values.empty()) n.FailKey("choice", "needs at least one value");
    d.weights = ReadWeights(n, d.values.size());
    values_node = n.Child("choice");
  } else {
    d.values = {n.As<std::string>()};
  }
  for (const std::string& v : d.values) {
    if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) continue;
    std::string message = "'" + v + "' is not one of";
    for (std::size_t i = 0; i < allowed.size(); ++i) message += (i ? " | " : " ") + allowed[i];
    const std::string nearest = core::NearestWord(v, allowed);
    if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
    values_node.Fail(message);
  }
  return d;
}

// The world keys a spec may draw per world seed, with the range the scenario reader allows.
struct WorldKey {
  const char* name;
  const char* world_type;  // nullptr: every type
  Range range;
  bool integer;
};
const std::vector<WorldKey> kWorldKeys = {
    {"length_m", "mine_tunnel", Range::Closed(10, 2000), false},
    {"width_m", "mine_tunnel", Range::Closed(2, 20), false},
    {"height_m", "mine_tunnel", Range::Closed(2, 10), false},
    {"roughness_m", "mine_tunnel", Range::Closed(0, 0.5), false},
    {"support_spacing_m", "mine_tunnel", Range::Closed(0, 1e6), false},
    {"lamp_spacing_m", "mine_tunnel", Range::Closed(0, 1e6), false},
    {"cubby_spacing_m", "mine_tunnel", Range::Closed(0, 1e6), false},
    {"muck_piles", "mine_tunnel", Range::Closed(0, 100), true},
    {"parked_machines", "mine_tunnel", Range::Closed(0, 20), true},
    {"desks", "office", Range::Closed(0, 200), true},
};

void SetWorldKey(const std::string& key, double v, core::WorldConfig* w) {
  if (key == "length_m") w->length_m = v;
  if (key == "width_m") w->width_m = v;
  if (key == "height_m") w->height_m = v;
  if (key == "roughness_m") w->roughness_m = v;
  if (key == "support_spacing_m") w->support_spacing_m = v;
  if (key == "lamp_spacing_m") w->lamp_spacing_m = v;
  if (key == "cubby_spacing_m") w->cubby_spacing_m = v;
  if (key == "muck_piles") w->muck_piles = static_cast<int>(v);
  if (key == "parked_machines") w->parked_machines = static_cast<int>(v);
  if (key == "desks") w->desks = static_cast<int>(v);
}

void ReadWorldSection(const ConfigNode& n, DatasetSpec* spec) {
  std::vector<std::string> keys = {"air_temperature_c", "rock_temperature_c"};
  for (const WorldKey& k : kWorldKeys) keys.push_back(k.name);
  AcceptKeys(n, keys);
  if (n.Has("air_temperature_c")) {
    spec->air_temperature_c = ReadNumber(n, "air_temperature_c", Range::Closed(-50, 60));
  }
  if (n.Has("rock_temperature_c")) {
    spec->rock_temperature_c = ReadNumber(n, "rock_temperature_c", Range::Closed(-50, 100));
  }
  for (const WorldKey& k : kWorldKeys) {
    if (!n.Has(k.name)) continue;
    if (k.world_type != nullptr && spec->base.world.type != k.world_type) {
      n.FailKey(k.name, std::string("is a ") + k.world_type + " key but the base world is '" +
                            spec->base.world.type + "'");
    }
    const NumberDistribution d = ReadNumber(n, k.name, k.range, k.integer);
    // Spacings: 0 turns the feature off, anything else must be at least 1 m (as in scenarios).
    if (std::string(k.name).find("spacing") != std::string::npos && d.Min() < 1 &&
        !(d.kind == Kind::kFixed && d.a == 0)) {
      n.FailKey(k.name, "draws must be >= 1 m (a fixed 0 turns the feature off)");
    }
    spec->world.emplace_back(k.name, d);
  }
  // The scenario reader's wall mesh budget, at the largest tunnel the distributions can draw.
  if (spec->base.world.type == "mine_tunnel") {
    core::WorldConfig largest = spec->base.world;
    std::string drawn;  // the first drawn size key, named in the error
    for (const auto& [key, d] : spec->world) {
      if (key != "length_m" && key != "width_m" && key != "height_m") continue;
      SetWorldKey(key, d.Max(), &largest);
      if (drawn.empty()) drawn = key;
    }
    const double triangles = TunnelTriangles(largest);
    if (!drawn.empty() && triangles > kMaxTunnelTriangles) {
      n.FailKey(drawn, "draws up to a " + core::FormatNumber(largest.length_m) + " x " +
                           core::FormatNumber(largest.width_m) + " x " +
                           core::FormatNumber(largest.height_m) + " m tunnel, about " +
                           core::FormatNumber(std::round(triangles / 1e6)) +
                           " M wall triangles at the base's mesh_resolution_m of " +
                           core::FormatNumber(largest.mesh_resolution_m) +
                           " m; at most 20 M are allowed (lower the maximum or use a coarser "
                           "resolution in the base scenario)");
    }
  }
}

PeopleSpec ReadPeopleSection(const ConfigNode& n) {
  AcceptKeys(n, {"count", "ahead_m", "lateral_m", "heading_deg", "height_m", "speed_mps",
                 "gait_time_s", "pose", "clothing", "carrying", "hard_hat_probability"});
  PeopleSpec p;
  if (n.Has("count")) p.count = ReadNumber(n, "count", Range::Closed(0, 50), true);
  if (n.Has("ahead_m")) p.ahead_m = ReadNumber(n, "ahead_m", Range::Closed(-1000, 1000));
  if (n.Has("lateral_m")) p.lateral_m = ReadNumber(n, "lateral_m", Range::Closed(-1000, 1000));
  if (n.Has("heading_deg")) p.heading_deg = ReadNumber(n, "heading_deg", Range::Closed(-360, 360));
  if (n.Has("height_m")) p.height_m = ReadNumber(n, "height_m", Range::Closed(1.0, 2.3));
  if (n.Has("speed_mps")) p.speed_mps = ReadNumber(n, "speed_mps", Range{0, 10, true, false});
  if (n.Has("gait_time_s")) p.gait_time_s = ReadNumber(n, "gait_time_s", Range::Closed(0, 1000));
  if (n.Has("pose")) p.pose = ReadWord(n, "pose", kPoses);
  if (n.Has("clothing")) p.clothing = ReadWord(n, "clothing", kClothing);
  if (n.Has("carrying")) p.carrying = ReadWord(n, "carrying", kCarrying);
  p.hard_hat_probability =
      n.GetDouble("hard_hat_probability", p.hard_hat_probability, Range::Closed(0, 1));
  return p;
}

MediaSpec ReadMediaSection(const ConfigNode& n) {
  AcceptKeys(n, {"probability", "type", "visibility_m", "local_probability", "ahead_m", "height_m",
                 "radius_m"});
  MediaSpec m;
  m.probability = n.GetDouble("probability", 1.0, Range::Closed(0, 1));
  if (n.Has("type")) m.type = ReadWord(n, "type", kMediaTypes);
  if (n.Has("visibility_m")) m.visibility_m = ReadNumber(n, "visibility_m", Range::Positive());
  m.local_probability = n.GetDouble("local_probability", 0.0, Range::Closed(0, 1));
  if (n.Has("ahead_m")) m.ahead_m = ReadNumber(n, "ahead_m", Range::Closed(-1000, 1000));
  if (n.Has("height_m")) m.height_m = ReadNumber(n, "height_m", Range::Closed(-100, 100));
  if (n.Has("radius_m")) m.radius_m = ReadNumber(n, "radius_m", Range::Positive());
  return m;
}

// The rig's floor position and viewing yaw at time t from the scenario alone: the scripted
// vehicle drives straight along its heading (scenes/actors/scripted_motion.h).
void RigAt(const core::Scenario& s, double t, core::Vec2* p_W, double* yaw_rad) {
  const core::Vec2 rig_xy(s.rig.pose_m.x(), s.rig.pose_m.y());
  const double rig_yaw = core::DegToRad(s.rig.rpy_deg.z());
  if (s.rig.mount == "vehicle" && s.vehicle) {
    const double h = core::DegToRad(s.vehicle->heading_deg);
    const core::Vec2 dir(std::cos(h), std::sin(h)), left(-std::sin(h), std::cos(h));
    const core::Vec2 vehicle =
        core::Vec2(s.vehicle->start_m.x(), s.vehicle->start_m.y()) + s.vehicle->speed_mps * t * dir;
    *p_W = vehicle + rig_xy.x() * dir + rig_xy.y() * left;
    *yaw_rad = h + rig_yaw;
  } else {
    *p_W = rig_xy;
    *yaw_rad = rig_yaw;
  }
}

// Stream keys of the per-frame draws: (seed, kDataset, frame, tag[, person]).
constexpr uint64_t kDatasetStream = static_cast<uint64_t>(core::Stream::kDataset);
constexpr uint64_t kTagWorldSeed = 0x73656564ull;      // "seed"
constexpr uint64_t kTagAir = 0x616972ull;              // "air"
constexpr uint64_t kTagRock = 0x726f636bull;           // "rock"
constexpr uint64_t kTagTime = 0x74696d65ull;           // "time"
constexpr uint64_t kTagVehicle = 0x76656869636c65ull;  // "vehicle"
constexpr uint64_t kTagPeople = 0x70656f706c65ull;     // "people" (the count)
constexpr uint64_t kTagPerson = 0x706572736f6eull;     // "person" (one per person)
constexpr uint64_t kTagMedia = 0x6d65646961ull;        // "media"
constexpr uint64_t kTagWorld = 0x776f726c64ull;        // "world" (per world seed, not per frame)

// A world key's name as a stream key (64-bit FNV-1a).
uint64_t NameKey(const std::string& name) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

double WrapDeg(double deg) {
  deg = std::fmod(deg + 180.0, 360.0);
  if (deg < 0) deg += 360.0;
  return deg - 180.0;
}

}  // namespace

double NumberDistribution::Draw(core::Rng& rng) const {
  switch (kind) {
    case Kind::kFixed:
      return a;
    case Kind::kUniform:
      return rng.Uniform(a, b);
    case Kind::kLogUniform:
      return std::exp(rng.Uniform(std::log(a), std::log(b)));
    case Kind::kIntUniform:
      return a + static_cast<double>(rng.Below(static_cast<uint64_t>(b - a) + 1));
    case Kind::kNormal:
      return std::clamp(a + b * rng.Normal(), lo, hi);
    case Kind::kChoice:
      return values[DrawIndex(rng, values.size(), weights)];
  }
  return a;
}

double NumberDistribution::Min() const {
  if (kind == Kind::kNormal) return lo;
  if (kind == Kind::kChoice) return *std::min_element(values.begin(), values.end());
  return a;
}

double NumberDistribution::Max() const {
  if (kind == Kind::kNormal) return hi;
  if (kind == Kind::kChoice) return *std::max_element(values.begin(), values.end());
  return kind == Kind::kFixed ? a : b;
}

std::string WordDistribution::Draw(core::Rng& rng) const {
  return values[DrawIndex(rng, values.size(), weights)];
}

DatasetSpec ReadDatasetSpec(const ConfigNode& root, const std::string& text) {
  DatasetSpec spec;
  spec.source = root.file();
  spec.source_text = text;
  // Keys() rather than Has(): asking would make `base` a known key of a plain scenario.
  const std::vector<std::string> keys = root.IsMap() ? root.Keys() : std::vector<std::string>{};
  if (std::find(keys.begin(), keys.end(), "base") == keys.end()) {
    // A plain scenario: its frames follow its own time line.
    spec.base = core::ReadScenario(root);
    spec.seed = spec.base.seed;
    spec.world_seeds = {spec.base.seed};
    return spec;
  }
  spec.is_spec = true;
  AcceptKeys(root,
             {"base", "seed", "world_seeds", "time_s", "world", "vehicle", "people", "media"});

  // The base scenario: a file next to the spec, or inline.
  const ConfigNode base = root.Child("base");
  if (base.IsMap()) {
    spec.base = core::ReadScenario(base);
  } else {
    const std::string name = base.As<std::string>();
    std::filesystem::path path(name);
    if (path.is_relative()) path = std::filesystem::path(root.file()).parent_path() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      root.FailKey("base", "names '" + path.string() + "', which is not a readable file");
    }
    spec.base_file = path.lexically_normal().string();
    spec.base_text = io::ReadFileText(spec.base_file);
    spec.base = core::LoadScenarioString(spec.base_text, spec.base_file);
  }
  spec.seed = root.Get<uint64_t>("seed", 1);

  // World variants: a list of seeds, or {first, count}.
  if (root.Has("world_seeds")) {
    const ConfigNode ws = root.Child("world_seeds");
    if (ws.IsMap()) {
      AcceptKeys(ws, {"first", "count"});
      const uint64_t first = ws.Get<uint64_t>("first", 1);
      const int count = ws.GetInt("count", 1, 1, 100000);
      for (int i = 0; i < count; ++i) spec.world_seeds.push_back(first + i);
    } else {
      for (const ConfigNode& item : ws.Items()) spec.world_seeds.push_back(item.As<uint64_t>());
      if (spec.world_seeds.empty()) root.FailKey("world_seeds", "needs at least one seed");
    }
  } else {
    spec.world_seeds = {spec.base.seed};
  }

  if (root.Has("time_s")) {
    spec.time_s = ReadNumber(root, "time_s", Range::Closed(0, spec.base.duration_s));
  }
  if (root.Has("world")) ReadWorldSection(root.Child("world"), &spec);
  if (root.Has("vehicle")) {
    const ConfigNode v = root.Child("vehicle");
    AcceptKeys(v, {"speed_mps"});
    if (!spec.base.vehicle) root.FailKey("vehicle", "needs a base scenario with a vehicle");
    if (v.Has("speed_mps")) {
      spec.vehicle_speed_mps = ReadNumber(v, "speed_mps", Range::Closed(0, 30));
    }
  }
  if (root.Has("people")) spec.people = ReadPeopleSection(root.Child("people"));
  if (root.Has("media")) spec.media = ReadMediaSection(root.Child("media"));
  return spec;
}

DatasetSpec LoadDatasetSpec(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::Error(core::Location{path, 0, 0}, "no such scenario or dataset spec file");
  }
  const std::string text = io::ReadFileText(path);
  return ReadDatasetSpec(ConfigNode::LoadString(text, path), text);
}

core::Scenario WorldVariant(const DatasetSpec& spec, uint64_t world_seed) {
  core::Scenario s = spec.base;
  s.seed = world_seed;
  // Keyed by the world seed alone: the same world seed gives the same world in every spec that
  // draws the same keys (held-out world seeds stay held out).
  // Each key from its own stream (world seed, "world", key name), so adding or removing one key
  // leaves the others' draws unchanged.
  for (const auto& [key, d] : spec.world) {
    core::Rng rng(core::HashKey({world_seed, kDatasetStream, kTagWorld, NameKey(key)}));
    SetWorldKey(key, d.Draw(rng), &s.world);
  }
  return s;
}

void CheckWorldVariant(const DatasetSpec& spec, uint64_t world_seed) {
  if (!spec.is_spec) return;
  const core::Scenario s = WorldVariant(spec, world_seed);
  if (s.world.type != "mine_tunnel") return;
  const double triangles = TunnelTriangles(s.world);
  if (triangles > kMaxTunnelTriangles) {
    throw core::Error(core::Location{spec.source, 0, 0},
                      "world seed " + std::to_string(world_seed) + " draws a " +
                          core::FormatNumber(s.world.length_m) + " x " +
                          core::FormatNumber(s.world.width_m) + " x " +
                          core::FormatNumber(s.world.height_m) + " m tunnel, about " +
                          core::FormatNumber(std::round(triangles / 1e6)) +
                          " M wall triangles; at most 20 M are allowed");
  }
}

FrameDraw DrawFrame(const DatasetSpec& spec, int64_t index, double frame_rate_hz) {
  FrameDraw f;
  f.index = index;
  if (!spec.is_spec) {
    f.time_s = static_cast<double>(index) / frame_rate_hz;
    f.world_seed = spec.base.seed;
    f.scenario = spec.base;
    return f;
  }

  // Each section draws from its own stream, keyed by (seed, frame, section) — and each person
  // from its own (seed, frame, person, i) — so adding, removing or changing one section (or one
  // distribution inside it) leaves every other section's draws unchanged.
  const uint64_t k = static_cast<uint64_t>(index);
  auto section = [&](uint64_t tag) {
    return core::Rng(core::HashKey({spec.seed, kDatasetStream, k, tag}));
  };
  core::Rng seed_rng = section(kTagWorldSeed);
  f.world_seed = spec.world_seeds[seed_rng.Below(spec.world_seeds.size())];
  f.scenario = WorldVariant(spec, f.world_seed);
  core::Scenario& s = f.scenario;
  const core::Location where{spec.source, 0, 0};
  if (spec.air_temperature_c) {
    core::Rng rng = section(kTagAir);
    s.world.air_temperature_c = spec.air_temperature_c->Draw(rng);
  }
  if (spec.rock_temperature_c) {
    core::Rng rng = section(kTagRock);
    s.world.rock_temperature_c = spec.rock_temperature_c->Draw(rng);
  }
  {
    core::Rng rng = section(kTagTime);
    f.time_s = spec.time_s.Draw(rng);
  }
  if (spec.vehicle_speed_mps) {
    core::Rng rng = section(kTagVehicle);
    s.vehicle->speed_mps = spec.vehicle_speed_mps->Draw(rng);
  }

  core::Vec2 rig_W;
  double yaw = 0;
  RigAt(s, f.time_s, &rig_W, &yaw);
  const core::Vec2 forward(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));

  if (spec.people) {
    const PeopleSpec& ps = *spec.people;
    s.people.clear();
    core::Rng count_rng = section(kTagPeople);
    const int count = static_cast<int>(ps.count.Draw(count_rng));
    for (int i = 0; i < count; ++i) {
      core::Rng rng(
          core::HashKey({spec.seed, kDatasetStream, k, kTagPerson, static_cast<uint64_t>(i)}));
      core::PersonConfig p;
      p.name = "person" + std::to_string(i);
      p.where = where;
      const core::Vec2 at = rig_W + ps.ahead_m.Draw(rng) * forward + ps.lateral_m.Draw(rng) * left;
      p.heading_deg = WrapDeg(core::RadToDeg(yaw) + ps.heading_deg.Draw(rng));
      p.height_m = ps.height_m.Draw(rng);
      p.pose = ps.pose.Draw(rng);
      p.clothing = ps.clothing.Draw(rng);
      p.carrying = ps.carrying.Draw(rng);
      p.hard_hat = rng.Uniform() < ps.hard_hat_probability;
      const double walk_speed = ps.speed_mps.Draw(rng);
      const double gait_s = ps.gait_time_s.Draw(rng);
      p.start_m = core::Vec3(at.x(), at.y(), 0);
      if (p.pose == "walking") {
        // Walking along the heading: started early enough to be at `at` at the frame time, so
        // that the gait phase varies from person to person.
        const double h = core::DegToRad(p.heading_deg);
        const core::Vec2 dir(std::cos(h), std::sin(h));
        p.speed_mps = walk_speed;
        p.start_time_s = std::max(0.0, f.time_s - gait_s);
        const core::Vec2 start = at - walk_speed * (f.time_s - p.start_time_s) * dir;
        const core::Vec2 goal = at + 100.0 * dir;
        p.start_m = core::Vec3(start.x(), start.y(), 0);
        p.waypoints_m = {core::Vec3(goal.x(), goal.y(), 0)};
      }
      s.people.push_back(p);
    }
  }

  if (spec.media) {
    const MediaSpec& ms = *spec.media;
    core::Rng rng = section(kTagMedia);
    const bool present = rng.Uniform() < ms.probability;
    core::MediumConfig m;
    m.where = where;
    m.type = ms.type.Draw(rng);
    m.visibility_m = ms.visibility_m.Draw(rng);
    const bool local = rng.Uniform() < ms.local_probability;
    const core::Vec2 c = rig_W + ms.ahead_m.Draw(rng) * forward;
    const double height = ms.height_m.Draw(rng);
    const double radius = ms.radius_m.Draw(rng);
    if (local) {
      m.center_m = core::Vec3(c.x(), c.y(), height);
      m.radius_m = radius;
    }
    s.media.clear();
    if (present) s.media.push_back(m);
  }
  return f;
}

}  // namespace tofir::eval
