// phrisim regress: runs scenarios and compares their trajectories (down-sampled) and summaries
// with stored goldens under per-field tolerances kept in the golden files.
//
// Golden of a point: GOLDEN/<name>/<folder>/golden.json (GOLDEN/<name>/golden.json without a
// sweep):
//   {"scenario": NAME, "folder": FOLDER, "resolved_hash": ..., "engine": "linear",
//    "tolerances": {"default": {"rtol": 1e-9, "atol": 1e-12}, "x_1": {...}, "costs/10/J_h": ...},
//    "trajectory": {"stride": 100, "rows": 10001, "columns": ["t", "x_1", ...],
//                   "samples": [[row 0], [row 100], ..., [last row]]},
//    "summary": {"status": "ok", "costs/10/J_h": ..., "controller/K_h/0/0": ..., ...}}
// A field passes when |value - golden| <= atol + rtol |golden| (non-finite values must match
// exactly; strings exactly). Tolerances are looked up by field name, then "default".
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/loader.h"

namespace phrisim {

struct RegressOptions {
  std::filesystem::path golden;
  bool update = false;
  int jobs = 1;
  bool keep = false;  // keep the run's temporary directory
};

// Returns the exit code: 0 every point within tolerance; 1 a deviation or a failed run;
// 2 a golden missing (without --update). Prints the worst deviations by field and time.
int run_regress(const std::vector<LoadedScenario>& files, const RegressOptions& opt);

}  // namespace phrisim
