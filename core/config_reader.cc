#include "core/config_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>

#include "core/input_file.h"
#include "core/message_text.h"
#include "core/yaml_shape.h"

namespace tofir::core {
namespace {

// Words longer than this get no "did you mean" (the edit distance is quadratic in the length).
constexpr std::size_t kMaxSuggestedWordChars = 64;

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return Quoted(node.Scalar());
}

}  // namespace

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string JoinWords(const std::vector<std::string>& words, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += separator;
    out += words[i];
  }
  return out;
}

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? v <= lo : v < lo) return false;
  if (hi_open ? v >= hi : v > hi) return false;
  return true;
}

std::string Range::ToString() const {
  const bool no_lo = lo <= -1e299;
  const bool no_hi = hi >= 1e299;
  if (no_lo && no_hi) return "a finite number";
  if (no_hi) return std::string(lo_open ? "> " : ">= ") + FormatNumber(lo);
  if (no_lo) return std::string(hi_open ? "< " : "<= ") + FormatNumber(hi);
  return std::string(lo_open ? "in (" : "in [") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

struct ConfigNode::Shared {
  std::string file;
  std::map<std::string, std::set<std::string>> known;  // map path -> keys asked for
};

ConfigNode::ConfigNode(std::shared_ptr<Shared> shared, std::unique_ptr<YAML::Node> node,
                       std::string path)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)) {}

ConfigNode::ConfigNode(const ConfigNode& o)
    : shared_(o.shared_), node_(std::make_unique<YAML::Node>(*o.node_)), path_(o.path_) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& o) {
  if (this != &o) {
    shared_ = o.shared_;
    node_ = std::make_unique<YAML::Node>(*o.node_);
    path_ = o.path_;
  }
  return *this;
}

ConfigNode::~ConfigNode() = default;

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& file_name) {
  auto shared = std::make_shared<Shared>();
  shared->file = file_name;
  CheckYamlShape(text, file_name);
  try {
    auto node = std::make_unique<YAML::Node>(YAML::Load(text));
    return ConfigNode(shared, std::move(node), "");
  } catch (const YAML::Exception& e) {
    throw Error(Location{file_name, e.mark.line + 1, e.mark.column + 1},
                "YAML syntax error: " + e.msg);
  }
}

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  return LoadString(ReadInputFile(path), path);
}

bool ConfigNode::IsMap() const { return node_->IsMap(); }
bool ConfigNode::IsSequence() const { return node_->IsSequence(); }
bool ConfigNode::IsScalar() const { return node_->IsScalar(); }
bool ConfigNode::IsNull() const { return !node_->IsDefined() || node_->IsNull(); }
const std::string& ConfigNode::file() const { return shared_->file; }

Location ConfigNode::location() const {
  const YAML::Mark mark = node_->Mark();
  if (mark.is_null()) return Location{shared_->file, 0, 0};
  return Location{shared_->file, mark.line + 1, mark.column + 1};
}

void ConfigNode::Fail(const std::string& message) const {
  throw Error(location(), (path_.empty() ? std::string("document") : path_) + " " + message);
}

void ConfigNode::FailKey(std::string_view key, const std::string& message) const {
  if (node_->IsMap()) {
    for (const auto& kv : *node_) {
      if (kv.first.Scalar() == key) {
        // A key without a value has no useful mark of its own: point at the key.
        const bool no_value = !kv.second.IsDefined() || kv.second.IsNull();
        const YAML::Mark m =
            no_value || kv.second.Mark().is_null() ? kv.first.Mark() : kv.second.Mark();
        throw Error(Location{shared_->file, m.line + 1, m.column + 1},
                    ChildPath(key) + " " + message);
      }
    }
  }
  throw Error(location(), ChildPath(key) + " " + message);
}

// The key is echoed: a key from the input (an unknown one) may be long or hold a line break.
std::string ConfigNode::ChildPath(std::string_view key) const {
  return path_.empty() ? EchoText(key) : path_ + "." + EchoText(key);
}

