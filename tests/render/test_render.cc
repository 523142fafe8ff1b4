// The video pipeline, checked by decoding what it wrote with libavformat/libavcodec.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cart_recording.h"
#include "common/error.h"
#include "decode.h"
#include "render/gl_context.h"
#include "render/mp4_encoder.h"
#include "render/progress_bar.h"
#include "render/strip_chart.h"
#include "render/video_recorder.h"

// Mesa's OSMesa keeps a few small per-thread allocations (from OSMesaMakeCurrent) until exit;
// they are not ours. Read by LeakSanitizer in the sanitizer build, unused otherwise.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace phrisim {
namespace {

namespace fs = std::filesystem;
using test::decode_file;
using test::DecodedVideo;
using test::mean_abs_diff;
using test::RgbImage;

// MuJoCo 2.2's default error handler waits for Enter: fail loudly instead.
const bool kMujocoHandlers = [] {
  mju_user_error = [](const char* msg) {
    std::fprintf(stderr, "MuJoCo error: %s\n", msg);
    std::abort();
  };
  mju_user_warning = [](const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); };
  return true;
}();

fs::path temp_dir() {
  fs::path d =
      fs::temp_directory_path() / ("phrisim_test_render_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

using test::cart_sample;
using test::cart_scenario;
using test::kBeaconScene;
using test::record_cart;
using test::small_spec;

// Whether pixel (x, y) lies in the strip chart's panel of a frame of this size.
bool in_chart(const RgbImage& img, int x, int y) {
  const StripChart c(img.width, img.height, 1.0, 1.0);
  return x >= c.x() && x < c.x() + c.w() && y >= c.y() && y < c.y() + c.h();
}

// The pixels `accept` takes (outside the strip chart, whose lines share the markers' colours,
// when `outside_chart`): their mean column, mean row (-1 when there are none) and count.
struct Blob {
  double col = -1, row = -1;
  int count = 0;
};
template <class Pred>
Blob blob(const RgbImage& img, Pred accept, bool outside_chart) {
  double cols = 0, rows = 0;
  Blob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!(outside_chart && in_chart(img, x, y)) && accept(img.px(x, y)))
        cols += x, rows += y, ++b.count;
  if (b.count) b.col = cols / b.count, b.row = rows / b.count;
  return b;
}

// Pixels of the scene's yellow beacon (emissive 1, 0.9, 0): mean row and count.
std::pair<double, int> beacon_rows(const RgbImage& img) {
  const Blob b = blob(
      img, [](const uint8_t* p) { return p[0] > 200 && p[1] > 170 && p[2] < 100; }, false);
  return {b.row, b.count};
}

// Mean absolute difference per channel of two frames outside the strip chart.
double mean_abs_diff_outside_chart(const RgbImage& a, const RgbImage& b) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (in_chart(a, x, y)) continue;
      const uint8_t *p = a.px(x, y), *q = b.px(x, y);
      for (int c = 0; c < 3; ++c) sum += std::abs(p[c] - q[c]);
      n += 3;
    }
  return n ? sum / n : 0.0;
}

TEST(FrameTimes, CountIsDurationTimesFpsAndAllInsideTheRun) {
  for (auto [duration, fps] :
       {std::pair{1.0, 30.0}, {10.0, 30.0}, {1.05, 30.0}, {2.0, 24.0}, {0.5, 29.97}}) {
    const std::vector<double> t = VideoRecorder::frame_times(duration, fps);
    EXPECT_EQ(static_cast<long>(t.size()), std::lround(duration * fps)) << duration << " " << fps;
    EXPECT_EQ(t.front(), 0.0);
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_DOUBLE_EQ(t[k], k / fps);
      EXPECT_LT(t[k], duration);
    }
  }
}

