// The UR5 scene loaded once per test suite, for the MuJoCo tests (one immutable model shared
// by every engine the suite makes).
#pragma once
#include <gtest/gtest.h>

#include <memory>

#include "sim/mujoco/mujoco_scene.h"

namespace phrisim::support {

struct Ur5SceneTest : ::testing::Test {
  static void SetUpTestSuite() { scene = load_ur5_scene(); }
  static void TearDownTestSuite() { scene.reset(); }
  static inline std::shared_ptr<const MujocoScene> scene;
};

}  // namespace phrisim::support
