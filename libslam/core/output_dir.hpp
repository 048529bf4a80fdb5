#pragma once
// A command's --out directory, written all or nothing and by one command at a time.
// Files are written into a staging directory beside --out and moved in by commit(); a
// command that fails leaves --out as it was (not even created). A lock file keyed by the
// directory's absolute path refuses a second command writing to the same --out.
#include <filesystem>
#include <string>
#include <vector>

namespace slam {

class OutputDir {
 public:
  /// Takes the lock (InputError naming the directory and the holder's pid if another
  /// bathyslam holds it), creates the staging directory and proves it writable.
  /// Throws InputError if `dir` exists and is not a directory.
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();  ///< removes the staging directory unless committed; releases the lock
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// Where to write; its files are moved into dir() by commit().
  const std::filesystem::path& staging() const { return staging_; }
  /// Removes dir()/name at commit (a stale file the command owns) unless it was written.
  void remove_on_commit(const std::string& name) { stale_.push_back(name); }
  /// Creates dir() if needed and moves every staged file in (replacing files of the same
  /// name). Throws InputError naming the file that could not be moved.
  void commit();

  /// The lock file used for `dir` (tests).
  static std::filesystem::path lock_path(const std::filesystem::path& dir);

 private:
  std::filesystem::path dir_, staging_, lock_;
  int lock_fd_ = -1;
  bool committed_ = false;
  std::vector<std::string> stale_;
};

}  // namespace slam
