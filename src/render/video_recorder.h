// The video of a run: each frame rendered offscreen (OSMesa or EGL) from a Sample, overlays
// drawn in, encoded to H.264/MP4 on a second thread. See docs/video.md.
//
// Frame times: a video of duration D at F fps has N = round(D * F) frames (at least 1) at
// t_k = k / F, k = 0..N-1 (the sample at t = D is not a frame), so frame count = D x F and the
// container lasts N / F = D. The runner calls add_frame with the samples at frame_times().
#pragma once
#include <filesystem>
#include <memory>
#include <vector>

#include "common/types.h"
#include "scenario/scenario.h"
#include "sim/sample.h"

namespace phrisim {

struct RecorderOptions {
  // The MJCF scene to film; empty: models/ur5/scene.xml for the MuJoCo engine (posed from
  // Sample::q), models/cart/scene.xml for the linear engine (the cart's joints take dx_1..3).
  std::filesystem::path model;
  int progress = -1;  // progress bar: 1 on, 0 off, -1 on a terminal and not under CI
};

class VideoRecorder {
 public:
  // Checks the spec (even size, fps, camera, backend, quality: InputError), loads the scene,
  // makes the offscreen context (RunError naming the backend when it cannot), opens the
  // encoder and starts its thread. `shared_ref` is the CGT shared reference z_ref (2n or n;
  // its position part is drawn), empty for none. An empty `out_mp4` renders without encoding
  // (for snapshots only). The file appears under its name only once finish() succeeded.
  VideoRecorder(const VideoSpec& spec, const Scenario& sc, const std::filesystem::path& out_mp4,
                const Vec& shared_ref = {}, const RecorderOptions& options = {});
  ~VideoRecorder();  // without finish(): stops the encoder and removes the partial file
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  // The frame times the runner samples: k / fps for k = 0..round(duration * fps) - 1.
  static std::vector<double> frame_times(double duration, double fps);

  // Also writes a PNG of the frame at time `t` (the frame k = round(t * fps), clamped to the
  // last): t must lie in [0, duration] (InputError otherwise).
  void set_snapshot(double t, const std::filesystem::path& png);

  // Renders the frame of sample `s` (call in time order, on the constructing thread) and
  // queues it for the encoder; blocks only when the encoder is 8 frames behind. Throws
  // RunError when the encoder has failed.
  void add_frame(const Sample& s);
  // Encodes what is queued, writes and closes the file (and the snapshot). Throws RunError.
  void finish();

  int64_t frames_added() const;
  const std::string& codec_name() const;  // the encoder used ("" without a video file)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phrisim
