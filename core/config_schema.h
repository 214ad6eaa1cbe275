// One field list per config struct (Drake's Serialize/Visit): the world generators' configs
// (scenes/generators/) and the closed loop's detector, tracker and safety settings (detector/,
// loop/). A config struct names each of its keys once, in `template <class V> void Visit(V* v)`,
// with its unit, range and meaning; every use of that list is a visitor:
//
//   visitor            | what it does with the list
//   ConfigKeyReader    | reads the keys from a scenario section (core::Error at file:line:col)
//   ConfigRangeChecker | the first key out of its range in a config set in code
//   ConfigSchemaWriter | the key table docs/scenario.md shows (unit, default, allowed, meaning)
//   ConfigNumberSetter | sets one numeric key by name (a dataset spec's drawn world)
//
// The list's calls: Number (a real in a range), Spacing (0 = none, else >= 1 m), Integer,
// Flag, Word (one of a few names) and Custom (a key with its own reader: a vector with
// per-component ranges, a list of objects).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/math.h"

namespace tofir::core {

// One key of a generator config, as the docs table it.
struct ConfigKey {
  std::string key;
  std::string unit;           // "m", "°C" or "—"
  std::string default_value;  // as written in a file
  std::string allowed;        // "[10, 2000]", "0 (none) or ≥ 1", "integer [0, 100]", ...
  std::string meaning;
  // Numeric keys (Number, Spacing, Integer): what a drawn value must satisfy.
  bool numeric = false;
  Range range;
  bool integer = false;
  bool spacing = false;  // 0 turns the feature off, anything else must be >= 1
};

ConfigKey MakeConfigKey(const std::string& key, const std::string& unit,
                        const std::string& default_value, const std::string& allowed,
                        const std::string& meaning);

// A key whose value breaks a rule, and the message ("must be in [2, 20], got 25").
struct ConfigProblem {
  std::string key;
  std::string message;
};

// "[lo, hi]" with typographic minus signs, as the docs tables write ranges.
std::string RangeText(const Range& range);
// "[16, 10, 3]".
std::string VectorText(const Vec3& v);

// Reads every key of the list from a section whose keys were already accepted.
class ConfigKeyReader {
 public:
  explicit ConfigKeyReader(const ConfigNode& node) : node_(node) {}
  void Number(const char* key, double* value, const char*, const Range& range, const char*) {
    *value = node_.GetDouble(key, *value, range);
  }
  void Spacing(const char* key, double* value, const char*) {
    const double v = node_.GetDouble(key, *value, Range::NonNegative());
    if (v != 0.0 && v < 1.0) {
      node_.FailKey(key, "must be 0 (none) or >= 1, got " + FormatNumber(v));
    }
    *value = v;
  }
  void Integer(const char* key, int* value, int lo, int hi, const char*) {
    *value = node_.GetInt(key, *value, lo, hi);
  }
  void Flag(const char* key, bool* value, const char*) { *value = node_.Get<bool>(key, *value); }
  void Word(const char* key, std::string* value, const std::vector<std::string>& names,
            const char*) {
    *value = node_.GetEnum(key, *value, names);
  }
  template <typename T, typename Read>
  void Custom(const char* key, T* value, Read read, const char*, const std::string&, const char*,
              const char*) {
    read(node_, key, value);
  }

 private:
  const ConfigNode& node_;
};

// Finds the first key outside its range (Custom keys are checked by their generator).
class ConfigRangeChecker {
 public:
  void Number(const char* key, const double* value, const char*, const Range& range, const char*) {
    if (!range.Contains(*value)) {
      Report(key, "must be " + range.ToString() + ", got " + FormatNumber(*value));
    }
  }
  void Spacing(const char* key, const double* value, const char*) {
    if (!(*value == 0 || *value >= 1)) {
      Report(key, "must be 0 (none) or >= 1, got " + FormatNumber(*value));
    }
  }
  void Integer(const char* key, const int* value, int lo, int hi, const char*) {
    if (*value < lo || *value > hi) {
      Report(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + std::to_string(*value));
    }
  }
  void Flag(const char*, const bool*, const char*) {}
  void Word(const char* key, const std::string* value, const std::vector<std::string>& names,
            const char*);
  template <typename T, typename Read>
  void Custom(const char*, const T*, Read, const char*, const std::string&, const char*,
              const char*) {}

