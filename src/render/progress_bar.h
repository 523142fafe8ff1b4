// A one-line progress bar on stderr, drawn only on a terminal (isatty(2)) and never under CI
// (the CI environment variable set).
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace phrisim {

class ProgressBar {
 public:
  // enabled: 1 on, 0 off, -1 decide from the terminal and the environment.
  ProgressBar(std::string label, int64_t total, int enabled = -1);
  ~ProgressBar();  // ends the line if one was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(int64_t done);  // redraws at most every 100 ms
  void finish(int64_t done);  // final redraw and newline
  bool enabled() const { return enabled_; }

  static bool terminal_wants_progress();

 private:
  void draw(int64_t done);

  std::string label_;
  int64_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace phrisim
