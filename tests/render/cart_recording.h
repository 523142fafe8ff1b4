// The render tests' cart recording, shared by test_render and the render_cart_frame helper
// (which renders it in a child process, with the other GL backend than the test's own).
#pragma once
#include <filesystem>

#include "render/video_recorder.h"

namespace phrisim::test {

// The cart scene with a yellow beacon on a post (its highest object): shows frames are upright.
inline const std::filesystem::path kBeaconScene =
    std::filesystem::path(PHRISIM_TEST_DATA_DIR) / "render" / "cart_with_beacon.xml";

// 1-DOF paper plant, references 1 and 0.5 m, 1 s.
inline Scenario cart_scenario(double duration = 1.0) {
  Scenario sc;
  sc.plant.M = Mat::Constant(1, 1, 10);
  sc.plant.D = Mat::Constant(1, 1, 25);
  sc.plant.K = Mat::Zero(1, 1);
  sc.task.z0 = Vec::Zero(2);
  sc.task.ref_h = (Vec(2) << 1.0, 0.0).finished();
  sc.task.ref_r = (Vec(2) << 0.5, 0.0).finished();
  sc.sim.engine = "linear";
  sc.sim.duration = duration;
  return sc;
}

inline VideoSpec small_spec() {
  VideoSpec v;
  v.enabled = true;
  v.width = 240;
  v.height = 180;
  v.fps = 30;
  v.camera = "side";
  // Arrows under 1 cm, so not drawn, unless a test wants them.
  v.force_scale = 1e6;
  return v;
}

inline Sample cart_sample(double t, double x, double force) {
  Sample s;
  s.t = t;
  s.z = (Vec(2) << x, 0.0).finished();
  s.u_h = Vec::Constant(1, force);
  s.f_meas = s.u_h;
  s.u_r = Vec::Constant(1, -0.5 * force);
  s.alpha = 0.5;
  return s;
}

// Records the cart moving from 0 to `travel` m along the rail over the video (an empty `out`:
// no video, only the snapshot).
inline void record_cart(const std::filesystem::path& out, double travel,
                        const VideoSpec& spec = small_spec(),
                        const std::filesystem::path& snapshot = {}, double snapshot_t = 0) {
  const Scenario sc = cart_scenario();
  VideoRecorder rec(spec, sc, out, (Vec(2) << 0.75, 0.0).finished(),
                    RecorderOptions{kBeaconScene, 0});
  if (!snapshot.empty()) rec.set_snapshot(snapshot_t, snapshot);
  for (double t : VideoRecorder::frame_times(sc.sim.duration, spec.fps)) {
    rec.add_frame(cart_sample(t, travel * t / sc.sim.duration, 20.0 * (1.0 - t)));
  }
  rec.finish();
}

}  // namespace phrisim::test