bool ConfigNode::Has(std::string_view key) const {
  if (!node_->IsMap()) {
    if (IsNull()) return false;
    Fail("must be a map, got " + Describe(*node_));
  }
  shared_->known[path_].insert(std::string(key));
  const YAML::Node child = (*node_)[std::string(key)];
  return child.IsDefined() && !child.IsNull();
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  if (!Has(key)) FailKey(key, "is required");
  auto child = std::make_unique<YAML::Node>((*node_)[std::string(key)]);
  return ConfigNode(shared_, std::move(child), ChildPath(key));
}

std::vector<ConfigNode> ConfigNode::Items() const {
  if (!node_->IsSequence()) Fail("must be a list, got " + Describe(*node_));
  std::vector<ConfigNode> items;
  for (std::size_t i = 0; i < node_->size(); ++i) {
    items.push_back(ConfigNode(shared_, std::make_unique<YAML::Node>((*node_)[i]),
                               path_ + "[" + std::to_string(i) + "]"));
  }
  return items;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_->IsMap()) return keys;
  for (const auto& kv : *node_) keys.push_back(kv.first.Scalar());
  return keys;
}

void ConfigNode::Finish() const {
  if (!node_->IsMap()) return;
  const std::set<std::string>& known = shared_->known[path_];
  std::set<std::string> seen;
  for (const auto& kv : *node_) {
    const std::string key = kv.first.Scalar();
    const YAML::Mark m = kv.first.Mark();
    const Location where{shared_->file, m.line + 1, m.column + 1};
    if (!seen.insert(key).second) throw Error(where, ChildPath(key) + " is given twice");
    if (known.count(key)) continue;
    const std::vector<std::string> candidates(known.begin(), known.end());
    std::string message = ChildPath(key) + " is not a known key";
    const std::string nearest = NearestWord(key, candidates);
    if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
    if (!candidates.empty()) {
      message += "; allowed:";
      for (const auto& c : candidates) message += " " + c;
    }
    throw Error(where, message);
  }
}

namespace {

double ScalarToDouble(const ConfigNode& n, const YAML::Node& y) {
  if (!y.IsScalar()) n.Fail("must be a number, got " + Describe(y));
  const std::string& s = y.Scalar();
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v)) {
    n.Fail("must be a number, got " + Describe(y));
  }
  return v;
}

int64_t ScalarToInt(const ConfigNode& n, const YAML::Node& y) {
  if (!y.IsScalar()) n.Fail("must be an integer, got " + Describe(y));
  const std::string& s = y.Scalar();
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) n.Fail("must be an integer, got " + Describe(y));
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> ScalarsToVector(const ConfigNode& n, const YAML::Node& y) {
  if (!y.IsSequence() || y.size() != N) {
    n.Fail("must be a list of " + std::to_string(N) + " numbers, got " + Describe(y) +
           (y.IsSequence() ? " of " + std::to_string(y.size()) : ""));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = ScalarToDouble(n, y[i]);
  return v;
}

}  // namespace

template <>
double ConfigNode::As<double>() const {
  return ScalarToDouble(*this, *node_);
}
template <>
int64_t ConfigNode::As<int64_t>() const {
  return ScalarToInt(*this, *node_);
}
template <>
int ConfigNode::As<int>() const {
  const int64_t v = ScalarToInt(*this, *node_);
  if (v < INT32_MIN || v > INT32_MAX) Fail("is out of range for an integer");
  return static_cast<int>(v);
}
template <>
uint64_t ConfigNode::As<uint64_t>() const {
  const int64_t v = ScalarToInt(*this, *node_);
  if (v < 0) Fail("must be a non-negative integer, got " + Describe(*node_));
  return static_cast<uint64_t>(v);
}
template <>
bool ConfigNode::As<bool>() const {
  if (node_->IsScalar()) {
    const std::string& s = node_->Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  Fail("must be true or false, got " + Describe(*node_));
}
template <>
std::string ConfigNode::As<std::string>() const {
  if (!node_->IsScalar()) Fail("must be a string, got " + Describe(*node_));
  return node_->Scalar();
}
template <>
Eigen::Vector2d ConfigNode::As<Eigen::Vector2d>() const {
  return ScalarsToVector<2>(*this, *node_);
}
template <>
Eigen::Vector3d ConfigNode::As<Eigen::Vector3d>() const {
  return ScalarsToVector<3>(*this, *node_);
}
template <>
std::vector<double> ConfigNode::As<std::vector<double>>() const {
  std::vector<double> v;
  for (const ConfigNode& item : Items()) v.push_back(item.As<double>());
  return v;
}
template <>
std::vector<std::string> ConfigNode::As<std::vector<std::string>>() const {
  std::vector<std::string> v;
  for (const ConfigNode& item : Items()) v.push_back(item.As<std::string>());
  return v;
}

template <typename T>
T ConfigNode::Get(std::string_view key) const {
  return Child(key).As<T>();
}

template <typename T>
T ConfigNode::Get(std::string_view key, const T& fallback) const {
  return Has(key) ? Child(key).As<T>() : fallback;
}

template <typename T>
std::optional<T> ConfigNode::GetOptional(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key).As<T>();
}

