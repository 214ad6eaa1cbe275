#include "app/cli_common.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "core/message_text.h"
#include "core/threading.h"

namespace tofir::app {

void AddScenarioArgument(CLI::App* command, std::string* scenario) {
  command
      ->add_option("SCENARIO", *scenario,
                   "scenario YAML file (default: the built-in default mine scenario, "
                   "assets/scenarios/mine_default.yaml)")
      ->check(kNonEmptyPath);
}

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "worker threads (default: all cores)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 1024));
}

void AddQualityOption(CLI::App* command, sensors::RenderQuality* quality) {
  command
      ->add_option_function<std::string>(
          "--quality",
          [quality](const std::string& name) { *quality = sensors::ParseRenderQuality(name); },
          "how hard the sensors sample their pixels: draft (one ray per pixel, per ToF bucket, "
          "no adaptive refinement), standard (each preset's sampling; the default) or reference "
          "(brute force, every pixel's full footprint); docs/sensors.md")
      ->check(CLI::IsMember({"draft", "standard", "reference"}));
}

const CLI::Validator kNonEmptyPath(
    [](std::string& text) -> std::string {
      return text.empty() ? "must be a path, got an empty one" : "";
    },
    "PATH");

const CLI::Validator kTime(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double t = std::strtod(text.c_str(), &end);
      // The longest scenario lasts 86400 s (core/scenario.cc duration_s); later times would
      // only move the vehicle and people far off (and, at 1e18 s, beyond finite rays).
      if (end == text.c_str() || *end != '\0' || !std::isfinite(t) || t < 0 || t > 86400) {
        return "must be a time in seconds in [0, 86400], got '" + text + "'";
      }
      return "";
    },
    "TIME_S >= 0");

int ThreadCount(int threads) { return threads > 0 ? threads : core::HardwareThreads(); }

void MakeParentFolder(const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(file).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw core::Error(core::Location{file, 0, 0}, "cannot create folder: " + ec.message());
}

namespace {

// Whether `text` is a whole decimal number in [0, 2^64 - 1]: digits only (no sign, spaces or
// 0x) without a leading 0 (C reads "010" as octal).
bool IsWholeDecimal(const std::string& text) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const bool leading_zero = text.size() > 1 && text[0] == '0';
  return digits && !leading_zero &&
         (text.size() < 20 || (text.size() == 20 && text <= "18446744073709551615"));
}

// `text` as a whole decimal number in [lo, hi] (hi < 10^18).
bool ParseCount(const std::string& text, int64_t lo, int64_t hi, int64_t* value) {
  if (!IsWholeDecimal(text) || text.size() > 18) return false;
  *value = std::stoll(text);  // at most 18 digits: fits
  return *value >= lo && *value <= hi;
}

}  // namespace

void ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  int64_t i = -1, n = 0;
  // N at most kMaxShards: more shards than a dataset's most frames would leave shards empty, and
  // a larger N was taken modulo 2^32 (--shard 0/4294967297 ran as 0/1).
  if (slash == std::string::npos || !ParseCount(text.substr(slash + 1), 1, kMaxShards, &n) ||
      !ParseCount(text.substr(0, slash), 0, n - 1, &i)) {
    throw core::Error("--shard must be i/N with 0 <= i < N <= " + std::to_string(kMaxShards) +
                      " (e.g. 0/4), got " + core::Quoted(text));
  }
  *index = static_cast<int>(i);
  *count = static_cast<int>(n);
}

const CLI::Validator kWholeNumber(
    [](std::string& text) -> std::string {
      // CLI11 alone reads "-1" into an unsigned option as 2^64 - 1, "010" as octal 8, "0x10" as
      // 16, and saturates on overflow.
      if (!IsWholeDecimal(text)) {
        return "must be a whole decimal number (digits only, no sign or leading 0, at most "
               "18446744073709551615), got " +
               core::Quoted(text);
      }
      return "";
    },
    "N");

}  // namespace tofir::app
