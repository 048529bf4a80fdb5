// libFuzzer entry for the pings.bin reader (io/pings_bin.hpp): the input is written as a
// file and read with read_pings_bin(). An InputError is a valid outcome; a crash, a
// sanitizer report or pings breaking the reader's guarantees is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/pings_bin.hpp"
#include "io/plausibility.hpp"

namespace {
std::filesystem::path scratch() {
  std::error_code ec;
  return std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                       : std::filesystem::temp_directory_path();
}
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      scratch() / ("bathyslam-fuzz-pings-" + std::to_string(::getpid()) + ".bin");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const std::vector<slam::Ping> pings = slam::read_pings_bin(file);
    check(!pings.empty());
    for (std::size_t i = 0; i < pings.size(); ++i) {
      if (i > 0) check(pings[i].id > pings[i - 1].id && pings[i].time >= pings[i - 1].time);
      for (const slam::Beam& b : pings[i].beams) check(slam::beam_problem(b) == nullptr);
    }
  } catch (const slam::InputError&) {
  }
  return 0;
}
