// Test helper: reads a video or image file back with libavformat/libavcodec (a path independent
// of the encoder under test) and converts every frame to RGB24.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace phrisim::test {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // rows top to bottom
  const uint8_t* px(int x, int y) const {
    return rgb.data() + 3 * (static_cast<size_t>(y) * width + x);
  }
};

struct DecodedVideo {
  std::string codec;         // decoder name, e.g. "h264"
  std::string pixel_format;  // e.g. "yuv420p"
  int width = 0, height = 0;
  double container_duration = 0;  // s, AVFormatContext::duration
  double stream_duration = 0;     // s, the video stream's duration in its time base
  double frame_rate = 0;          // avg_frame_rate
  std::vector<double> pts;        // s, each decoded frame
  std::vector<RgbImage> frames;
};

// Throws std::runtime_error when the file cannot be opened or decoded.
DecodedVideo decode_file(const std::filesystem::path& path);

// Mean of |a - b| over all channels.
double mean_abs_diff(const RgbImage& a, const RgbImage& b);
// Variance of the luma-like mean of the three channels.
double variance(const RgbImage& img);

}  // namespace phrisim::test
