#pragma once
// Where the real multibeam sample files are: $BATHYSLAM_DATA/mbes, else the compile-time
// BATHYSLAM_DATA_DIR/mbes. Tests skip loudly (GTEST_SKIP with the path) when it is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace io_vendor_test {

inline std::filesystem::path mbes_dir() {
  const char* env = std::getenv("BATHYSLAM_DATA");
  return std::filesystem::path(env && *env ? env : BATHYSLAM_DATA_DIR) / "mbes";
}

/// Full path of a sample file, or "" (and a loud skip message) if it is missing.
inline std::filesystem::path sample(const std::string& rel) {
  const auto p = mbes_dir() / rel;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

#define REQUIRE_SAMPLE(var, rel)                                                           \
  const std::filesystem::path var = io_vendor_test::sample(rel);                           \
  if (!var.empty()) {                                                                      \
  } else                                                                                   \
    GTEST_SKIP() << "SKIPPED: sample data missing: " << (io_vendor_test::mbes_dir() / rel) \
                 << " (set BATHYSLAM_DATA to the shared data folder)"

inline std::vector<std::uint8_t> slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void spit(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

/// A fresh temporary directory, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("bathyslam_io_vendor_" + std::to_string(::getpid()) + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// `bathyslam ARGS` with stderr merged into the output, and its exit status.
struct CliResult {
  int status;
  std::string out;
};
inline CliResult run_cli(const std::string& args) {
  const std::string cmd = std::string(BATHYSLAM_BIN) + " " + args + " 2>&1";
  CliResult r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace io_vendor_test