TEST(ProgressBar, SilentUnderCiDrawnWhenForced) {
  ::setenv("CI", "true", 1);
  EXPECT_FALSE(ProgressBar::terminal_wants_progress());
  ::testing::internal::CaptureStderr();
  {
    ProgressBar off("video", 10, -1);  // decides itself: CI is set
    off.update(10);
    off.finish(10);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ::testing::internal::CaptureStderr();
  {
    ProgressBar on("video", 10, 1);
    on.update(3);
    on.update(10);  // within 100 ms of the first: not redrawn
    on.finish(10);
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("3/10 frames"), std::string::npos) << out;
  EXPECT_NE(out.find("10/10 frames"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
  ::unsetenv("CI");
}

class CartVideo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("phrisim_test_render_cart_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    record_cart(*dir_ / "moving.mp4", 1.0, small_spec(), *dir_ / "snap.png", 0.5);
    video_ = new DecodedVideo(decode_file(*dir_ / "moving.mp4"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete video_;
    delete dir_;
  }
  static fs::path* dir_;
  static DecodedVideo* video_;
};
fs::path* CartVideo::dir_ = nullptr;
DecodedVideo* CartVideo::video_ = nullptr;

TEST_F(CartVideo, IsH264Yuv420pOfTheRequestedSize) {
  EXPECT_EQ(video_->codec, "h264");
  EXPECT_EQ(video_->pixel_format, "yuv420p");
  EXPECT_EQ(video_->width, 240);
  EXPECT_EQ(video_->height, 180);
  EXPECT_NEAR(video_->frame_rate, 30.0, 1e-9);
}

TEST_F(CartVideo, FrameCountAndDurationMatchTheRun) {
  EXPECT_EQ(video_->frames.size(), 30u);  // 1 s x 30 fps
  EXPECT_NEAR(video_->container_duration, 1.0, 1e-3);
  EXPECT_NEAR(video_->stream_duration, 1.0, 1e-3);
  ASSERT_EQ(video_->pts.size(), 30u);
  for (size_t k = 0; k < video_->pts.size(); ++k) EXPECT_NEAR(video_->pts[k], k / 30.0, 1e-3);
}

TEST_F(CartVideo, FirstFrameIsNotBlank) {
  ASSERT_FALSE(video_->frames.empty());
  EXPECT_GT(test::variance(video_->frames.front()), 100.0);
}

TEST_F(CartVideo, PictureIsUprightTheBeaconAppearsInTheUpperHalf) {
  // The beacon (z = 1.1 m) is above the side camera (z = 0.8 m, tilted down): upper half.
  const auto [row, count] = beacon_rows(video_->frames.front());
  ASSERT_GE(count, 5) << "beacon not found";
  EXPECT_LT(row, video_->height / 2.0);
}

TEST_F(CartVideo, FramesChangeAsTheCartMovesAndLessWhenItStands) {
  const fs::path still = *dir_ / "still.mp4";
  record_cart(still, 0.0);
  const DecodedVideo s = decode_file(still);
  ASSERT_EQ(s.frames.size(), video_->frames.size());
  // Outside the strip chart (which fills in as the run goes on, moving or not).
  const double moving = mean_abs_diff_outside_chart(video_->frames.front(), video_->frames.back());
  const double standing = mean_abs_diff_outside_chart(s.frames.front(), s.frames.back());
  // Standing still, only the overlays (text; arrows are off in small_spec) change.
  EXPECT_GT(moving, 2.0);
  EXPECT_GT(moving, 3.0 * standing);
  // And the moving cart changes the picture step by step, not only at the end.
  EXPECT_GT(mean_abs_diff(video_->frames[0], video_->frames[15]), 1.0);
  EXPECT_GT(mean_abs_diff(video_->frames[15], video_->frames[29]), 1.0);
}

TEST_F(CartVideo, SnapshotPngDecodesAndIsTheFrameAtItsTime) {
  const DecodedVideo png = decode_file(*dir_ / "snap.png");
  ASSERT_EQ(png.frames.size(), 1u);
  EXPECT_EQ(png.width, 240);
  EXPECT_EQ(png.height, 180);
  const RgbImage& snap = png.frames.front();
  EXPECT_GT(test::variance(snap), 100.0);
  // The lossless still is, up to compression, frame 15 (t = 0.5 s): of all decoded frames the
  // closest to it is frame 15 or a neighbour, never the start or the end.
  size_t best = 0;
  double best_diff = 1e9;
  for (size_t k = 0; k < video_->frames.size(); ++k) {
    const double d = mean_abs_diff(snap, video_->frames[k]);
    if (d < best_diff) best_diff = d, best = k;
  }
  EXPECT_GE(best, 14u);
  EXPECT_LE(best, 16u);
  EXPECT_LT(best_diff, 4.0);
}

// Mean column and count of the pixels outside the strip chart that `is_marker` accepts.
template <class Pred>
std::pair<double, int> marker_columns(const RgbImage& img, Pred is_marker) {
  const Blob b = blob(img, is_marker, true);
  return {b.col, b.count};
}

// A recording of cart_scenario-like `sc` whose frame k at time t shows `sample(k, t)`, decoded.
template <class MakeSample>
DecodedVideo record_samples(const fs::path& out, const Scenario& sc, const VideoSpec& spec,
                            MakeSample sample) {
  {
    VideoRecorder rec(spec, sc, out, {}, RecorderOptions{{}, 0});
    const std::vector<double> times = VideoRecorder::frame_times(sc.sim.duration, spec.fps);
    for (size_t k = 0; k < times.size(); ++k) rec.add_frame(sample(k, times[k]));
    rec.finish();
  }
  return decode_file(out);
}

// The human's reference marker: a red sphere (0.92, 0.22, 0.18).
std::pair<double, int> red_marker_columns(const RgbImage& img) {
  return marker_columns(img, [](const uint8_t* p) { return p[0] > 170 && p[1] < 90 && p[2] < 90; });
}

TEST(VideoRecorder, HumanMarkerFollowsTheTargetInForce) {
  // A target that changes mid-run (task.ref_h_schedule) moves the marker: the sample's ref_h
  // is drawn, not the scenario's t = 0 value. No force, so no red arrow either.
  const fs::path out = temp_dir() / "moving_target.mp4";
  const Scenario sc = cart_scenario();
  VideoSpec spec = small_spec();
  spec.fps = 2;
  const DecodedVideo v = record_samples(out, sc, spec, [](size_t k, double t) {
    Sample s = cart_sample(t, 0.0, 0.0);
    s.ref_h = (Vec(2) << (k == 0 ? 1.0 : -0.5), 0.0).finished();
    return s;
  });
  ASSERT_EQ(v.frames.size(), 2u);
  const auto [col0, n0] = red_marker_columns(v.frames[0]);
  const auto [col1, n1] = red_marker_columns(v.frames[1]);
  ASSERT_GT(n0, 5);
  ASSERT_GT(n1, 5);
  // The side camera looks along -y at the rail: +x is to the right of the picture.
  EXPECT_GT(col0 - col1, 20.0) << col0 << " " << col1;
  fs::remove_all(out.parent_path());
}

// The robot's estimate of the human's target: an orange sphere (1.0, 0.62, 0.10).
std::pair<double, int> orange_marker_columns(const RgbImage& img) {
  return marker_columns(
      img, [](const uint8_t* p) { return p[0] > 180 && p[1] > 110 && p[1] < 190 && p[2] < 100; });
}

TEST(VideoRecorder, EstimateMarkerIsDrawnAtTheRobotsEstimateOnlyWhenThereIsOne) {
  // Three frames: no estimate (no orange), the estimate at x = 0.4, then at x = -0.5 (the
  // marker moves left; both away from the references' markers). The cart stands still, so there is
  // no end-effector trace either.
  const fs::path out = temp_dir() / "estimate_marker.mp4";
  Scenario sc = cart_scenario();
  sc.sim.duration = 1.5;
  VideoSpec spec = small_spec();
  spec.width = 480;  // the marker is a 2.2 cm sphere: a few pixels at the small size
  spec.height = 360;
  spec.fps = 2;
  const DecodedVideo v = record_samples(out, sc, spec, [](size_t k, double t) {
    Sample s = cart_sample(t, 0.0, 0.0);
    if (k > 0) s.refh_est = (Vec(2) << (k == 1 ? 0.4 : -0.5), 0.0).finished();
    return s;
  });
  ASSERT_EQ(v.frames.size(), 3u);
  EXPECT_LT(orange_marker_columns(v.frames[0]).second, 5) << "orange without an estimate";
  const auto [col1, n1] = orange_marker_columns(v.frames[1]);
  const auto [col2, n2] = orange_marker_columns(v.frames[2]);
  ASSERT_GT(n1, 15) << "no estimate marker";
  ASSERT_GT(n2, 15) << "no estimate marker";
  EXPECT_GT(col1 - col2, 40.0) << col1 << " " << col2;  // +x is to the right of the picture
  fs::remove_all(out.parent_path());
}

// Pixels of `img` within `tol` per channel of colour c, inside (or outside) the strip chart.
int pixels_near(const RgbImage& img, Rgb c, int tol, bool inside_chart) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (in_chart(img, x, y) != inside_chart) continue;
      const uint8_t* p = img.px(x, y);
      if (std::abs(p[0] - c.r) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.b) <= tol)
        ++n;
    }
  return n;
}

// Pixels outside the strip chart where `a` differs from `b` by more than 60 in a channel and
// `a` is red-dominant (red) or blue-dominant (blue).
std::pair<int, int> red_and_blue_differences(const RgbImage& a, const RgbImage& b) {
  int red = 0, blue = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (in_chart(a, x, y)) continue;
      const uint8_t *p = a.px(x, y), *q = b.px(x, y);
      const int d = std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])});
      if (d <= 60) continue;
      red += p[0] > p[1] + 50 && p[0] > p[2] + 50;
      blue += p[2] > p[0] + 50 && p[2] > p[1] + 20;
    }
  return {red, blue};
}

