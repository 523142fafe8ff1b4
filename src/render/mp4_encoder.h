// H.264 (or, without an H.264 encoder, MPEG-4 Part 2) in MP4 through libavcodec/libavformat:
// yuv420p via libswscale, time base 1/fps, one frame duration per packet, +faststart.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace phrisim {

struct EncoderSettings {
  int width = 640, height = 480;  // even (yuv420p)
  double fps = 30;
  std::string quality = "default";  // default | fast | high: encoder speed/size trade-off
  // An encoder by libavcodec name ("libx264", "mpeg4"); empty: H.264, else MPEG-4 Part 2.
  std::string codec;
};

class Mp4Encoder {
 public:
  // Opens a private temporary beside `path` (AtomicFile: a symlink or device under `path` is
  // refused). Throws RunError naming the path or the codec on failure.
  Mp4Encoder(const std::filesystem::path& path, const EncoderSettings& settings);
  ~Mp4Encoder();  // without finish(): frees everything, removes the temporary
  Mp4Encoder(const Mp4Encoder&) = delete;
  Mp4Encoder& operator=(const Mp4Encoder&) = delete;

  // Encodes one upright RGB24 frame (width x height x 3, rows top to bottom) as the next frame.
  void encode(const uint8_t* rgb);
  // Flushes the encoder, writes the trailer and renames the complete file onto `path`.
  void finish();

  const std::string& codec_name() const;  // "libx264", "mpeg4", ...
  int64_t frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes an upright RGB24 image as PNG with libavcodec's PNG encoder. Throws RunError.
void write_png(const std::filesystem::path& path, const uint8_t* rgb, int width, int height);

// libav's message for an error code.
std::string av_error_string(int code);

}  // namespace phrisim
