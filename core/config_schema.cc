#include "core/config_schema.h"

#include "core/scenario.h"

namespace tofir::core {
namespace {

// A number as the docs write it: FormatNumber with a typographic minus.
std::string DocNumber(double v) {
  const std::string s = FormatNumber(v);
  return s[0] == '-' ? "−" + s.substr(1) : s;
}

std::string Quoted(const std::string& s) { return "`" + s + "`"; }

}  // namespace

ConfigKey MakeConfigKey(const std::string& key, const std::string& unit,
                        const std::string& default_value, const std::string& allowed,
                        const std::string& meaning) {
  ConfigKey k;
  k.key = key;
  k.unit = unit;
  k.default_value = default_value;
  k.allowed = allowed;
  k.meaning = meaning;
  return k;
}

std::string RangeText(const Range& range) {
  return std::string(range.lo_open ? "(" : "[") + DocNumber(range.lo) + ", " + DocNumber(range.hi) +
         (range.hi_open ? ")" : "]");
}

std::string VectorText(const Vec3& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
}

void ConfigRangeChecker::Word(const char* key, const std::string* value,
                              const std::vector<std::string>& names, const char*) {
  for (const std::string& name : names) {
    if (name == *value) return;
  }
  Report(key, NotOneOfMessage(*value, names));
}

void ConfigSchemaWriter::Number(const char* key, const double* value, const char* unit,
                                const Range& range, const char* meaning) {
  ConfigKey k = MakeConfigKey(key, unit, Quoted(FormatNumber(*value)), RangeText(range), meaning);
  k.numeric = true;
  k.range = range;
  keys_.push_back(k);
}

void ConfigSchemaWriter::Spacing(const char* key, const double* value, const char* meaning) {
  ConfigKey k = MakeConfigKey(key, "m", Quoted(FormatNumber(*value)), "0 (none) or ≥ 1", meaning);
  k.numeric = true;
  k.range = Range::NonNegative();
  k.spacing = true;
  keys_.push_back(k);
}

void ConfigSchemaWriter::Integer(const char* key, const int* value, int lo, int hi,
                                 const char* meaning) {
  ConfigKey k =
      MakeConfigKey(key, "—", Quoted(std::to_string(*value)),
                    "integer [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", meaning);
  k.numeric = true;
  k.range = Range::Closed(lo, hi);
  k.integer = true;
  keys_.push_back(k);
}

void ConfigSchemaWriter::Flag(const char* key, const bool* value, const char* meaning) {
  keys_.push_back(MakeConfigKey(key, "—", Quoted(*value ? "true" : "false"), "boolean", meaning));
}

void ConfigSchemaWriter::Word(const char* key, const std::string* value,
                              const std::vector<std::string>& names, const char* meaning) {
  std::string allowed;
  for (std::size_t i = 0; i < names.size(); ++i) allowed += (i ? " \\| " : "") + Quoted(names[i]);
  keys_.push_back(MakeConfigKey(key, "—", Quoted(*value), allowed, meaning));
}

}  // namespace tofir::core
