// A progress line for long jobs: items done of total, rate and time left, redrawn in place on a
// terminal at most a few times a second, and silent when stderr is not a terminal (CI logs).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace vilivo {

class ProgressBar final {
 public:
  // label: what is counted ("frames"). enabled: when false never prints; by default it prints
  // only when stderr is a terminal.
  ProgressBar(std::string label, size_t total, bool enabled);
  explicit ProgressBar(std::string label, size_t total);
  ~ProgressBar();

  void update(size_t done);
  // Ends the line (prints the final state once).
  void finish();

  // "12.5 frames/s, 1:23 left": the text after the count, for tests.
  static std::string formatRate(double per_second, double seconds_left, const std::string& label);

 private:
  std::string label_;
  size_t total_;
  bool enabled_;
  bool finished_ = false;
  size_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace vilivo