TEST(StripChart, PositiveEffortsAreDrawnHighNegativeLowInsideThePanel) {
  // The first half of the run u_h = +range, u_r = -range: the red line on the panel's top
  // rows, the blue one on its bottom rows; the second half nothing is drawn yet.
  const int W = 200, H = 100;
  std::vector<uint8_t> rgb(W * H * 3, 0);
  StripChart chart(W, H, 2.0, 10.0);
  chart.add(0.0, 10.0, -10.0, 0.5);
  chart.add(1.0, 10.0, -10.0, 0.5);
  chart.draw(rgb.data());
  auto rows_of = [&](Rgb c, int& lo, int& hi, int& right) {
    lo = H, hi = -1, right = -1;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const uint8_t* p = &rgb[(y * W + x) * 3];
        if (p[0] == c.r && p[1] == c.g && p[2] == c.b)
          lo = std::min(lo, y), hi = std::max(hi, y), right = std::max(right, x);
      }
  };
  int lo, hi, right;
  rows_of(StripChart::kHuman, lo, hi, right);
  ASSERT_GE(hi, 0) << "no u_h line";
  EXPECT_LE(lo, chart.y() + 4);
  EXPECT_LE(hi, chart.y() + 5);
  EXPECT_NEAR(right, chart.x() + chart.w() / 2, 3);  // half the run: half the panel
  rows_of(StripChart::kRobot, lo, hi, right);
  ASSERT_GE(hi, 0) << "no u_r line";
  EXPECT_GE(lo, chart.y() + chart.h() - 6);
  EXPECT_LT(hi, chart.y() + chart.h());
  rows_of(StripChart::kAlpha, lo, hi, right);
  EXPECT_EQ(hi, -1) << "alpha did not change: not drawn";
  EXPECT_FALSE(chart.alpha_shown());
}

