// One schema per sensor parameter set (Drake's Serialize/Visit pattern): each parameter struct
// (ToFParameters, ThermalParameters, StructuredLightParameters) has one list,
//
//   template <typename Schema> static void Describe(Schema* s);
//
// naming every preset key once, with its unit, default, allowed values, meaning and source, and
// the struct member it fills (if any):
//
//   s->Visit(NumberParam("modulation_mhz").Unit("MHz").Default(30).Within(...)
//                .Meaning("...").Source("datasheet"),
//            &ToFParameters::modulation_mhz);
//
// Everything else is made from that list by visitors (sensor_preset.h): the key specs that
// preset reading, scenario overrides and messages use (SensorParameterSpecs), the struct's
// defaults (its constructor), FromPreset, Validate, and the parameter tables of docs/
// (tests/tools/doc_tables.cc). Derived quantities (intrinsics from the field of view) are
// computed in one place after reading, by the preset (sensor_preset.cc).
//
// Member types: double (a number), int (an integer), std::array<double, N> (N numbers),
// std::vector<double> (a non-empty list); text keys map onto an enum or bool through
// TextChoices. A key without a member (e.g. the field of view, or an informational datasheet
// value) is kept in the preset only.
#pragma once

#include <algorithm>
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/config_reader.h"
#include "core/error.h"

namespace tofir::sensors {

// What a preset parameter holds.
enum class ParameterKind { kNumber, kInteger, kText };

// A condition on the whole value beyond the range of each number (e.g. "increasing").
struct ParameterRequirement {
  std::function<bool(const std::vector<double>&)> holds;  // empty: none
  std::string text;                                       // "increasing", for messages and docs
};

// One parameter of a sensor type. The builders below are for the Describe lists.
struct ParameterSpec {
  std::string key;
  ParameterKind kind = ParameterKind::kNumber;
  int arity = 1;                     // numbers per value; 0 = a list of any non-zero length
  core::Range range;                 // for every number
  ParameterRequirement requirement;  // on the whole value (numbers only)
  std::vector<std::string> choices;  // kText: allowed values (empty = any text)
  std::string unit = "-";            // "m", "Hz", "-" ...
  std::string meaning;
  std::string source;                   // where the default comes from (datasheet, paper, estimate)
  std::vector<double> default_numbers;  // kNumber / kInteger
  std::string default_text;             // kText
  bool overridable = true;              // `type` is not: it decides which keys exist

