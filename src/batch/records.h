// What a batch knows about its files and points independently of the loaded scenarios, so that
// a batch and a merge of its shards write index.csv and report.md through the same code.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/output_dir.h"
#include "runner/runner.h"
#include "scenario/loader.h"

namespace phrisim {

struct PointRecord {
  std::string folder;
  std::vector<std::pair<std::string, std::string>> sweep_values;
  std::vector<double> windows;
  std::string resolved_hash;  // text_hash(resolved_yaml)
  std::string inputs_hash;    // point_inputs_hash: the fit file's and model's content
};

struct FileRecord {
  std::string name;
  bool has_sweep = false;
  std::vector<std::string> sweep_keys;
  std::vector<PointRecord> points;
};

std::vector<FileRecord> file_records(const std::vector<LoadedScenario>& files);
nlohmann::ordered_json records_to_json(const std::vector<FileRecord>& files);
// Throws InputError naming `where` when the JSON is not a batch description.
std::vector<FileRecord> records_from_json(const nlohmann::ordered_json& j,
                                          const std::string& where);

std::filesystem::path record_point_dir(const std::filesystem::path& root, const FileRecord& f,
                                       const PointRecord& p);

// The outcome of a complete point folder as its summary.json says (the form index.csv uses, so
// that a resumed batch writes the same index as an uninterrupted one). nullopt when the folder
// is not complete, when its resolved scenario or its inputs (fit file, model) differ from `p`,
// or when it stopped for a reason that a re-run may not meet (interrupted, or an I/O failure:
// disk full, file limit, no video backend). A numerical failure is complete: it stays failed.
std::optional<PointOutcome> read_complete_point(const std::filesystem::path& dir,
                                                const PointRecord& p);
// Keeps only the summary fields index.csv and report.md use (bounded memory on big batches).
nlohmann::ordered_json trim_summary(const nlohmann::ordered_json& summary);

// Outcomes per file, per point (nullopt: not done).
using Outcomes = std::vector<std::vector<std::optional<PointOutcome>>>;

// Writes root/<name>/index.csv (files with a sweep) with the done points, in point order.
void write_indexes(const std::filesystem::path& root, const std::vector<FileRecord>& files,
                   const Outcomes& outcomes, const std::vector<bool>& which);
// scripts/plot_batch.py ROOT NAME... started early (before the points run), so that its
// matplotlib import, most of its time, overlaps them: it plots when finish(true) tells it to
// and exits without plotting otherwise (finish(false), or the destructor).
class PlotProcess {
 public:
  PlotProcess(const std::filesystem::path& root, const std::vector<std::string>& names);
  ~PlotProcess();
  PlotProcess(const PlotProcess&) = delete;
  PlotProcess& operator=(const PlotProcess&) = delete;
  // True when it plotted; else `why` says why not. Only the first call does anything.
  bool finish(bool plot, std::string* why);

 private:
  int pid_ = -1, to_child_ = -1;
  std::string why_;  // why it could not be started
};
// The files of the batch with a sweep: the ones plotted.
std::vector<std::string> swept_file_names(const std::vector<FileRecord>& files);

// Writes root/report.md; with `plots`, first root/plots/<name>.png via scripts/plot_batch.py
// (`plotter` when the batch started it, else started here) when /usr/bin/python3 with
// matplotlib is available (a note in the report otherwise).
void write_report(const std::filesystem::path& root, const std::vector<FileRecord>& files,
                  const Outcomes& outcomes, bool plots, bool complete,
                  PlotProcess* plotter = nullptr);

// A summary, manifest, golden or resolved scenario: at most `max_bytes` (64 MiB), read with the
// limit enforced while reading. `ok` false (and "") when missing, too large or unreadable.
std::string read_text_file(const std::filesystem::path& path, bool* ok = nullptr,
                           size_t max_bytes = size_t{64} << 20);

}  // namespace phrisim