  const std::optional<ConfigProblem>& problem() const { return problem_; }

 private:
  void Report(const char* key, const std::string& message) {
    if (!problem_) problem_ = ConfigProblem{key, message};
  }
  std::optional<ConfigProblem> problem_;
};

// Lists the keys with their defaults (visit a default-constructed config).
class ConfigSchemaWriter {
 public:
  void Number(const char* key, const double* value, const char* unit, const Range& range,
              const char* meaning);
  void Spacing(const char* key, const double* value, const char* meaning);
  void Integer(const char* key, const int* value, int lo, int hi, const char* meaning);
  void Flag(const char* key, const bool* value, const char* meaning);
  void Word(const char* key, const std::string* value, const std::vector<std::string>& names,
            const char* meaning);
  template <typename T, typename Read>
  void Custom(const char* key, const T*, Read, const char* unit, const std::string& default_value,
              const char* allowed, const char* meaning) {
    keys_.push_back(MakeConfigKey(key, unit, default_value, allowed, meaning));
  }

  const std::vector<ConfigKey>& keys() const { return keys_; }

 private:
  std::vector<ConfigKey> keys_;
};

// Sets the numeric key `key` (an Integer key takes the value's integer part).
class ConfigNumberSetter {
 public:
  ConfigNumberSetter(const std::string& key, double value) : key_(key), value_(value) {}
  void Number(const char* key, double* value, const char*, const Range&, const char*) {
    if (key_ == key) *value = value_, found_ = true;
  }
  void Spacing(const char* key, double* value, const char*) {
    if (key_ == key) *value = value_, found_ = true;
  }
  void Integer(const char* key, int* value, int, int, const char*) {
    if (key_ == key) *value = static_cast<int>(value_), found_ = true;
  }
  void Flag(const char*, bool*, const char*) {}
  void Word(const char*, std::string*, const std::vector<std::string>&, const char*) {}
  template <typename T, typename Read>
  void Custom(const char*, T*, Read, const char*, const std::string&, const char*, const char*) {}

  bool found() const { return found_; }

 private:
  std::string key_;
  double value_;
  bool found_ = false;
};

// The schema of a config type: its keys with the defaults of a default-constructed Config.
template <typename Config>
std::vector<ConfigKey> ConfigSchema() {
  Config config;
  ConfigSchemaWriter writer;
  config.Visit(&writer);
  return writer.keys();
}

// The first broken rule of a config set in code: a key out of its range, then the config's own
// rules across keys (Config::CrossKeyProblem).
template <typename Config>
std::optional<ConfigProblem> FirstConfigProblem(const Config& config) {
  ConfigRangeChecker checker;
  Config copy = config;  // Visit takes mutable fields; the checker only reads them
  copy.Visit(&checker);
  if (checker.problem()) return checker.problem();
  return config.CrossKeyProblem();
}

// core::Error at config.where naming <section>.<key> when the config breaks a rule.
template <typename Config>
void ValidateConfigOrThrow(const Config& config, const std::string& section) {
  if (const std::optional<ConfigProblem> p = FirstConfigProblem(config)) {
    throw Error(config.where, section + "." + p->key + " " + p->message);
  }
}

// Reads a config from the section `node` (its keys already accepted): every key of the
// list, then the rules across keys, reported at the key they name.
template <typename Config>
Config ReadConfig(const ConfigNode& node) {
  Config config;
  config.where = node.location();
  ConfigKeyReader reader(node);
  config.Visit(&reader);
  if (const std::optional<ConfigProblem> p = config.CrossKeyProblem()) {
    node.FailKey(p->key, p->message);
  }
  return config;
}

}  // namespace tofir::core
