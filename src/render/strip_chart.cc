#include "render/strip_chart.h"

#include <algorithm>
#include <cmath>

namespace phrisim {
namespace {
constexpr double kAlphaChanged = 1e-6;  // alpha is drawn once it moved more than this
}

StripChart::StripChart(int width, int height, double duration, double force_range)
    : width_(width),
      height_(height),
      duration_(duration > 0 ? duration : 1.0),
      range_(force_range > 0 ? force_range : 1.0) {
  // Bottom left, 38 % of the width and 22 % of the height, a small margin to the edges.
  const int margin = std::max(2, height / 60);
  w_ = std::max(16, static_cast<int>(std::lround(0.38 * width)));
  h_ = std::max(12, static_cast<int>(std::lround(0.22 * height)));
  w_ = std::min(w_, width - 2 * margin);
  h_ = std::min(h_, height - 2 * margin);
  x0_ = margin;
  y0_ = height - margin - h_;
  const size_t cols = static_cast<size_t>(std::max(1, w_ - 4));
  uh_.assign(cols, 0.0f);
  ur_.assign(cols, 0.0f);
  alpha_.assign(cols, 0.0f);
}

void StripChart::add(double t, double u_h, double u_r, double alpha) {
  const int cols = static_cast<int>(uh_.size());
  const double frac = std::clamp(t / duration_, 0.0, 1.0);
  const int col = std::min(cols - 1, static_cast<int>(std::lround(frac * (cols - 1))));
  if (last_col_ < 0) alpha0_ = alpha;
  if (std::abs(alpha - alpha0_) > kAlphaChanged) alpha_changed_ = true;
  // Columns since the last sample take this one's values (the efforts are held between frames).
  for (int c = std::max(0, last_col_ + 1); c <= col; ++c) {
    uh_[c] = static_cast<float>(u_h);
    ur_[c] = static_cast<float>(u_r);
    alpha_[c] = static_cast<float>(alpha);
  }
  last_col_ = std::max(last_col_, col);
}

int StripChart::row_of_force(double f) const {
  const double half = 0.5 * (h_ - 4);
  const double v = std::clamp(f / range_, -1.0, 1.0);
  return (y0_ + 2 + static_cast<int>(std::lround(half - v * half))) & ~1;  // even: see span()
}

int StripChart::row_of_alpha(double a) const {
  const double v = std::clamp(a, 0.0, 1.0);
  return (y0_ + 2 + static_cast<int>(std::lround((1.0 - v) * (h_ - 4)))) & ~1;
}

void StripChart::put(uint8_t* rgb, int x, int y, Rgb c) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  uint8_t* p = rgb + (static_cast<size_t>(y) * width_ + x) * 3;
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

// A vertical run of pixels from y_a to y_b (either order) moved by `shift` rows, two pixels
// wide and at least two tall: the rows come in even pairs, which survive yuv420p's chroma
// (halved in both directions) as the line's own colour.
void StripChart::span(uint8_t* rgb, int x, int y_a, int y_b, Rgb c, int shift) const {
  const int lo = std::max(y0_ + 1, std::min(y_a, y_b) + shift);  // inside the panel's border
  const int hi = std::min(y0_ + h_ - 2, std::max(y_a, y_b) + shift + 1);
  for (int y = lo; y <= hi; ++y) {
    put(rgb, x, y, c);
    put(rgb, x + 1, y, c);
  }
}

void StripChart::draw(uint8_t* rgb) const {
  for (int y = y0_; y < y0_ + h_; ++y)
    for (int x = x0_; x < x0_ + w_; ++x) {
      const bool edge = y == y0_ || y == y0_ + h_ - 1 || x == x0_ || x == x0_ + w_ - 1;
      put(rgb, x, y, edge ? kAxis : kPanel);
    }
  const int zero = row_of_force(0.0);
  for (int x = x0_ + 1; x < x0_ + w_ - 1; x += 2) put(rgb, x, zero, kAxis);  // dotted u = 0
  auto curve = [&](const std::vector<float>& v, Rgb c, bool alpha, int shift) {
    for (int i = 0; i <= last_col_; ++i) {
      const int prev = i > 0 ? i - 1 : 0;
      const int ya = alpha ? row_of_alpha(v[prev]) : row_of_force(v[prev]);
      const int yb = alpha ? row_of_alpha(v[i]) : row_of_force(v[i]);
      span(rgb, x0_ + 2 + i, ya, yb, c, shift);
    }
  };
  // u_h two rows above u_r: equal efforts (CGT with symmetric weights) show both colours.
  if (alpha_changed_) curve(alpha_, kAlpha, true, 0);
  curve(uh_, kHuman, false, -2);
  curve(ur_, kRobot, false, 0);
}

}  // namespace phrisim
