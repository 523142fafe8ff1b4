// Output folders that hold one run's results and nothing stale, that no other scenario file
// can take over, and that are replaced point by point without a moment of mixed contents.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace phrisim {

// Creates `dir` (and its parents); throws RunError naming it when it cannot.
void ensure_directory(const std::filesystem::path& dir);

// Removes `p` and everything below it (nothing when missing); throws RunError naming it.
void remove_tree(const std::filesystem::path& p);

// The temporary and the set-aside siblings of a point folder.
std::filesystem::path point_tmp_dir(const std::filesystem::path& final_dir);
std::filesystem::path point_old_dir(const std::filesystem::path& final_dir);

// Renames the complete folder `tmp` to `final_dir`. An existing `final_dir` is first renamed
// aside (to its `.old-` sibling, removed afterwards), never deleted in place: a kill at any
// moment leaves either the old complete folder, no folder, or the new one under the final name.
void move_into_place(const std::filesystem::path& tmp, const std::filesystem::path& final_dir);

// The marker a run leaves in its folder (`.phrisim-run.json`): the scenario file that made it
// and the point folders it owns.
inline constexpr const char* kRunMarkerName = ".phrisim-run.json";

// Before a run writes into `dir` (already locked): refuses (InputError, exit 2) when `dir` holds
// the results of another scenario file that still exists (the same `name`, easily inherited
// through `extends`); then removes what an earlier run left there, completion claims first
// (index.csv, summary.json), so that a kill at any moment never leaves old results looking
// current. Only names an earlier phrisim run wrote (its marker) or this run writes are removed.
// With `keep_listed` (batch --resume) the earlier point folders named in `folders` stay, for the
// resume to judge; every other earlier point folder goes.
void prepare_output_dir(const std::filesystem::path& dir, const std::string& source,
                        const std::vector<std::string>& folders, bool keep_listed);

// After the run: the marker lists exactly this run's point folders.
void finish_output_dir(const std::filesystem::path& dir, const std::string& source,
                       const std::vector<std::string>& folders);

// A batch root's claim of each file's name (`.phrisim-names.json`): refuses (InputError) a
// file whose name already belongs to another existing file's results there, else records it.
void claim_names(const std::filesystem::path& root,
                 const std::vector<std::pair<std::string, std::string>>& name_and_source);

// Removes temporaries (AtomicFile's NAME.part-XXXXXX) that a killed process left in `dir`.
void remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace phrisim
