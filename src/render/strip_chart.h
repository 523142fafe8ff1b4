// The strip chart of a video frame: u_h and u_r against time over the whole run (and alpha
// once it has changed), drawn into the RGB picture after the scene, so its pixels are exact
// colours that a test can find in a decoded frame. Scales are fixed for the whole video.
#pragma once
#include <cstdint>
#include <vector>

namespace phrisim {

struct Rgb {
  uint8_t r, g, b;
};

class StripChart {
 public:
  // Line colours (and the panel's), public so that tests can look for them.
  static constexpr Rgb kHuman{230, 40, 30}, kRobot{30, 90, 240}, kAlpha{20, 160, 60};
  static constexpr Rgb kPanel{248, 248, 248}, kAxis{110, 110, 110};

  // A chart in the bottom-left corner of a width x height frame, time 0..duration on x, efforts
  // -force_range..force_range (N) on y, alpha 0..1 on y.
  StripChart(int width, int height, double duration, double force_range);

  // The sample at time t (in time order): the efforts drawn (signed in 1 DOF) and alpha.
  void add(double t, double u_h, double u_r, double alpha);
  // Draws the panel and the curves so far into `rgb` (width x height x 3, top row first).
  void draw(uint8_t* rgb) const;

  // The panel in pixels, top-left corner (x, y) from the top-left of the frame.
  int x() const { return x0_; }
  int y() const { return y0_; }
  int w() const { return w_; }
  int h() const { return h_; }
  double force_range() const { return range_; }
  bool alpha_shown() const { return alpha_changed_; }

 private:
  int row_of_force(double f) const;
  int row_of_alpha(double a) const;
  void put(uint8_t* rgb, int x, int y, Rgb c) const;
  void span(uint8_t* rgb, int x, int y_a, int y_b, Rgb c, int shift) const;

  int width_, height_, x0_, y0_, w_, h_;
  double duration_, range_;
  int last_col_ = -1;  // columns 0..last_col_ hold values
  std::vector<float> uh_, ur_, alpha_;
  double alpha0_ = 0;  // the first sample's alpha
  bool alpha_changed_ = false;
};

}  // namespace phrisim
