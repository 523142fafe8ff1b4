#include "render/video_recorder.h"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "common/paths.h"
#include "render/mp4_encoder.h"
#include "render/progress_bar.h"
#include "render/scene_renderer.h"

namespace phrisim {
namespace {

constexpr size_t kQueueFrames = 8;  // frames rendered ahead of the encoder

int64_t frame_count(double duration, double fps) {
  return std::max<int64_t>(1, std::llround(duration * fps));
}

void check_spec(const VideoSpec& spec, const Scenario& sc) {
  throw_problems("video", check(spec));
  if (!(std::isfinite(sc.sim.duration) && sc.sim.duration > 0)) {
    throw InputError("sim.duration: error: a video needs a positive, finite duration");
  }
  if (sc.sim.duration * spec.fps > 1e7) {
    throw InputError("video.fps: error: duration x fps exceeds 1e7 frames");
  }
}

// Position part (first n entries) of a 2n state reference.
Vec positions(const Vec& ref, int n) {
  if (ref.size() >= 2 * n && n > 0) return ref.head(n);
  return ref;
}

RenderSetup make_setup(const VideoSpec& spec, const Scenario& sc, const Vec& shared_ref,
                       const RecorderOptions& opt) {
  RenderSetup r;
  const bool mujoco = sc.sim.engine == "mujoco";
  r.model = !opt.model.empty() ? opt.model
            : mujoco           ? models_dir() / "ur5" / "scene.xml"
                               : models_dir() / "cart" / "scene.xml";
  r.width = spec.width;
  r.height = spec.height;
  r.camera = spec.camera;
  r.backend = spec.backend;
  r.quality = spec.quality;
  r.pose = mujoco ? RenderSetup::Pose::arm : RenderSetup::Pose::cart;
  const int n = sc.dof();
  if (mujoco) {
    // Position axes of the base frame; a rotation axis moves no marker (zero vector).
    const std::vector<std::string> axes =
        n == 1 ? std::vector<std::string>{sc.sim.axis} : sc.sim.axes;
    for (const std::string& a : axes)
      r.task_axes.push_back({a == "x" ? 1.0 : 0.0, a == "y" ? 1.0 : 0.0, a == "z" ? 1.0 : 0.0});
    r.axes_frame_bodies = {"base", "base_link"};
  } else {
    for (int i = 0; i < std::min(n, 3); ++i) {
      r.task_axes.push_back({i == 0 ? 1.0 : 0.0, i == 1 ? 1.0 : 0.0, i == 2 ? 1.0 : 0.0});
    }
  }
  r.ref_h = positions(sc.task.ref_h, n);
  r.ref_r = positions(sc.task.ref_r, n);
  r.shared_ref = positions(shared_ref, n);
  r.switching = sc.controller.switching;
  r.duration = sc.sim.duration;
  r.force_scale = spec.force_scale.value_or(0);
  return r;
}

// A fixed pool of frame buffers cycling between the renderer (free -> filled) and the encoder
// thread (filled -> free): rendering runs at most kQueueFrames ahead of encoding.
class FrameQueue {
 public:
  FrameQueue(size_t frames, size_t bytes) : buffers_(frames, std::vector<uint8_t>(bytes)) {
    for (auto& b : buffers_) free_.push_back(b.data());
  }
  uint8_t* acquire() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !free_.empty(); });
    uint8_t* b = free_.front();
    free_.pop_front();
    return b;
  }
  void push(uint8_t* b) {
    {
      std::lock_guard lock(mutex_);
      filled_.push_back(b);
    }
    cv_.notify_all();
  }
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  // The next filled frame, or nullptr once closed and empty.
  uint8_t* pop() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !filled_.empty() || closed_; });
    if (filled_.empty()) return nullptr;
    uint8_t* b = filled_.front();
    filled_.pop_front();
    return b;
  }
  void release(uint8_t* b) {
    {
      std::lock_guard lock(mutex_);
      free_.push_back(b);
    }
    cv_.notify_all();
  }

 private:
  std::vector<std::vector<uint8_t>> buffers_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<uint8_t*> free_, filled_;
  bool closed_ = false;
};

}  // namespace

std::vector<double> VideoRecorder::frame_times(double duration, double fps) {
  std::vector<double> t(static_cast<size_t>(frame_count(duration, fps)));
  for (size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) / fps;
  return t;
}

struct VideoRecorder::Impl {
  VideoSpec spec;
  double duration;
  int64_t total_frames;
  std::filesystem::path out;
  SceneRenderer renderer;
  std::unique_ptr<Mp4Encoder> encoder;
  std::string codec;
  std::unique_ptr<FrameQueue> queue;
  std::thread worker;
  std::mutex error_mutex;
  std::exception_ptr error;  // the encoder thread's failure
  ProgressBar progress;
  int64_t added = 0;
  bool finished = false;

