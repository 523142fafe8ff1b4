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
// Writes root/report.md; with `plots`, first root/plots/<name>.png via scripts/plot_batch.py
// when /usr/bin/python3 with matplotlib is available (a note in the report otherwise).
void write_report(const std::filesystem::path& root, const std::vector<FileRecord>& files,
                  const Outcomes& outcomes, bool plots, bool complete);

// A summary, manifest, golden or resolved scenario: at most `max_bytes` (64 MiB), read with the
// limit enforced while reading. `ok` false (and "") when missing, too large or unreadable.
std::string read_text_file(const std::filesystem::path& path, bool* ok = nullptr,
                           size_t max_bytes = size_t{64} << 20);

}  // namespace phrisim