TEST(VideoRecorder, FramesShowTheStripChartAndArrowsOnTheStatedScale) {
  // Decoded frames: the chart's u_h and u_r lines are in the panel; with video.force_scale
  // 20 N/m the 20 N force is a 1 m arrow, with 1e6 N/m arrows are under 1 cm and not drawn.
  const fs::path dir = temp_dir();
  VideoSpec spec = small_spec();
  spec.width = 320;
  spec.height = 240;
  spec.force_scale = 20;
  record_cart(dir / "long_arrows.mp4", 0.3, spec);
  spec.force_scale = 1e6;
  record_cart(dir / "no_arrows.mp4", 0.3, spec);
  const DecodedVideo with = decode_file(dir / "long_arrows.mp4");
  const DecodedVideo without = decode_file(dir / "no_arrows.mp4");
  ASSERT_EQ(with.frames.size(), 30u);
  ASSERT_EQ(without.frames.size(), 30u);
  const RgbImage& a = with.frames[15];
  EXPECT_GT(pixels_near(a, StripChart::kHuman, 50, true), 40) << "u_h line missing";
  EXPECT_GT(pixels_near(a, StripChart::kRobot, 50, true), 40) << "u_r line missing";
  EXPECT_GT(pixels_near(a, StripChart::kPanel, 12, true), 2000) << "chart panel missing";
  // The only difference between the two videos is the arrows: a red one (human, 10 N = 0.5 m)
  // and a blue one (robot, 5 N = 0.25 m).
  const auto [red, blue] = red_and_blue_differences(a, without.frames[15]);
  EXPECT_GT(red, 150) << "no red arrow";
  EXPECT_GT(blue, 80) << "no blue arrow";
  fs::remove_all(dir);
}

