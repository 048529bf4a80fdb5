// libFuzzer entry for the YAML configuration: the input is loaded as a configuration file
// (and, if it is one line, also applied as a --set override). An InputError or ConfigError
// is a valid outcome; a crash, a sanitizer report, another exception or an accepted
// configuration outside the documented ranges is a bug.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/config_yaml.hpp"
#include "core/error.hpp"

namespace {
/// tmpfs when there is one: one input is a few file writes and reads.
std::filesystem::path scratch() {
  std::error_code ec;
  return std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                       : std::filesystem::temp_directory_path();
}
void check(bool ok) {
  if (!ok) std::abort();
}
void check_config(const slam::PipelineConfig& c) {
  check(c.num_threads >= 1 && c.num_threads <= slam::kMaxThreads);
  check(c.registration.max_iterations >= 1 && std::isfinite(c.registration.voxel_size));
  check(c.output.dem_cell_size > 0 && std::isfinite(c.output.dem_cell_size));
  // The resolved configuration reads back.
  const std::filesystem::path again =
      scratch() / ("bathyslam-fuzz-yaml-again-" + std::to_string(::getpid()));
  std::ofstream(again) << slam::pipeline_config_yaml(c);
  (void)slam::load_pipeline_config(again);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      scratch() / ("bathyslam-fuzz-yaml-" + std::to_string(::getpid()));
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    check_config(slam::load_pipeline_config(file));
  } catch (const slam::InputError&) {
  } catch (const slam::ConfigError&) {
  }
  if (text.find('\n') == std::string::npos) {
    try {
      check_config(slam::load_pipeline_config({}, {text}));
    } catch (const slam::InputError&) {
    } catch (const slam::ConfigError&) {
    }
  }
  return 0;
}
