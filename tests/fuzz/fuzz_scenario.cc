// Fuzz target: the scenario loader on text in memory (a file name that does not exist, so every
// `extends` or `human.fit` must fail cleanly). Properties beyond "no crash": every error is an
// InputError, and every point that loads round-trips through its resolved YAML bit for bit.
#include "fuzz_common.h"
#include "scenario/loader.h"

namespace {

// Reloading resolved_yaml must give the same scenario (loader.h promises it); only the first
// points are checked so that a large sweep does not dominate the run time.
void check_round_trip(const phrisim::LoadedScenario& sc) {
  constexpr size_t kChecked = 2;
  for (size_t i = 0; i < sc.points.size() && i < kChecked; ++i) {
    const phrisim::ScenarioPoint& p = sc.points[i];
    phrisim::LoadedScenario again;
    try {
      again = phrisim::load_scenario_text(p.resolved_yaml(), "/nonexistent-fuzz/resolved.yaml");
    } catch (const std::exception& e) {
      phrisim_fuzz::property_failed("fuzz_scenario", std::string("resolved YAML does not load: ") +
                                                         e.what() + "\n--- resolved ---\n" +
                                                         p.resolved_yaml());
    }
    if (again.points.size() != 1)
      phrisim_fuzz::property_failed("fuzz_scenario", "resolved YAML has a sweep");
    const std::string diff = phrisim::scenario_difference(p.scenario, again.points[0].scenario);
    if (!diff.empty())
      phrisim_fuzz::property_failed("fuzz_scenario", "round trip changed: " + diff);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  PHRISIM_FUZZ_GUARD("fuzz_scenario", {
    const phrisim::LoadedScenario sc =
        phrisim::load_scenario_text(text, "/nonexistent-fuzz/scenario.yaml");
    check_round_trip(sc);
  })
  return 0;
}
