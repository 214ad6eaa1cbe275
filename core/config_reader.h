// Strict YAML reading (STYLE.md "Configs"). A ConfigNode wraps one YAML node together with the
// file it came from and its key path ("rig.sensors[0].pose_m"). Every key a reader asks for —
// present or not — becomes a known key of its map; Finish() then rejects any key that was never
// asked for, suggesting the nearest known one. All errors are core::Error with file:line:col.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace YAML {
class Node;
}

namespace tofir::core {

// A closed or open interval for numeric keys; printed in errors as "[lo, hi]" or "(lo, hi)".
struct Range {
  double lo = -1e300;
  double hi = 1e300;
  bool lo_open = false;
  bool hi_open = false;

  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range Positive() { return {0.0, 1e300, true, false}; }
  static Range NonNegative() { return {0.0, 1e300, false, false}; }
  static Range Any() { return {}; }
  bool Contains(double v) const;
  std::string ToString() const;
};

class ConfigNode {
 public:
  // Parses a file or a string; YAML syntax errors become core::Error with the location.
  static ConfigNode LoadFile(const std::string& path);
  static ConfigNode LoadString(const std::string& text, const std::string& file_name);

  ConfigNode(const ConfigNode&);
  ConfigNode& operator=(const ConfigNode&);
  ~ConfigNode();

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  bool IsNull() const;

  // Map access. Has() marks the key as known.
  bool Has(std::string_view key) const;
  // The child at key; an error when missing.
  ConfigNode Child(std::string_view key) const;
  // Sequence items (an error when this is not a sequence).
  std::vector<ConfigNode> Items() const;
  // Keys present in this map, in file order.
  std::vector<std::string> Keys() const;

  // Typed scalar reads. Supported T: bool, int, int64_t, uint64_t, double, std::string,
  // Eigen::Vector2d, Eigen::Vector3d, std::vector<double>, std::vector<std::string>.
  template <typename T>
  T As() const;
  template <typename T>
  T Get(std::string_view key) const;  // required
  template <typename T>
  T Get(std::string_view key, const T& fallback) const;
  template <typename T>
  std::optional<T> GetOptional(std::string_view key) const;

  // Numeric reads with a range check (vectors are checked component-wise).
  double GetDouble(std::string_view key, double fallback, const Range& range) const;
  double GetDouble(std::string_view key, const Range& range) const;  // required
  int GetInt(std::string_view key, int fallback, int lo, int hi) const;
  Eigen::Vector3d GetVector3(std::string_view key, const Eigen::Vector3d& fallback,
                             const Range& range = Range::Any()) const;
  // A string that must be one of `allowed`.
  std::string GetEnum(std::string_view key, const std::string& fallback,
                      const std::vector<std::string>& allowed) const;

  // Rejects keys of this map that no reader asked for. Call after reading a map.
  void Finish() const;

  // Where this node is and what it is called; used in messages.
  Location location() const;
  const std::string& path() const { return path_; }
  const std::string& file() const;
  [[noreturn]] void Fail(const std::string& message) const;
  // The location and path of a child key (the key itself when present, else this map).
  [[noreturn]] void FailKey(std::string_view key, const std::string& message) const;

 private:
  struct Shared;
  ConfigNode(std::shared_ptr<Shared> shared, std::unique_ptr<YAML::Node> node, std::string path);
  std::string ChildPath(std::string_view key) const;

  std::shared_ptr<Shared> shared_;  // file name and document, kept alive for all nodes
  std::unique_ptr<YAML::Node> node_;
  std::string path_;  // key path; also names this map's known-key set in shared_
};

// A number as messages show it (the shortest of iostream's default format: 0.1, 1e+06).
std::string FormatNumber(double v);
// The words with `separator` between them ("a | b | c").
std::string JoinWords(const std::vector<std::string>& words, std::string_view separator);

// Levenshtein distance, and the candidate nearest to `word` (empty when none is close).
int EditDistance(std::string_view a, std::string_view b);
std::string NearestWord(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace tofir::core