  bool snapshot_wanted = false, snapshot_done = false;
  double snapshot_time = 0;  // the chosen frame's time
  std::filesystem::path snapshot_png;
  std::vector<uint8_t> scratch;  // the frame when there is no encoder

  Impl(const VideoSpec& s, const Scenario& sc, const std::filesystem::path& out_mp4,
       const Vec& shared_ref, const RecorderOptions& opt)
      : spec((check_spec(s, sc), s)),
        duration(sc.sim.duration),
        total_frames(frame_count(sc.sim.duration, s.fps)),
        out(out_mp4),
        renderer(make_setup(s, sc, shared_ref, opt)),
        progress("video", total_frames, out_mp4.empty() ? 0 : opt.progress) {
    const size_t bytes = static_cast<size_t>(spec.width) * spec.height * 3;
    if (out.empty()) {
      scratch.resize(bytes);
      return;
    }
    try {
      encoder = std::make_unique<Mp4Encoder>(
          out, EncoderSettings{spec.width, spec.height, spec.fps, spec.quality, {}});
    } catch (const RunError& e) {
      throw RunError("video: cannot write " + out.string() + " (" + e.what() + ")");
    }
    codec = encoder->codec_name();
    queue = std::make_unique<FrameQueue>(kQueueFrames, bytes);
    worker = std::thread([this] { encode_loop(); });
  }

  ~Impl() {
    if (!finished) {
      stop_worker();
      encoder.reset();  // removes its temporary
    }
  }

  void encode_loop() {
    bool failed = false;
    while (uint8_t* frame = queue->pop()) {
      if (!failed) {
        try {
          encoder->encode(frame);
        } catch (...) {
          std::lock_guard lock(error_mutex);
          error = std::current_exception();
          failed = true;  // keep draining so the renderer never blocks
        }
      }
      queue->release(frame);
    }
  }

  void stop_worker() {
    if (queue) queue->close();
    if (worker.joinable()) worker.join();
  }

  void rethrow_encoder_error() {
    std::lock_guard lock(error_mutex);
    if (error) std::rethrow_exception(error);
  }

  void add_frame(const Sample& s) {
    if (finished) throw RunError("video: add_frame after finish()");
    rethrow_encoder_error();
    uint8_t* frame = queue ? queue->acquire() : scratch.data();
    try {
      renderer.render(s, frame);
      if (snapshot_wanted && !snapshot_done && s.t >= snapshot_time - 0.5 / spec.fps) {
        write_png(snapshot_png, frame, spec.width, spec.height);
        snapshot_done = true;
      }
    } catch (...) {
      if (queue) queue->release(frame);
      throw;
    }
    if (queue) queue->push(frame);
    ++added;
    progress.update(added);
  }

  void finish() {
    if (finished) return;
    stop_worker();
    rethrow_encoder_error();
    if (encoder) {
      encoder->finish();  // renames the complete MP4 onto `out`
    }
    finished = true;
    progress.finish(added);
    if (snapshot_wanted && !snapshot_done) {
      throw RunError("snapshot: no frame was added at t = " + std::to_string(snapshot_time) + " s");
    }
  }
};

VideoRecorder::VideoRecorder(const VideoSpec& spec, const Scenario& sc,
                             const std::filesystem::path& out_mp4, const Vec& shared_ref,
                             const RecorderOptions& options)
    : impl_(std::make_unique<Impl>(spec, sc, out_mp4, shared_ref, options)) {}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::set_snapshot(double t, const std::filesystem::path& png) {
  if (!(std::isfinite(t) && t >= 0 && t <= impl_->duration)) {
    throw InputError("--snapshot: error: time " + std::to_string(t) + " outside the run [0, " +
                     std::to_string(impl_->duration) + "] s");
  }
  if (png.empty()) throw InputError("--snapshot: error: empty PNG path");
  const int64_t k = std::min<int64_t>(std::llround(t * impl_->spec.fps), impl_->total_frames - 1);
  impl_->snapshot_wanted = true;
  impl_->snapshot_done = false;
  impl_->snapshot_time = static_cast<double>(k) / impl_->spec.fps;
  impl_->snapshot_png = png;
}

void VideoRecorder::add_frame(const Sample& s) { impl_->add_frame(s); }
void VideoRecorder::finish() { impl_->finish(); }
int64_t VideoRecorder::frames_added() const { return impl_->added; }
const std::string& VideoRecorder::codec_name() const { return impl_->codec; }

}  // namespace phrisim
