#include "render/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace phrisim {

bool ProgressBar::terminal_wants_progress() {
  const char* ci = std::getenv("CI");
  return isatty(STDERR_FILENO) && !(ci && *ci);
}

ProgressBar::ProgressBar(std::string label, int64_t total, int enabled)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 1)),
      enabled_(enabled < 0 ? terminal_wants_progress() : enabled > 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressBar::update(int64_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(done);
}

void ProgressBar::finish(int64_t done) {
  if (!enabled_) return;
  draw(done);
  std::fputc('\n', stderr);
  drawn_ = false;
}

void ProgressBar::draw(int64_t done) {
  constexpr int kWidth = 30;
  const double frac = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  const int fill = static_cast<int>(frac * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < fill ? '#' : '.';
  bar[kWidth] = '\0';
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s [%s] %lld/%lld frames %5.1f fps", label_.c_str(), bar,
               static_cast<long long>(done), static_cast<long long>(total_),
               secs > 0 ? done / secs : 0.0);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace phrisim
