// Scenario keys addressed by path (`tofir sweep --set`, docs/sweep.md "Key paths"): map keys
// joined by '.', sequence items by [i] — `vehicle.speed_mps`, `media[0].visibility_m`,
// `people[0].clothing`, `detector.pipeline`, `rig.sensors[1].rate_hz`.
//
// Setting a path replaces the YAML node there by a value. A missing map key is created, with
// maps for the missing keys on the way (`detector.pipeline` on a scenario without a detector
// section), and the scenario reader then rejects a key it does not know, as it would in the
// file. Nothing else is created: an index past the end of a list, an index into a map, a key
// under a list or a value are errors.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace tofir::eval {

struct KeyPathStep {
  std::string key;  // a map key; empty for a list index
  std::size_t index = 0;
  bool IsIndex() const { return key.empty(); }
};

// The steps of a path; core::Error saying what is wrong with it when it is not one.
std::vector<KeyPathStep> ParseKeyPath(const std::string& path);

// A YAML document whose nodes can be replaced by path: a scenario and the copies a sweep runs.
class YamlDocument {
 public:
  // core::Error at file:line:col for a YAML syntax error, or when the top is not a map.
  YamlDocument(const std::string& text, const std::string& file_name);
  YamlDocument(const YamlDocument& other);  // a deep copy
  YamlDocument& operator=(const YamlDocument& other);
  ~YamlDocument();

  // Replaces the node at `path` by `value`, read as YAML (a scalar, [..] or {..}); core::Error
  // naming the part of the path that is not there.
  void Set(const std::string& path, const std::string& value);
  // The document as YAML text (comments are not kept).
  std::string Emit() const;

 private:
  std::unique_ptr<YAML::Node> root_;
};

}  // namespace tofir::eval
