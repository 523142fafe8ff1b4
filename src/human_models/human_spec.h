// What a scenario's `human:` block says, in the human room's own terms: the model, its noise,
// delay, lag, limits and belief. The scenario composes it; the human never sees a YAML key.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "common/types.h"
#include "controllers/game.h"

namespace phrisim {

struct NoiseSpec {
  double std = 0.0;  // N
  enum class Kind { white, ou } kind = Kind::white;
  double tau = 0.1;  // s, OU correlation time
  uint64_t seed = 1;
};

struct BeliefSpec {
  std::optional<ControllerType> type;  // default: the robot's controller
  std::optional<double> alpha;         // default: the robot's alpha
};

struct HumanSpec {
  std::string model = "ideal";  // ideal | ioc
  std::string fit;  // with model: ioc; absolute path (resolved relative to the file it was
                    // written in; a --set value relative to the working directory); "" = none
  NoiseSpec noise;
  double delay = 0.0;        // s
  double lag = 0.0;          // s
  double saturation = kInf;  // N
  double rate_limit = kInf;  // N/s
  BeliefSpec belief;
};

// The weights an IOC fit gives the human (model: ioc): they replace the scenario's Qhh and Rh.
// Read from the fit file by the scenario room (scenario/ioc_fit_file.h); `source` names the
// file, for messages.
struct FittedWeights {
  Mat Qhh, Rh;
  std::string source;
};

}  // namespace phrisim
