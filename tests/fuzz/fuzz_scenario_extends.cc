// Fuzz target: the scenario loader through `extends` on disk. The input is a child file and,
// after a line "#--- base", its base; both are written to a scratch directory (child.yaml,
// base.yaml) and the child is loaded from disk. Without the marker the input is the child and
// the base is a fixed valid scenario. The base may itself say `extends:` (cycles, missing files).
#include "fuzz_common.h"
#include "scenario/loader.h"

namespace {
const char* kFixedBase =
    "name: fuzz_base\n"
    "plant: {dof: 1, M: 10, D: 25, K: 0}\n"
    "task: {z0: [0, 0], ref_h: [1, 0], ref_r: [0.5, 0]}\n"
    "weights: {Qhh: [1, 1e-4], Qhr: 0, Qrh: 0, Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}\n"
    "controller: {type: cgt, alpha: 0.5}\n"
    "sim: {engine: linear, duration: 1, dt: 0.001}\n"
    "metrics: {windows: [0.5, 1]}\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string marker = "#--- base\n";
  const size_t cut = input.find(marker);
  const std::string child = cut == std::string::npos ? input : input.substr(0, cut);
  const std::string base =
      cut == std::string::npos ? std::string(kFixedBase) : input.substr(cut + marker.size());
  const auto child_path = phrisim_fuzz::write_scratch("child.yaml", child);
  phrisim_fuzz::write_scratch("base.yaml", base);
  PHRISIM_FUZZ_GUARD("fuzz_scenario_extends",
                     { (void)phrisim::load_scenario(child_path.string()); })
  return 0;
}
