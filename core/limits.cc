#include "core/limits.h"

#include <cstdio>

namespace tofir::core {

std::vector<ConfigNode> ItemsWithin(const ConfigNode& parent, std::string_view key,
                                    int64_t max_items, const std::string& what) {
  std::vector<ConfigNode> items = parent.Child(key).Items();
  if (static_cast<int64_t>(items.size()) > max_items) {
    parent.FailKey(key, "lists " + std::to_string(items.size()) + " " + what +
                            ", more than the limit of " + std::to_string(max_items) +
                            " (docs/scenario.md \"Limits\")");
  }
  return items;
}

std::string BytesText(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024 && u < 5) {
    bytes /= 1024;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof(text), u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

}  // namespace tofir::core
