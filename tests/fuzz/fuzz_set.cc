// Fuzz target: `--set KEY=VALUE` overrides on a fixed base scenario with a sweep. Each input
// line is one override (at most 8). Every error must be an InputError (they name `--set KEY`).
#include <vector>

#include "fuzz_common.h"
#include "scenario/loader.h"

namespace {
const char* kBase =
    "name: fuzz_set\n"
    "plant: {dof: 2, M: [10, 5], D: 25, K: 0}\n"
    "task: {z0: [0, 0, 0, 0], ref_h: [1, 0.5, 0, 0], ref_r: [0.5, 0, 0, 0]}\n"
    "weights: {Qhh: [1, 1, 1e-4, 1e-4], Qrr: [1, 1, 1e-4, 1e-4], Rh: 5e-4, Rr: 5e-4}\n"
    "controller: {type: cgt, alpha: 0.5}\n"
    "human: {model: ideal, noise: {std: 0.1, seed: 3}}\n"
    "sim: {engine: linear, duration: 1, dt: 0.001}\n"
    "metrics: {windows: [0.5, 1]}\n"
    "sweep: {controller.alpha: [0.2, 0.9]}\n";
constexpr size_t kMaxOverrides = 8;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  size_t start = 0;
  while (start <= input.size() && sets.size() < kMaxOverrides) {
    const size_t nl = input.find('\n', start);
    const size_t end = nl == std::string::npos ? input.size() : nl;
    if (end > start) sets.push_back(input.substr(start, end - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  PHRISIM_FUZZ_GUARD("fuzz_set", {
    (void)phrisim::load_scenario_text(kBase, "/nonexistent-fuzz/base.yaml", sets);
  })
  return 0;
}
