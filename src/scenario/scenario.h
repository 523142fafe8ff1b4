// The typed scenario: what a YAML file (after extends, --set and the sweep point) says, with
// every default filled in. Loading and validation live in loader.h.
//
// Each room owns the spec of its own block (controllers/controller_spec.h,
// human_models/human_spec.h, sim/sim_spec.h); the scenario only composes them, so the
// dependencies run one way: scenario -> controllers, human_models, sim, never back.
#pragma once
#include <string>

#include "controllers/controller_spec.h"
#include "controllers/game.h"
#include "human_models/human_spec.h"
#include "render/video_spec.h"
#include "sim/sim_spec.h"

namespace phrisim {

// The sim room's part (plant, task, sim, metrics; dof(), output_dt()) comes from SimSetup.
struct Scenario : SimSetup {
  std::string name = "scenario";  // default: the file's stem (if a valid name), else this
  std::string description;        // free text, not used by any computation
  std::string source_file;        // the file it was loaded from (for relative paths)
  Weights weights;
  ControllerSpec controller;
  HumanSpec human;
  VideoSpec video;
};

}  // namespace phrisim
