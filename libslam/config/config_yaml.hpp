#pragma once
// The one place YAML configuration is read and written. An unknown key or a bad
// value is a ConfigError naming the key ("registration.max_iterations").
#include <filesystem>
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"

namespace slam {

/// Loads `file` (empty path: defaults only), then applies `--set key=value`
/// overrides ("registration.method=icp").
PipelineConfig load_pipeline_config(const std::filesystem::path& file,
                                    const std::vector<std::string>& overrides = {});

/// The fully resolved configuration as YAML (every key, defaults included).
std::string pipeline_config_yaml(const PipelineConfig& config);

/// Every key the loader knows, dotted ("filters.gates.min_range"), in the order read.
/// docs/configuration.md documents exactly these (tests/config).
std::vector<std::string> pipeline_config_keys();

}  // namespace slam
