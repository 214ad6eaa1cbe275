// The world generators' configs use core's config schema (core/config_schema.h): each
// generator's config struct has a Visit list; errors name the key as `world.<key>`.
#pragma once

#include "core/config_schema.h"

namespace tofir::scenes {

using core::ConfigKey;
using core::ConfigKeyReader;
using core::ConfigNumberSetter;
using core::ConfigProblem;
using core::ConfigRangeChecker;
using core::ConfigSchema;
using core::ConfigSchemaWriter;
using core::FirstConfigProblem;
using core::MakeConfigKey;
using core::RangeText;
using core::ReadConfig;
using core::VectorText;

// core::Error at config.where naming world.<key> when the generator config breaks a rule.
template <typename Config>
void ValidateConfigOrThrow(const Config& config) {
  core::ValidateConfigOrThrow(config, "world");
}

}  // namespace tofir::scenes
