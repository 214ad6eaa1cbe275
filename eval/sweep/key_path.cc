#include "eval/sweep/key_path.h"

#include <yaml-cpp/yaml.h>

#include <cctype>

#include "core/error.h"

namespace tofir::eval {
namespace {

bool IsKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

[[noreturn]] void BadPath(const std::string& path, const std::string& why) {
  throw core::Error("'" + path + "' is not a key path (" + why +
                    "; e.g. vehicle.speed_mps or media[0].visibility_m)");
}

// "media[0]", "vehicle.speed_mps": the path up to and including step `count - 1`.
std::string Prefix(const std::vector<KeyPathStep>& steps, std::size_t count) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) {
    if (steps[i].IsIndex()) {
      text += "[" + std::to_string(steps[i].index) + "]";
    } else {
      text += (i ? "." : "") + steps[i].key;
    }
  }
  return text;
}

std::string Kind(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "a value ('" + node.Scalar() + "')";
}

YAML::Node ParseValue(const std::string& value) {
  if (value.empty()) throw core::Error("the value is empty");
  try {
    return YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw core::Error("the value '" + value + "' is not YAML: " + e.msg);
  }
}

}  // namespace

std::vector<KeyPathStep> ParseKeyPath(const std::string& path) {
  std::vector<KeyPathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = path.substr(i + 1, close == std::string::npos ? 0 : close - i - 1);
      if (steps.empty()) BadPath(path, "it starts with an index");
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
        BadPath(path, "an index must be [N] with N a whole number");
      }
      KeyPathStep step;
      step.index = std::stoul(digits);
      steps.push_back(step);
      i = close + 1;
      continue;
    }
    if (!steps.empty()) {
      if (path[i] != '.') BadPath(path, "expected '.' or '[' after " + Prefix(steps, steps.size()));
      ++i;
    }
    const std::size_t start = i;
    while (i < path.size() && IsKeyChar(path[i])) ++i;
    if (i == start) BadPath(path, "a key is empty or has a character other than a-z, 0-9, _ and -");
    steps.push_back(KeyPathStep{path.substr(start, i - start), 0});
  }
  if (steps.empty()) BadPath(path, "it is empty");
  return steps;
}

YamlDocument::YamlDocument(const std::string& text, const std::string& file_name) {
  try {
    root_ = std::make_unique<YAML::Node>(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw core::Error(core::Location{file_name, e.mark.line + 1, e.mark.column + 1},
                      "YAML syntax error: " + e.msg);
  }
  if (root_->IsNull()) *root_ = YAML::Node(YAML::NodeType::Map);
  if (!root_->IsMap()) throw core::Error(core::Location{file_name, 1, 1}, "must be a YAML map");
}

YamlDocument::YamlDocument(const YamlDocument& other)
    : root_(std::make_unique<YAML::Node>(YAML::Clone(*other.root_))) {}

YamlDocument& YamlDocument::operator=(const YamlDocument& other) {
  if (this != &other) root_ = std::make_unique<YAML::Node>(YAML::Clone(*other.root_));
  return *this;
}

YamlDocument::~YamlDocument() = default;

void YamlDocument::Set(const std::string& path, const std::string& value) {
  const std::vector<KeyPathStep> steps = ParseKeyPath(path);
  const YAML::Node new_value = ParseValue(value);
  // Walk a copy to the parent of the last step, so that an error leaves the document as it was.
  // YAML::Node::reset rebinds `node` (operator= would overwrite the node it refers to).
  auto work = std::make_unique<YAML::Node>(YAML::Clone(*root_));
  YAML::Node node;
  node.reset(*work);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const KeyPathStep& step = steps[i];
    const bool last = i + 1 == steps.size();
    const std::string here = Prefix(steps, i);
    if (step.IsIndex()) {
      if (!node.IsSequence()) {
        throw core::Error(here + " is " + Kind(node) + ", not a list: no " + Prefix(steps, i + 1));
      }
      if (step.index >= node.size()) {
        throw core::Error(here + " has " + std::to_string(node.size()) + " item" +
                          (node.size() == 1 ? "" : "s") + ": no " + Prefix(steps, i + 1));
      }
      if (last) {
        node[step.index] = new_value;
        break;
      }
      YAML::Node child = node[step.index];
      node.reset(child);
      continue;
    }
    if (!node.IsMap()) {
      throw core::Error(here + " is " + Kind(node) + ", not a map: no " + Prefix(steps, i + 1));
    }
    if (last) {
      node[step.key] = new_value;
      break;
    }
    const YAML::Node& existing = static_cast<const YAML::Node&>(node)[step.key];
    if (!existing.IsDefined() || existing.IsNull()) {
      // Only maps are created: a list item cannot be named into existence.
      if (steps[i + 1].IsIndex()) {
        throw core::Error(Prefix(steps, i + 1) + " is not in the scenario: " +
                          Prefix(steps, i + 2) + " needs a list there");
      }
      node[step.key] = YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node child = node[step.key];
    node.reset(child);
  }
  root_ = std::move(work);
}

std::string YamlDocument::Emit() const {
  YAML::Emitter out;
  out << *root_;
  return std::string(out.c_str()) + "\n";
}

}  // namespace tofir::eval