#define TOFIR_INSTANTIATE_GET(T)                                   \
  template T ConfigNode::Get<T>(std::string_view) const;           \
  template T ConfigNode::Get<T>(std::string_view, const T&) const; \
  template std::optional<T> ConfigNode::GetOptional<T>(std::string_view) const;
TOFIR_INSTANTIATE_GET(bool)
TOFIR_INSTANTIATE_GET(int)
TOFIR_INSTANTIATE_GET(int64_t)
TOFIR_INSTANTIATE_GET(uint64_t)
TOFIR_INSTANTIATE_GET(double)
TOFIR_INSTANTIATE_GET(std::string)
TOFIR_INSTANTIATE_GET(Eigen::Vector2d)
TOFIR_INSTANTIATE_GET(Eigen::Vector3d)
TOFIR_INSTANTIATE_GET(std::vector<double>)
TOFIR_INSTANTIATE_GET(std::vector<std::string>)
#undef TOFIR_INSTANTIATE_GET

double ConfigNode::GetDouble(std::string_view key, double fallback, const Range& range) const {
  if (!Has(key)) return fallback;
  const ConfigNode child = Child(key);
  const double v = child.As<double>();
  if (!range.Contains(v)) child.Fail("must be " + range.ToString() + ", got " + FormatNumber(v));
  return v;
}

double ConfigNode::GetDouble(std::string_view key, const Range& range) const {
  const ConfigNode child = Child(key);
  const double v = child.As<double>();
  if (!range.Contains(v)) child.Fail("must be " + range.ToString() + ", got " + FormatNumber(v));
  return v;
}

int ConfigNode::GetInt(std::string_view key, int fallback, int lo, int hi) const {
  if (!Has(key)) return fallback;
  const ConfigNode child = Child(key);
  const int v = child.As<int>();
  if (v < lo || v > hi) {
    child.Fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got " + std::to_string(v));
  }
  return v;
}

Eigen::Vector3d ConfigNode::GetVector3(std::string_view key, const Eigen::Vector3d& fallback,
                                       const Range& range) const {
  if (!Has(key)) return fallback;
  const ConfigNode child = Child(key);
  const Eigen::Vector3d v = child.As<Eigen::Vector3d>();
  for (int i = 0; i < 3; ++i) {
    if (!range.Contains(v[i])) {
      child.Fail("components must be " + range.ToString() + ", got " + FormatNumber(v[i]));
    }
  }
  return v;
}

std::string ConfigNode::GetEnum(std::string_view key, const std::string& fallback,
                                const std::vector<std::string>& allowed) const {
  if (!Has(key)) return fallback;
  const ConfigNode child = Child(key);
  const std::string v = child.As<std::string>();
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return v;
  std::string message = "must be one of";
  for (std::size_t i = 0; i < allowed.size(); ++i) message += (i ? " | " : " ") + allowed[i];
  message += ", got " + Quoted(v);
  const std::string nearest = NearestWord(v, allowed);
  if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
  child.Fail(message);
}

int EditDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps of two adjacent
  // letters each count one ("lenght" -> "length" is one edit).
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string NearestWord(std::string_view word, const std::vector<std::string>& candidates) {
  // The search costs word length x candidate length; no known word is this long.
  if (word.size() > kMaxSuggestedWordChars) return std::string();
  std::string best;
  int best_distance = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Only suggest when the typo is small relative to the word.
  const int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  return best_distance <= limit ? best : std::string();
}

}  // namespace tofir::core