TEST(VideoRecorder, AlphaIsChartedOnlyWhenItChanges) {
  const fs::path dir = temp_dir();
  const Scenario sc = cart_scenario();
  const VideoSpec spec = small_spec();
  for (bool ramp : {false, true}) {
    const fs::path out = dir / (ramp ? "ramp.mp4" : "fixed.mp4");
    const DecodedVideo v = record_samples(out, sc, spec, [&](size_t, double t) {
      Sample s = cart_sample(t, 0.2 * t, 5.0);
      s.alpha = ramp ? 0.2 + 0.6 * t : 0.5;
      return s;
    });
    const int green = pixels_near(v.frames.back(), StripChart::kAlpha, 45, true);
    if (ramp)
      EXPECT_GT(green, 20);
    else
      EXPECT_LT(green, 5);
  }
  fs::remove_all(dir);
}

// The fallback codec writes a file of the same shape (frames, rate, duration, size).
TEST(Mp4Encoder, Mpeg4FallbackWritesTheSameTiming) {
  const fs::path dir = temp_dir();
  const int w = 64, h = 48;
  EncoderSettings settings{w, h, 25, "default", "mpeg4"};
  {
    Mp4Encoder enc(dir / "m.mp4", settings);
    EXPECT_EQ(enc.codec_name(), "mpeg4");
    std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
    for (int k = 0; k < 10; ++k) {
      for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>((i + 7 * k) % 251);
      enc.encode(rgb.data());
    }
    enc.finish();
  }
  const DecodedVideo v = decode_file(dir / "m.mp4");
  EXPECT_EQ(v.codec, "mpeg4");
  EXPECT_EQ(v.pixel_format, "yuv420p");
  EXPECT_EQ(v.width, w);
  EXPECT_EQ(v.height, h);
  EXPECT_EQ(v.frames.size(), 10u);
  EXPECT_NEAR(v.container_duration, 0.4, 1e-3);
  fs::remove_all(dir);
}

TEST(Mp4Encoder, UnknownEncoderIsARunError) {
  const fs::path dir = temp_dir();
  EXPECT_THROW(Mp4Encoder(dir / "x.mp4", EncoderSettings{64, 48, 25, "default", "no-such-codec"}),
               RunError);
  fs::remove_all(dir);
}

TEST(VideoRecorder, OsmesaPathNeverLoadsLibEgl) {
  if (gl_loader_backend() == "egl") GTEST_SKIP() << "this process already used EGL";
  const fs::path dir = temp_dir();
  VideoSpec spec = small_spec();
  spec.quality = "fast";
  Scenario sc = cart_scenario(0.2);
  VideoRecorder rec(spec, sc, dir / "v.mp4", {}, RecorderOptions{{}, 0});
  for (double t : VideoRecorder::frame_times(sc.sim.duration, spec.fps))
    rec.add_frame(cart_sample(t, t, 1));
  rec.finish();
  EXPECT_EQ(dlopen("libEGL.so.1", RTLD_NOW | RTLD_NOLOAD), nullptr);
  fs::remove_all(dir);
}

