// Batches at scale: every point of several scenario files on a pool of worker threads, each
// point written in a temporary folder and renamed into place when complete, resumable after a
// kill, stoppable by SIGINT/SIGTERM, and shardable across machines (merge joins the shards).
// See docs/batch.md for the layout and the guarantees.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/loader.h"

namespace phrisim {

// --shard I/N: shard `index` (1-based) of `count`; point g (0-based over all points of all
// files, in order) belongs to shard (g mod count) + 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool given = false;  // --shard was given (1/1 too: it then writes a manifest for merge)
  bool active() const { return given || count > 1 || index != 1; }
  bool owns(size_t global_point) const {
    return static_cast<int>(global_point % static_cast<size_t>(count)) + 1 == index;
  }
};

// Parses "I/N" (1 <= I <= N, N >= 1). Throws InputError naming `--shard` otherwise.
Shard parse_shard(const std::string& text);

enum class ProgressMode { automatic, bar, lines, quiet };

struct BatchOptions {
  std::filesystem::path out = "results";
  int jobs = 1;
  bool resume = false;
  Shard shard;
  ProgressMode progress = ProgressMode::automatic;  // automatic: bar on a terminal, lines else
  bool plots = true;           // report.md plots through scripts/plot_batch.py when available
  bool handle_signals = true;  // SIGINT/SIGTERM stop cleanly (only from the main thread)
};

struct BatchResult {
  size_t points = 0;                  // points of this run (this shard's)
  size_t ran = 0;                     // simulated now
  size_t skipped = 0;                 // complete already (--resume)
  size_t failed = 0;                  // failed (status "failed" or not written)
  std::vector<std::string> failures;  // "NAME/FOLDER: reason"
  int signal = 0;                     // SIGINT or SIGTERM when stopped by one, else 0
};

// Runs the points of `files` (already loaded, in this order). Throws InputError when two files
// share a name or a name is reserved; RunError when the output directory cannot be written.
// Point failures are counted in the result, never thrown.
BatchResult run_batch(const std::vector<LoadedScenario>& files, const BatchOptions& opt);

// Exit code of a batch: 130/143 when stopped by SIGINT/SIGTERM, 1 when a point failed, else 0.
int batch_exit_code(const BatchResult& r);

struct MergeResult {
  size_t shards = 0;
  size_t points = 0;
  size_t failed = 0;
};

// Joins the outputs of shards 1..N (their `shard-I-of-N.json` manifests, found in `dirs`; one
// directory may hold several) into `out`: the point folders (hard links, else copies), index.csv
// per file and report.md, equal to the unsharded batch. Throws InputError for missing,
// duplicate or mismatching shards or points, with what to do; RunError when writing fails.
MergeResult merge_shards(const std::vector<std::filesystem::path>& dirs,
                         const std::filesystem::path& out, bool plots);

// The folder of point `p` of `file` under the batch root, and its temporary sibling.
std::filesystem::path point_dir(const std::filesystem::path& root, const LoadedScenario& file,
                                const ScenarioPoint& p);

}  // namespace phrisim
