#pragma once
// Progress of the long stages (reading, submaps and filters, pair registration,
// optimisation, evaluation). The library only counts; the program chooses once where it
// goes (set_progress_style): nowhere (the default, so library users and tests see
// nothing), one updating line on a terminal (counts, rate, time left), or plain lines
// every few seconds when stderr is a file or a pipe. Process-wide because stderr is.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace slam {

enum class ProgressStyle {
  none,      ///< print nothing
  terminal,  ///< one line, redrawn in place (at most 10 times a second)
  lines,     ///< a plain line every 5 s and one when the stage ends
};

void set_progress_style(ProgressStyle style);
ProgressStyle progress_style();
/// terminal if stderr is a terminal, else lines; none when `quiet`.
ProgressStyle progress_style_for_stderr(bool quiet);

/// Prints a message line to stderr without garbling a progress line being shown.
void progress_message(const std::string& line);

/// One stage's counter. Thread-safe advance(); the destructor prints the closing line.
class Progress {
 public:
  /// `total` 0: unknown (no time left shown). `unit` names what is counted ("pairs").
  Progress(std::string stage, std::size_t total, std::string unit);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t n = 1);
  void set_done(std::size_t done);    ///< absolute count (e.g. bytes read so far)
  void set_total(std::size_t total);  ///< the total grew (e.g. pairs found on the way)
  void finish();                      ///< prints the closing line now (else the destructor does)

 private:
  void maybe_print(bool final);
  std::string line(double elapsed) const;
  std::string stage_, unit_;
  std::atomic<std::size_t> done_{0}, total_{0};
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex print_;
  std::atomic<bool> finished_{false};
};

}  // namespace slam