// Runs the render_cart_frame helper: the cart recording's frame at time t from `backend`,
// written to `png` in a child process. Returns its exit status (77: the backend is not there).
int render_cart_frame(const std::string& backend, double t, const fs::path& png) {
  const std::string cmd = std::string("'") + PHRISIM_RENDER_CART_FRAME + "' " + backend + " " +
                          std::to_string(t) + " '" + png.string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The EGL backend renders the frame OSMesa renders. The OSMesa frame comes from a child
// process (OSMesa and EGL cannot share one: MuJoCo binds its GL loader once); the EGL frame
// from this process when its loader is still free (with the video's checks), else from a
// child too. Skipped only when EGL cannot make a context on this machine.
TEST(VideoRecorder, EglBackendRendersTheFrameOsmesaRenders) {
  const fs::path dir = temp_dir();
  const double t = 0.5;  // the cart half way along the rail
  ASSERT_EQ(render_cart_frame("osmesa", t, dir / "osmesa.png"), 0);
  ASSERT_EQ(render_cart_frame("osmesa", 0.0, dir / "osmesa_start.png"), 0);
  if (gl_loader_backend() != "osmesa") {
    try {
      make_gl_context("egl", 240, 180);
    } catch (const RunError& e) {
      GTEST_SKIP() << "EGL cannot make a context on this machine: " << e.what();
    }
    VideoSpec spec = small_spec();
    spec.backend = "egl";
    record_cart(dir / "egl.mp4", 1.0, spec, dir / "egl.png", t);
    const DecodedVideo v = decode_file(dir / "egl.mp4");
    EXPECT_EQ(v.frames.size(), 30u);
    const auto [row, count] = beacon_rows(v.frames.front());
    ASSERT_GE(count, 5);
    EXPECT_LT(row, v.height / 2.0);
  } else {
    const int rc = render_cart_frame("egl", t, dir / "egl.png");
    if (rc == 77) GTEST_SKIP() << "EGL cannot make a context on this machine (see stderr)";
    ASSERT_EQ(rc, 0);
  }
  const RgbImage egl = decode_file(dir / "egl.png").frames.at(0);
  const RgbImage osmesa = decode_file(dir / "osmesa.png").frames.at(0);
  const RgbImage start = decode_file(dir / "osmesa_start.png").frames.at(0);
  ASSERT_EQ(egl.width, osmesa.width);
  ASSERT_EQ(egl.height, osmesa.height);
  EXPECT_GT(test::variance(egl), 100.0);
  const double same = mean_abs_diff(egl, osmesa), moved = mean_abs_diff(egl, start);
  std::printf("mean |EGL - OSMesa| = %.4f at t = %.1f s, %.4f against t = 0\n", same, t, moved);
  // Mesa's EGL and OSMesa gave the same pixels (0.0) where this was written; 0.25 of 255
  // leaves room for another driver's rounding.
  const double bound = 0.25;
  EXPECT_LT(same, bound);
  // The bound sees a wrong frame: the cart 0.5 m back differs by some 2.2.
  EXPECT_GT(moved, 4 * bound);
  fs::remove_all(dir);
}

TEST(VideoRecorder, AskingForTheOtherBackendAfterOneWasUsedIsARunError) {
  const fs::path dir = temp_dir();
  if (gl_loader_backend().empty()) record_cart(dir / "first.mp4", 0.1);  // binds osmesa
  VideoSpec spec = small_spec();
  spec.backend = gl_loader_backend() == "osmesa" ? "egl" : "osmesa";
  try {
    VideoRecorder rec(spec, cart_scenario(), dir / "second.mp4", {}, RecorderOptions{{}, 0});
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("video.backend " + spec.backend), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "second.mp4"));
  fs::remove_all(dir);
}

