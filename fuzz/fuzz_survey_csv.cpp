// libFuzzer entry for the interchange CSV survey loader: the input is split at its first
// form feed into nav.csv and pings.csv (without one, both files get the whole input) and
// read with read_survey_dir(). An InputError is a valid outcome; a crash, a sanitizer
// report or a survey breaking the loader's guarantees is a bug.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/plausibility.hpp"
#include "io/survey_csv.hpp"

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
void put(const std::filesystem::path& p, const char* data, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(n));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir =
      scratch() / ("bathyslam-fuzz-csv-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const char* text = reinterpret_cast<const char*>(data);
  const std::string_view all(text, size);
  const std::size_t ff = all.find('\f');
  if (ff == std::string_view::npos) {
    put(dir / "nav.csv", text, size);
    put(dir / "pings.csv", text, size);
  } else {
    put(dir / "nav.csv", text, ff);
    put(dir / "pings.csv", text + ff + 1, size - ff - 1);
  }
  try {
    const slam::Survey s = slam::read_survey_dir(dir);
    check(s.nav.size() >= 2 && !s.pings.empty());
    for (std::size_t i = 1; i < s.nav.size(); ++i) check(s.nav[i].time > s.nav[i - 1].time);
    for (const slam::NavSample& n : s.nav) check(slam::nav_problem(n) == nullptr);
    for (const slam::Ping& p : s.pings) {
      check(p.time >= s.nav.front().time && p.time <= s.nav.back().time);
      for (const slam::Beam& b : p.beams) check(slam::beam_problem(b) == nullptr);
    }
  } catch (const slam::InputError&) {
  }
  return 0;
}
