// Offscreen rendering of one MuJoCo scene posed from samples, with the overlays of a phrisim
// video: text (time, controller, alpha, forces), force arrows on a fixed scale in front of the
// handle, reference markers, a fading trace of the end-effector path and a strip chart of the
// efforts (render/strip_chart.h). Used on the thread that constructed it (its GL context is
// current there).
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/types.h"
#include "sim/sample.h"

namespace phrisim {

struct RenderSetup {
  std::filesystem::path model;  // MJCF file
  int width = 640, height = 480;
  std::string camera = "side";      // a camera of the model, "track" or "free"
  std::string backend = "osmesa";   // osmesa | egl
  std::string quality = "default";  // default | fast | high
  // How samples pose the scene: `arm` sets the model's joints from Sample::q (in joint order);
  // `cart` sets the first min(n, njnt) joints from the displacements z[0..n).
  enum class Pose { arm, cart } pose = Pose::cart;
  // World directions of the task axes 0..n-1 (at most 3 are drawn); for the UR5 a 1-DOF task
  // along sim.axis of the base frame.
  std::vector<std::array<double, 3>> task_axes;
  // Bodies whose frame the task axes are given in (the first that exists; world otherwise):
  // the UR5's task axes are those of its base.
  std::vector<std::string> axes_frame_bodies;
  // Task-space references drawn as markers, relative to the end effector's start pose: the
  // position parts (first n entries) of ref_h, ref_r and the CGT shared reference (may be empty).
  Vec ref_h, ref_r, shared_ref;
  bool switching = false;  // controller.type: switching (the label shows the active one)
  double duration = 0;     // s: the strip chart's time axis (0: 1 s)
  // N per metre of force arrow (video.force_scale); 0: the largest of |u_h nominal|, |u_h|,
  // |u_r| in the first frame (a step response's peak) makes a kArrowLength arrow.
  double force_scale = 0;
};

// Cameras any scene offers besides its named ones.
inline constexpr const char* kTrackingCamera = "track";  // follows the end effector
inline constexpr const char* kFreeCamera = "free";       // MuJoCo's default free camera

class SceneRenderer {
 public:
  // Throws InputError for a bad size, camera, backend or quality, RunError when the model
  // cannot be loaded or no offscreen context can be made.
  explicit SceneRenderer(const RenderSetup& setup);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const;
  int height() const;
  // The cameras this scene accepts in `RenderSetup::camera`.
  std::vector<std::string> cameras() const;

  // Renders the frame showing sample `s` with its overlays and writes it to `rgb` (width x
  // height x 3 bytes, rows top to bottom). Samples must come in time order (the trace).
  void render(const Sample& s, uint8_t* rgb);
  // Renders the bare scene for `s` (no overlays, no trace update) and reads the pixels back as
  // OpenGL leaves them (bottom row first): the baseline the benchmark compares against.
  void render_bare(const Sample& s, uint8_t* rgb_bottom_up);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Copies a bottom-up RGB image into `top_down` upright.
void flip_rows(const uint8_t* bottom_up, uint8_t* top_down, int width, int height);

}  // namespace phrisim
