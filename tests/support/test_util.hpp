#pragma once
// Helpers shared by the test binaries: temporary directories, running the CLI,
// locating the real sample data.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace slam_test {

/// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("bathyslam-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CommandResult {
  int exit_code = 0;
  std::string output;  ///< stdout and stderr together
};

/// The bathyslam binary under test: $BATHYSLAM_BIN when set (e.g. an older build, to see
/// which tests fail on it), else the one built with the tests.
inline std::string bathyslam_bin() {
  if (const char* env = std::getenv("BATHYSLAM_BIN"); env && *env) return env;
  return BATHYSLAM_BIN;
}

/// Runs the bathyslam binary with `args` (a shell-quoted string).
inline CommandResult run_bathyslam(const std::string& args) {
  TempDir tmp;
  const std::string cmd =
      bathyslam_bin() + " " + args + " > " + (tmp / "out.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.output = read_file(tmp / "out.txt");
  return r;
}

/// ../shared/data, or $BATHYSLAM_DATA when set.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("BATHYSLAM_DATA")) return env;
  return BATHYSLAM_DATA_DIR;
}

}  // namespace slam_test
