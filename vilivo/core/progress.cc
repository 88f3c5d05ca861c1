#include "vilivo/core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace vilivo {

ProgressBar::ProgressBar(std::string label, size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::ProgressBar(std::string label, size_t total)
    : ProgressBar(std::move(label), total, ::isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::formatRate(double per_second, double seconds_left, const std::string& label) {
  char buf[96];
  if (!(per_second > 0.0) || !std::isfinite(seconds_left)) {
    std::snprintf(buf, sizeof buf, "-- %s/s", label.c_str());
    return buf;
  }
  const long s = std::lround(std::max(0.0, seconds_left));
  std::snprintf(buf, sizeof buf, "%.1f %s/s, %ld:%02ld left", per_second, label.c_str(), s / 60, s % 60);
  return buf;
}

void ProgressBar::update(size_t done) {
  done_ = done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const double left = rate > 0.0 ? (total_ - done) / rate : INFINITY;
  std::fprintf(stderr, "\r%zu/%zu %s (%3.0f %%), %s   ", done, total_, label_.c_str(),
               total_ ? 100.0 * done / total_ : 100.0, formatRate(rate, left, label_).c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  last_draw_ = std::chrono::steady_clock::time_point{};
  const size_t total = total_;
  total_ = std::max(total, done_);
  update(done_);
  std::fprintf(stderr, "\n");
}

}  // namespace vilivo
