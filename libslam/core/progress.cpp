#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slam {
namespace {

std::atomic<ProgressStyle> g_style{ProgressStyle::none};
std::mutex g_out;     // stderr: progress lines and messages
std::string g_shown;  // the progress line on the terminal now ("" if none)

using Clock = std::chrono::steady_clock;

std::string clock_time(double s) {
  const long t = std::lround(std::max(0.0, s));
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

std::string count(double v) {
  char b[32];
  if (v >= 1e6)
    std::snprintf(b, sizeof b, "%.1fM", v / 1e6);
  else if (v >= 1e4)
    std::snprintf(b, sizeof b, "%.0fk", v / 1e3);
  else
    std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

}  // namespace

void set_progress_style(ProgressStyle s) { g_style = s; }
ProgressStyle progress_style() { return g_style; }

ProgressStyle progress_style_for_stderr(bool quiet) {
  if (quiet) return ProgressStyle::none;
  return isatty(STDERR_FILENO) ? ProgressStyle::terminal : ProgressStyle::lines;
}

void progress_message(const std::string& line) {
  std::lock_guard<std::mutex> lock(g_out);
  if (!g_shown.empty()) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", line.c_str());
  if (!g_shown.empty()) std::fprintf(stderr, "%s", g_shown.c_str());
  std::fflush(stderr);
}

Progress::Progress(std::string stage, std::size_t total, std::string unit)
    : stage_(std::move(stage)),
      unit_(std::move(unit)),
      total_(total),
      start_(Clock::now()),
      last_print_(start_) {}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (!finished_.exchange(true)) maybe_print(true);
}

void Progress::advance(std::size_t n) {
  done_ += n;
  if (g_style != ProgressStyle::none && !finished_) maybe_print(false);
}

void Progress::set_done(std::size_t d) {
  done_ = d;
  if (g_style != ProgressStyle::none && !finished_) maybe_print(false);
}

void Progress::set_total(std::size_t t) { total_ = t; }

std::string Progress::line(double elapsed) const {
  const double done = static_cast<double>(done_), total = static_cast<double>(total_);
  std::string s = stage_ + ": " + count(done);
  if (total > 0) s += "/" + count(total);
  s += " " + unit_;
  if (elapsed > 0.05 && done > 0) {
    const double rate = done / elapsed;
    char b[48];
    if (rate >= 10)
      std::snprintf(b, sizeof b, ", %s/s", count(rate).c_str());
    else
      std::snprintf(b, sizeof b, ", %.1f/s", rate);
    s += b;
    if (total > 0 && done < total) s += ", " + clock_time((total - done) / rate) + " left";
  }
  return s + ", " + clock_time(elapsed);
}

void Progress::maybe_print(bool final) {
  const ProgressStyle style = g_style;
  if (style == ProgressStyle::none) return;
  std::unique_lock<std::mutex> lock(print_, std::try_to_lock);
  if (!lock.owns_lock()) {
    if (!final) return;  // another thread is printing; the next advance prints again
    lock.lock();
  }
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double period = style == ProgressStyle::terminal ? 0.1 : 5.0;
  if (!final && since < period) return;
  last_print_ = now;
  const std::string text = line(std::chrono::duration<double>(now - start_).count());
  std::lock_guard<std::mutex> out(g_out);
  if (style == ProgressStyle::terminal) {
    std::fprintf(stderr, "\r\033[K%s%s", text.c_str(), final ? "\n" : "");
    g_shown = final ? "" : text;
  } else {
    std::fprintf(stderr, "%s%s\n", text.c_str(), final ? " (done)" : "");
  }
  std::fflush(stderr);
}

}  // namespace slam
