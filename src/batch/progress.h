// Progress of a batch on stderr: a bar redrawn in place on a terminal, plain lines every 10 %
// or 10 s otherwise, nothing under CI (the caller prints the final line).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <string>

#include "batch/batch.h"

namespace phrisim {

class BatchProgress {
 public:
  // `total` points to run now (complete ones skipped by --resume are not counted).
  BatchProgress(ProgressMode mode, size_t total);
  ~BatchProgress();
  BatchProgress(const BatchProgress&) = delete;
  BatchProgress& operator=(const BatchProgress&) = delete;

  void update(size_t done, size_t failed);  // cheap; draws only when due
  void finish(size_t done, size_t failed);
  // Ends a drawn bar's line so that another message starts on its own line.
  void break_line();

  static ProgressMode resolve(ProgressMode mode);

 private:
  std::string text(size_t done, size_t failed) const;
  size_t step() const { return std::max<size_t>(1, (total_ + 9) / 10); }  // 10 % of the points

  ProgressMode mode_;
  size_t total_;
  std::chrono::steady_clock::time_point start_, last_;
  size_t next_line_at_ = 0;  // lines mode: the next 10 % step
  bool drawn_ = false;
};

}  // namespace phrisim
