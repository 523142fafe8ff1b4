// Each room's check() flags a spec that breaks one of its constraints (so a check lost from a
// room fails here), and the loader reports a room's problem at the FILE:LINE:COL of the key
// it names, with the source line and a caret under it.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "common/error.h"
#include "common/problem.h"
#include "human_models/human_spec.h"
#include "render/video_spec.h"
#include "scenario/loader.h"
#include "sim/sim_spec.h"
#include "support/errors.h"
#include "support/problems.h"

namespace phrisim {
namespace {

using support::key_of;

SimSetup setup() {
  SimSetup s;
  s.plant.M = Mat::Identity(1, 1);
  s.task.ref_h = Vec::Zero(2);
  return s;
}

TEST(SimChecks, EachConstraintIsFlaggedAtItsKey) {
  EXPECT_TRUE(check(setup()).empty());
  SimSetup s = setup();
  s.sim.dt = 20;  // more than the duration
  EXPECT_EQ(key_of(check(s)), "sim.dt");
  s = setup();
  s.sim.duration = 1e6;  // 1e9 steps
  EXPECT_EQ(key_of(check(s)), "sim.duration");
  s = setup();
  s.sim.duration = 1.0005;
  EXPECT_EQ(key_of(check(s)), "sim.duration");
  s = setup();
  s.sim.output_dt = 0.0015;
  EXPECT_EQ(key_of(check(s)), "sim.output_dt");
  s = setup();
  s.sim.output_dt = 3;  // 10 s is not a whole number of 3 s samples
  EXPECT_EQ(key_of(check(s)), "sim.output_dt");
  s = setup();
  s.sim.axes = {"y"};  // axis is x
  EXPECT_EQ(key_of(check(s)), "sim.axes");
  s = setup();
  s.sim.sensor.filter_tau = -1;
  EXPECT_EQ(key_of(check(s)), "sim.sensor.filter_tau");
  s = setup();
  s.sim.sensor.noise_std = kInf;
  EXPECT_EQ(key_of(check(s)), "sim.sensor.noise_std");
  s = setup();
  s.task.ref_h_schedule = {{0.9995, Vec::Zero(2)}, {1.0, Vec::Ones(2)}};  // both on step 1000
  EXPECT_EQ(key_of(check(s)), "task.ref_h_schedule[1][0]");
  s.task.ref_h_schedule = {{10.0, Vec::Zero(2)}};  // the last sample
  EXPECT_EQ(key_of(check(s)), "task.ref_h_schedule[0][0]");
  s.task.ref_h_schedule = {{1.0, Vec::Zero(3)}};
  EXPECT_EQ(key_of(check(s)), "task.ref_h_schedule[0][1]");
}

TEST(SimChecks, AxesInSeveralDof) {
  SimSpec s;
  s.axes = {"x", "rz"};
  EXPECT_TRUE(check_axes(s, 2).empty());
  s.axes = {"x"};
  EXPECT_EQ(key_of(check_axes(s, 2)), "sim.axes");
  s.axes = {"x", "w"};
  EXPECT_EQ(key_of(check_axes(s, 2)), "sim.axes[1]");
  s.axes = {"ry", "ry"};
  EXPECT_EQ(key_of(check_axes(s, 2)), "sim.axes[1]");
  EXPECT_NE(check_axes(s, 2)[0].message.find("appears twice"), std::string::npos);
}

TEST(HumanChecks, EachConstraintIsFlaggedAtItsKey) {
  EXPECT_TRUE(check(HumanSpec{}).empty());
  HumanSpec h;
  h.model = "ioc";  // no fit
  EXPECT_EQ(key_of(check(h)), "model");
  h = HumanSpec{};
  h.noise.std = -1;
  EXPECT_EQ(key_of(check(h)), "noise.std");
  h = HumanSpec{};
  h.belief.alpha = 1.5;
  EXPECT_EQ(key_of(check(h)), "belief.alpha");
  h = HumanSpec{};
  h.gain_scale_schedule = {{1, 2}, {0.5, 3}};
  EXPECT_EQ(key_of(check(h)), "gain_scale");
  h = HumanSpec{};
  h.delay = 20;
  EXPECT_TRUE(check_delay(h, 1e-5).empty());  // 2e6 steps
  EXPECT_EQ(key_of(check_delay(h, 1e-6)), "delay");
  h = HumanSpec{};
  EXPECT_TRUE(check_belief_prior(h.belief, 2).empty());  // not written: the LQR guess
  h.belief.prior_gain = {30, 4.5};
  EXPECT_TRUE(check_belief_prior(h.belief, 1).empty());
  EXPECT_EQ(key_of(check_belief_prior(h.belief, 2)), "belief.prior.gain");
}

TEST(VideoChecks, EachConstraintIsFlaggedAtItsKey) {
  EXPECT_TRUE(check(VideoSpec{}).empty());
  VideoSpec v;
  v.width = 641;
  EXPECT_EQ(key_of(check(v)), "width");
  v = VideoSpec{};
  v.height = 8;
  EXPECT_EQ(key_of(check(v)), "height");
  v = VideoSpec{};
  v.fps = 2000;
  EXPECT_EQ(key_of(check(v)), "fps");
  v = VideoSpec{};
  v.backend = "vulkan";
  EXPECT_EQ(key_of(check(v)), "backend");
  v = VideoSpec{};
  v.quality = "ultra";
  EXPECT_EQ(key_of(check(v)), "quality");
  v = VideoSpec{};
  v.force_scale = 0.0;
  EXPECT_EQ(key_of(check(v)), "force_scale");
}

// How a problem reads at its section: a message that starts with its key is qualified in
// place, any other is prefixed; at the top it is shown as written.
TEST(ProblemText, QualifiesOrPrefixes) {
  EXPECT_EQ(problem_text("video", {"width", "width must be even"}), "video.width must be even");
  EXPECT_EQ(problem_text("controller", {"sharing.update_period", "sharing.update_period must"}),
            "controller.sharing.update_period must");
  EXPECT_EQ(problem_text("controller.switching", {"hysteresis", "threshold +- hysteresis"}),
            "controller.switching: threshold +- hysteresis");
  EXPECT_EQ(problem_text("", {"sim.dt", "sim.dt must"}), "sim.dt must");
  // A key that is only a prefix of the message's first word is not its key.
  EXPECT_EQ(problem_text("video", {"fps", "fpsx is"}), "video: fpsx is");
}

std::string error_of(const std::string& yaml) {
  return support::error_of([&] { (void)load_scenario_text(yaml, "t.yaml"); });
}

// The first line, the echoed source line and the caret line of an error.
struct Shown {
  std::string first, source, caret;
};
Shown shown(const std::string& msg) {
  Shown s;
  std::istringstream in(msg);
  std::getline(in, s.first);
  std::getline(in, s.source);
  std::getline(in, s.caret);
  return s;
}

// The loader puts each room's problem at the key it names: the first line starts with
// FILE:LINE:COL and the caret sits under `at` in the echoed line.
void expect_at(const std::string& yaml, const std::string& position, const std::string& message,
               const std::string& at) {
  const Shown s = shown(error_of(yaml));
  SCOPED_TRACE(yaml + "\n" + s.first);
  EXPECT_EQ(s.first.rfind("t.yaml:" + position + ": error: " + message, 0), 0u);
  ASSERT_NE(s.caret.find('^'), std::string::npos);
  EXPECT_EQ(s.caret.find('^'), s.source.find(at));
}

TEST(RoomProblemsInFiles, AreReportedAtTheKeyTheyName) {
  // controllers: the switching rule's band, at hysteresis (or threshold when hysteresis is
  // not written)
  expect_at("controller:\n  switching: {threshold: 0.9, hysteresis: 0.2}\n", "2:43",
            "controller.switching: threshold +- hysteresis must stay in (0, 1)", "0.2}");
  expect_at("controller:\n  switching: {threshold: 0.97}\n", "2:26",
            "controller.switching: threshold +- hysteresis", "0.97");
  // controllers: the combination of keys, at the block written
  expect_at("controller:\n  type: cgt\n  sharing: {update_period: 0.001}\n", "3:12",
            "controller.sharing needs type: ncgt", "{update");
  expect_at("controller:\n  type: ncgt\n  sharing:\n    update_period: 0.0015\n", "4:20",
            "controller.sharing.update_period must be a whole multiple of the time step dt",
            "0.0015");
  expect_at("controller:\n  energy_tank: {max: 1, initial: 1.5}\n", "2:34",
            "controller.energy_tank.initial must be in [min, max]", "1.5}");
  // controllers: the estimator and the prior gain of the human model (and of the belief)
  expect_at(
      "controller:\n  human_model:\n    source: estimated\n    estimator: {forgetting: 1.5}\n",
      "4:29", "controller.human_model.estimator.forgetting must be in (0, 1] (got 1.5)", "1.5}");
  expect_at("controller:\n  human_model:\n    prior: {gain: [1, 2, 3]}\n", "3:19",
            "controller.human_model.prior.gain must be n x 2n = 1 x 2 (got 3 numbers)", "[1, 2");
  expect_at("human:\n  belief:\n    source: estimated\n    estimator: {forgetting: 2}\n", "4:29",
            "human.belief.estimator.forgetting must be in (0, 1]", "2}");
  expect_at("human:\n  belief:\n    source: estimated\n    prior: {gain: [1]}\n", "4:19",
            "human.belief.prior.gain must be n x 2n = 1 x 2 (got 1 numbers)", "[1]");
  // sim: a grid problem at duration (or dt when duration is not written)
  expect_at("sim:\n  duration: 1.0005\n", "2:13", "sim.duration must be a whole number", "1.0005");
  expect_at("sim:\n  dt: 0.0003\n", "2:7", "sim.duration must be a whole number", "0.0003");
  // sim: an index path, to the time of the second schedule entry
  expect_at("task:\n  ref_h_schedule: [[0.9995, [0.5, 0]], [1, [0.6, 0]]]\n", "2:41",
            "task.ref_h_schedule[1] takes effect at the same step as entry 0", "1, [0.6");
  // video and human
  expect_at("video:\n  width: 640\n  height: 481\n", "3:11", "video.height must be even", "481");
  expect_at("human:\n  delay: 20\nsim: {dt: 0.000001, duration: 1}\n", "2:10",
            "human.delay = 20 s is more than 1e7 steps", "20");
}

}  // namespace
}  // namespace phrisim
