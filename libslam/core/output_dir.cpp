#include "core/output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

fs::path absolute_dir(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "out/" -> "out"
  return p;
}

/// Deepest ancestor of `p` that exists (the staging directory goes there, so that moving
/// the files into place is a rename on one file system).
fs::path existing_ancestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  return p.empty() ? fs::current_path() : p;
}

}  // namespace

fs::path OutputDir::lock_path(const fs::path& dir) {
  std::ostringstream name;
  name << "bathyslam-out-" << std::hex << std::hash<std::string>{}(absolute_dir(dir).string())
       << ".lock";
  return fs::temp_directory_path() / name.str();
}

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)), lock_(lock_path(dir_)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError::in_file(dir_.string(), "exists and is not a directory");
  lock_fd_ = ::open(lock_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0) throw InputError::in_file(lock_.string(), "cannot create the lock file");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream in(lock_);
    std::string pid;
    std::getline(in, pid);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw InputError::in_file(
        dir_.string(), "another bathyslam command" + (pid.empty() ? "" : " (pid " + pid + ")") +
                           " is writing to this output directory (lock " + lock_.string() +
                           "); wait for it to finish or choose another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) == 0 && ::write(lock_fd_, pid.data(), pid.size()) < 0) {
  }  // the pid is only for the message
  const fs::path abs = absolute_dir(dir_);
  const fs::path parent = existing_ancestor(abs.parent_path());
  staging_ =
      parent / ("." + abs.filename().string() + ".bathyslam-tmp-" + std::to_string(::getpid()));
  std::string why;
  if (!fs::is_directory(parent, ec)) {
    why = parent.string() + " is not a directory";
  } else {
    fs::remove_all(staging_, ec);
    if (!fs::create_directory(staging_, ec) || ec)
      why = "not writable (" + staging_.string() + ": " + ec.message() + ")";
  }
  if (!why.empty()) {
    fs::remove(lock_, ec);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw InputError::in_file(dir_.string(), "cannot create output directory: " + why);
  }
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) {
    fs::remove(lock_, ec);  // before unlocking: a waiting command then creates a fresh one
    ::close(lock_fd_);
  }
}

void OutputDir::commit() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw InputError::in_file(dir_.string(), "cannot create output directory" +
                                                 (ec ? ": " + ec.message() : std::string()));
  std::vector<std::string> written;
  for (const auto& e : fs::directory_iterator(staging_)) {
    const std::string name = e.path().filename().string();
    fs::rename(e.path(), dir_ / name, ec);
    if (ec)
      throw InputError::in_file((dir_ / name).string(),
                                "cannot move output into place: " + ec.message());
    written.push_back(name);
  }
  for (const std::string& name : stale_)
    if (std::find(written.begin(), written.end(), name) == written.end())
      fs::remove(dir_ / name, ec);
  fs::remove_all(staging_, ec);
  committed_ = true;
}

}  // namespace slam
