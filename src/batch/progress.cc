#include "batch/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace phrisim {
namespace {

std::string duration_text(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return buf;
}

}  // namespace

ProgressMode BatchProgress::resolve(ProgressMode mode) {
  if (mode != ProgressMode::automatic) return mode;
  const char* ci = std::getenv("CI");
  if (ci && *ci) return ProgressMode::quiet;
  return ::isatty(STDERR_FILENO) ? ProgressMode::bar : ProgressMode::lines;
}

BatchProgress::BatchProgress(ProgressMode mode, size_t total)
    : mode_(resolve(mode)), total_(total), start_(std::chrono::steady_clock::now()), last_(start_) {
  next_line_at_ = step();
}

BatchProgress::~BatchProgress() { break_line(); }

void BatchProgress::break_line() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

std::string BatchProgress::text(size_t done, size_t failed) const {
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done > 0 ? secs / done * (total_ - done) : NAN;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%zu/%zu points, %zu failed, %s elapsed, ETA %s", done, total_,
                failed, duration_text(secs).c_str(),
                done >= total_ ? "0s" : duration_text(eta).c_str());
  return buf;
}

void BatchProgress::update(size_t done, size_t failed) {
  if (mode_ == ProgressMode::quiet || mode_ == ProgressMode::automatic) return;
  const auto now = std::chrono::steady_clock::now();
  if (mode_ == ProgressMode::bar) {
    if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    constexpr int kWidth = 30;
    const double frac = total_ ? std::clamp(double(done) / double(total_), 0.0, 1.0) : 1.0;
    const int fill = static_cast<int>(frac * kWidth);
    std::string bar(kWidth, '.');
    std::fill(bar.begin(), bar.begin() + fill, '#');
    const bool wrote =
        std::fprintf(stderr, "\r\033[Kbatch [%s] %s", bar.c_str(), text(done, failed).c_str()) >= 0;
    if (std::fflush(stderr) != 0 || !wrote) mode_ = ProgressMode::quiet;  // EPIPE: stop printing
    drawn_ = true;
    last_ = now;
    return;
  }
  // Lines: every 10 % of the points or every 10 s, whichever comes first.
  if (done < next_line_at_ && now - last_ < std::chrono::seconds(10)) return;
  if (done >= total_) return;  // finish() prints the last one
  while (next_line_at_ <= done) next_line_at_ += step();
  last_ = now;
  if (std::fprintf(stderr, "batch: %s\n", text(done, failed).c_str()) < 0)
    mode_ = ProgressMode::quiet;  // a closed pipe (EPIPE): stop printing, not working
}

void BatchProgress::finish(size_t done, size_t failed) {
  if (mode_ == ProgressMode::bar) {
    drawn_ = true;
    last_ = {};
    update(done, failed);
    break_line();
  } else if (mode_ == ProgressMode::lines) {
    std::fprintf(stderr, "batch: %s\n", text(done, failed).c_str());
  }
}

}  // namespace phrisim