template <class Error>
std::string error_of(const VideoSpec& spec, const Scenario& sc = cart_scenario(),
                     const RecorderOptions& opt = RecorderOptions{{}, 0}) {
  const fs::path out =
      fs::temp_directory_path() / ("phrisim_bad_" + std::to_string(::getpid()) + ".mp4");
  try {
    VideoRecorder rec(spec, sc, out, {}, opt);
  } catch (const Error& e) {
    EXPECT_FALSE(fs::exists(out));
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(VideoRecorder, OddSizeIsRejectedWithAClearError) {
  VideoSpec spec = small_spec();
  spec.width = 241;
  EXPECT_NE(error_of<InputError>(spec).find("video.width must be even (got 241"),
            std::string::npos);
  spec = small_spec();
  spec.height = 181;
  const std::string e = error_of<InputError>(spec);
  EXPECT_NE(e.find("video.height must be even (got 181; H.264 in yuv420p needs even sizes)"),
            std::string::npos)
      << e;
}

TEST(VideoRecorder, UnknownCameraIsRejectedNamingTheCamerasThereAre) {
  VideoSpec spec = small_spec();
  spec.camera = "nope";
  const std::string e = error_of<InputError>(spec);
  EXPECT_NE(e.find("video.camera"), std::string::npos) << e;
  EXPECT_NE(e.find("'nope'"), std::string::npos) << e;
  for (const char* cam : {"side", "top", "front", "ee", "track"}) {
    EXPECT_NE(e.find(cam), std::string::npos) << cam << " missing in: " << e;
  }
}

TEST(VideoRecorder, UnknownBackendQualityAndBadFpsAreInputErrors) {
  VideoSpec spec = small_spec();
  spec.backend = "vulkan";
  EXPECT_NE(error_of<InputError>(spec).find("video.backend"), std::string::npos);
  spec = small_spec();
  spec.quality = "ultra";
  EXPECT_NE(error_of<InputError>(spec).find("video.quality"), std::string::npos);
  spec = small_spec();
  spec.fps = 0;
  EXPECT_NE(error_of<InputError>(spec).find("video.fps"), std::string::npos);
}

TEST(VideoRecorder, MissingSceneModelIsARunErrorNamingThePath) {
  const std::string e = error_of<RunError>(small_spec(), cart_scenario(),
                                           RecorderOptions{"/nonexistent/scene.xml", 0});
  EXPECT_NE(e.find("/nonexistent/scene.xml"), std::string::npos) << e;
}

TEST(VideoRecorder, UnwritableOutputIsARunErrorNamingThePath) {
  try {
    VideoRecorder rec(small_spec(), cart_scenario(), "/nonexistent_dir/v.mp4", {},
                      RecorderOptions{{}, 0});
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /nonexistent_dir/v.mp4"), std::string::npos)
        << e.what();
  }
}

TEST(VideoRecorder, SnapshotOutsideTheRunIsAnInputError) {
  const fs::path dir = temp_dir();
  VideoRecorder rec(small_spec(), cart_scenario(), {}, {}, RecorderOptions{{}, 0});
  EXPECT_THROW(rec.set_snapshot(1.5, dir / "s.png"), InputError);
  EXPECT_THROW(rec.set_snapshot(-0.1, dir / "s.png"), InputError);
  EXPECT_THROW(rec.set_snapshot(NAN, dir / "s.png"), InputError);
  fs::remove_all(dir);
}

TEST(VideoRecorder, UnfinishedRecordingLeavesNoFile) {
  const fs::path dir = temp_dir();
  {
    VideoRecorder rec(small_spec(), cart_scenario(), dir / "v.mp4", {}, RecorderOptions{{}, 0});
    rec.add_frame(cart_sample(0, 0, 1));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(VideoRecorder, Ur5SceneFilmsTheArmMoving) {
  const fs::path scene = fs::path(PHRISIM_SOURCE_DIR) / "models" / "ur5" / "scene.xml";
  ASSERT_TRUE(fs::exists(scene)) << scene << " is part of the tree";
  const fs::path dir = temp_dir();
  Scenario sc = cart_scenario(0.5);
  sc.sim.engine = "mujoco";
  sc.task.ref_h = (Vec(2) << 0.6, 0.0).finished();
  sc.task.ref_r = (Vec(2) << 0.3, 0.0).finished();
  VideoSpec spec = small_spec();
  {
    VideoRecorder rec(spec, sc, dir / "ur5.mp4", {}, RecorderOptions{{}, 0});
    for (double t : VideoRecorder::frame_times(sc.sim.duration, spec.fps)) {
      Sample s = cart_sample(t, 0.6 * t, 10);
      s.q = {1.2 * t, -1.2, 1.5, -1.9, -1.57, 0.0};  // the shoulder pans
      rec.add_frame(s);
    }
    rec.finish();
  }
  const DecodedVideo v = decode_file(dir / "ur5.mp4");
  EXPECT_EQ(v.frames.size(), 15u);
  EXPECT_GT(test::variance(v.frames.front()), 100.0);
  EXPECT_GT(mean_abs_diff(v.frames.front(), v.frames.back()), 2.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace phrisim
