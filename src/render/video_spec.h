// What a scenario's `video:` block says, in the render room's terms, and the room's checks of
// it, each written once: the scenario loader reports them at video.KEY (header-only, so the
// loader needs no render library), the recorder, the scene renderer, the encoder and the GL
// contexts throw them for settings built in code. Keys are relative to `video`.
#pragma once
#include <cmath>
#include <optional>
#include <string>

#include "common/numfmt.h"
#include "common/problem.h"

namespace phrisim {

struct VideoSpec {
  bool enabled = false;
  int width = 640;
  int height = 480;
  double fps = 30;
  std::string camera = "side";
  std::string backend = "osmesa";  // osmesa | egl
  std::string quality = "default";
  std::optional<double> force_scale;  // N per metre of force arrow; none: from the run's peak
};

// A frame of width x height pixels: each in [16, 8192] and even (H.264 in yuv420p halves both).
inline Problems check_frame_size(int width, int height) {
  for (auto [key, v] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (v < 16 || v > 8192)
      return {{key, std::string(key) + " must be in [16, 8192] (got " + std::to_string(v) + ")"}};
    if (v % 2 != 0)
      return {{key, std::string(key) + " must be even (got " + std::to_string(v) +
                        "; H.264 in yuv420p needs even sizes)"}};
  }
  return {};
}

inline Problems check_fps(double fps) {
  if (!(fps >= 0.1 && fps <= 1000))
    return {{"fps", "fps must be in [0.1, 1000] (got " + fmt_double(fps) + ")"}};
  return {};
}

inline Problems check_backend(const std::string& backend) {
  if (backend != "osmesa" && backend != "egl")
    return {{"backend", "backend: unknown backend '" + backend + "' (expected osmesa | egl)"}};
  return {};
}

inline Problems check_quality(const std::string& quality) {
  if (quality != "default" && quality != "fast" && quality != "high")
    return {
        {"quality", "quality: unknown quality '" + quality + "' (expected default | fast | high)"}};
  return {};
}

// All of the above, and force_scale > 0 when set. (The camera is checked against the scene
// model's cameras when the video is made.)
inline Problems check(const VideoSpec& v) {
  for (Problems p : {check_frame_size(v.width, v.height), check_fps(v.fps),
                     check_backend(v.backend), check_quality(v.quality)})
    if (!p.empty()) return p;
  if (v.force_scale && !(*v.force_scale > 0 && std::isfinite(*v.force_scale)))
    return {{"force_scale", "force_scale must be > 0 (got " + fmt_double(*v.force_scale) + ")"}};
  return {};
}

}  // namespace phrisim