  ParameterSpec& Unit(std::string u) {
    unit = std::move(u);
    return *this;
  }
  ParameterSpec& Within(const core::Range& r) {
    range = r;
    return *this;
  }
  ParameterSpec& Default(double v) {
    default_numbers = {v};
    return *this;
  }
  ParameterSpec& Default(int v) { return Default(static_cast<double>(v)); }  // not a char* 0
  ParameterSpec& Default(std::vector<double> v) {
    default_numbers = std::move(v);
    return *this;
  }
  ParameterSpec& Default(const char* text) {
    default_text = text;
    return *this;
  }
  ParameterSpec& Choices(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
  }
  ParameterSpec& Require(std::function<bool(const std::vector<double>&)> holds, std::string text) {
    requirement = {std::move(holds), std::move(text)};
    return *this;
  }
  // Each number greater than the one before.
  ParameterSpec& Increasing();
  // n x n for an integer n (stratified samples).
  ParameterSpec& SquareNumber();
  ParameterSpec& Meaning(std::string m) {
    meaning = std::move(m);
    return *this;
  }
  ParameterSpec& Source(std::string s) {
    source = std::move(s);
    return *this;
  }
  ParameterSpec& NotOverridable() {
    overridable = false;
    return *this;
  }
};

// A number (arity 1), N numbers, or a list of any non-zero length (arity 0).
ParameterSpec NumberParam(std::string key, int arity = 1);
ParameterSpec IntegerParam(std::string key);
ParameterSpec TextParam(std::string key);

// The text values of an enum or bool member: {{"adaptive", ToFSampling::kAdaptive}, ...}.
template <typename E>
using TextChoices = std::vector<std::pair<std::string, E>>;

// One parameter's value and where it was set (the preset file, or the scenario override).
struct PresetValue {
  std::vector<double> numbers;  // kNumber / kInteger
  std::string text;             // kText
  core::Location where;
};

// Checks a value against its spec: shape (arity, integer), range, requirement, choices. `fail`
// is called with the message ("must be in [8, 16], got 20") and must throw.
void CheckParameterValue(const ParameterSpec& spec, const PresetValue& value,
                         const std::function<void(const std::string&)>& fail);

// The camera keys every preset has, after `type` and `description`, in preset order. Each
// sensor type's Describe lists them all, in this order, with its own defaults and sources (and
// binds max_range_m); their unit, range and meaning are written here once.
//   key            units   meaning
//   width_px       px      image width
//   height_px      px      image height
//   hfov_deg       deg     horizontal field of view (fx = (W/2) / tan(hfov/2))
//   vfov_deg       deg     vertical field of view (fy = (H/2) / tan(vfov/2))
//   distortion     -       OpenCV k1 k2 p1 p2 k3
//   rate_hz        Hz      frame rate
//   time_offset_s  s       start of the first exposure after t = 0
//   max_range_m    m       rays are traced this far; nothing beyond is seen
namespace camera_keys {
ParameterSpec WidthPx();
ParameterSpec HeightPx();
ParameterSpec HfovDeg();
ParameterSpec VfovDeg();
ParameterSpec Distortion();
ParameterSpec RateHz();
ParameterSpec TimeOffsetS();
ParameterSpec MaxRangeM();
}  // namespace camera_keys

namespace schema_internal {

// Struct member <-> the numbers of a value. The specs' shapes are checked against the member
// types once, when SensorParameterSpecs first collects a type (BindingMatches).
inline void ToNumbers(double x, std::vector<double>* v) { *v = {x}; }
inline void ToNumbers(int x, std::vector<double>* v) { *v = {static_cast<double>(x)}; }
inline void ToNumbers(const std::vector<double>& x, std::vector<double>* v) { *v = x; }
template <std::size_t N>
void ToNumbers(const std::array<double, N>& x, std::vector<double>* v) {
  v->assign(x.begin(), x.end());
}

inline void FromNumbers(const std::vector<double>& v, double* x) { *x = v.at(0); }
inline void FromNumbers(const std::vector<double>& v, int* x) { *x = static_cast<int>(v.at(0)); }
inline void FromNumbers(const std::vector<double>& v, std::vector<double>* x) { *x = v; }
template <std::size_t N>
void FromNumbers(const std::vector<double>& v, std::array<double, N>* x) {
  TOFIR_CHECK(v.size() == N);
  std::copy(v.begin(), v.end(), x->begin());
}

inline bool BindingMatches(const ParameterSpec& s, double*) {
  return s.kind == ParameterKind::kNumber && s.arity == 1;
}
inline bool BindingMatches(const ParameterSpec& s, int*) {
  return s.kind == ParameterKind::kInteger && s.arity == 1;
}
inline bool BindingMatches(const ParameterSpec& s, std::vector<double>*) {
  return s.kind == ParameterKind::kNumber && s.arity == 0;
}
template <std::size_t N>
bool BindingMatches(const ParameterSpec& s, std::array<double, N>*) {
  return s.kind == ParameterKind::kNumber && s.arity == static_cast<int>(N);
}

// Collects the specs of a Describe list (for SensorParameterSpecs).
class SpecCollector {
 public:
  void Visit(const ParameterSpec& spec) { Add(spec); }
  template <typename P, typename T>
  void Visit(const ParameterSpec& spec, T P::*) {
    TOFIR_CHECK(BindingMatches(spec, static_cast<T*>(nullptr)));
    Add(spec);
  }
  template <typename P, typename E>
  void Visit(ParameterSpec spec, E P::*, const TextChoices<E>& choices) {
    TOFIR_CHECK(spec.kind == ParameterKind::kText && spec.choices.empty());
    for (const auto& [text, value] : choices) spec.choices.push_back(text);
    Add(spec);
  }
  std::vector<ParameterSpec> specs;

 private:
  void Add(const ParameterSpec& spec);  // checks the default against the spec
};

}  // namespace schema_internal
}  // namespace tofir::sensors
