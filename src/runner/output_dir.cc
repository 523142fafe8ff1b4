#include "runner/output_dir.h"

#include <sys/stat.h>

#include <set>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/bounded_read.h"
#include "common/error.h"

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kNamesMarker = ".phrisim-names.json";
constexpr size_t kMarkerMaxBytes = size_t{64} << 20;  // 100k folders take about 3 MB

// The marker's JSON, or null when it is missing, too large or not JSON (then it is ignored:
// phrisim rewrites it, it never trusts it for more than which folders to clear).
json read_marker(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return nullptr;  // no symlink
  ReadFailure why = ReadFailure::none;
  const std::string text = read_file_bounded(path, kMarkerMaxBytes, &why);
  if (why != ReadFailure::none) return nullptr;
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : json(nullptr);
}

std::string canonical_source(const std::string& source) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(source, ec), ec);
  return ec ? source : p.string();
}

// True when `recorded` names an existing file other than `source`.
bool another_existing_file(const std::string& recorded, const std::string& source) {
  if (recorded.empty() || recorded == source) return false;
  std::error_code ec;
  if (!fs::exists(recorded, ec)) return false;  // moved or deleted: its results are orphans
  return !fs::equivalent(recorded, source, ec);
}

void remove_file(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(p, ec))) return;  // not ours to remove
  fs::remove(p, ec);
  if (ec) throw RunError("cannot remove " + p.string() + ": " + ec.message());
}

// A folder name a marker may list: one plain path component (never "..", never absolute).
bool plain_component(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && s.find('/') == std::string::npos &&
         s.find('\0') == std::string::npos;
}

void write_marker(const fs::path& dir, const std::string& source,
                  const std::vector<std::string>& folders) {
  json m;
  m["source"] = source;
  m["folders"] = folders;
  write_file_atomic(dir / kRunMarkerName, m.dump() + "\n");
}

}  // namespace

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RunError("cannot create output directory " + dir.string() + ": " +
                   (ec ? ec.message() : "not a directory"));
}

void remove_tree(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw RunError("cannot remove " + p.string() + ": " + ec.message());
}

fs::path point_tmp_dir(const fs::path& final_dir) {
  return final_dir.parent_path() / (".tmp-" + final_dir.filename().string());
}

fs::path point_old_dir(const fs::path& final_dir) {
  return final_dir.parent_path() / (".old-" + final_dir.filename().string());
}

void move_into_place(const fs::path& tmp, const fs::path& final_dir) {
  const fs::path old = point_old_dir(final_dir);
  std::error_code ec;
  fs::remove_all(old, ec);
  if (fs::exists(fs::symlink_status(final_dir, ec))) {
    fs::rename(final_dir, old, ec);
    if (ec) throw RunError("cannot move " + final_dir.string() + " aside: " + ec.message());
  }
  fs::rename(tmp, final_dir, ec);
  if (ec)
    throw RunError("cannot move " + tmp.string() + " to " + final_dir.string() + ": " +
                   ec.message());
  fs::remove_all(old, ec);
}

namespace {
// A point folder goes in one atomic step: renamed to its `.old-` sibling, then removed. Removed
// in place, a kill part-way could leave its summary.json (the completion claim --resume
// trusts) without the trajectory that remove_all happened to delete first.
void remove_point_folder(const fs::path& final_dir) {
  const fs::path old = point_old_dir(final_dir);
  remove_tree(old);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_dir, ec))) {
    fs::rename(final_dir, old, ec);
    if (ec) throw RunError("cannot move " + final_dir.string() + " aside: " + ec.message());
  }
  remove_tree(old);
}
}  // namespace

void prepare_output_dir(const fs::path& dir, const std::string& source_file,
                        const std::vector<std::string>& folders, bool keep_listed) {
  const std::string source = canonical_source(source_file);
  const json old = read_marker(dir / kRunMarkerName);
  if (old.is_object() && old.contains("source") && old["source"].is_string()) {
    const std::string recorded = old["source"].get<std::string>();
    if (another_existing_file(recorded, source))
      throw InputError(source_file + ": error: " + dir.string() + " holds the results of " +
                       recorded +
                       ", another file with the same name (choose another `name` or output "
                       "folder, or remove " +
                       dir.string() + ")");
  }
  // Earlier point folders: the marker's list, and this run's own names.
  std::set<std::string> earlier(folders.begin(), folders.end());
  if (old.is_object() && old.contains("folders") && old["folders"].is_array())
    for (const json& f : old["folders"])
      if (f.is_string() && plain_component(f.get<std::string>())) earlier.insert(f);
  std::vector<std::string> owned(earlier.begin(), earlier.end());
  write_marker(dir, source, owned);  // so that a kill during the clearing leaves them listed

  // Only names an earlier phrisim run wrote (it left a marker) or this run will write: a file of
  // the user's own under such a name in a folder phrisim never wrote stays.
  const bool earlier_run = old.is_object();
  const bool sweep = !folders.empty();
  if (earlier_run || sweep) remove_file(dir / "index.csv");
  if (earlier_run || !sweep)
    for (const char* file :
         {"summary.json", "trajectory.csv", "scenario.resolved.yaml", "video.mp4"})
      remove_file(dir / file);
  const std::set<std::string> wanted(folders.begin(), folders.end());
  for (const std::string& f : earlier) {
    if (keep_listed && wanted.count(f)) continue;
    remove_point_folder(dir / f);
    remove_tree(point_tmp_dir(dir / f));
  }
  remove_stale_temporaries(dir);
}

void finish_output_dir(const fs::path& dir, const std::string& source_file,
                       const std::vector<std::string>& folders) {
  write_marker(dir, canonical_source(source_file), folders);
}

void claim_names(const fs::path& root,
                 const std::vector<std::pair<std::string, std::string>>& name_and_source) {
  json names = read_marker(root / kNamesMarker);
  if (!names.is_object()) names = json::object();
  for (const auto& [name, source_file] : name_and_source) {
    const std::string source = canonical_source(source_file);
    if (names.contains(name) && names[name].is_string() &&
        another_existing_file(names[name].get<std::string>(), source))
      throw InputError(
          source_file + ": error: " + (root / name).string() + " holds the results of " +
          names[name].get<std::string>() + ", another file with the same name '" + name +
          "' (choose another `name` or output folder, or remove " + (root / name).string() + ")");
    names[name] = source;
  }
  write_file_atomic(root / kNamesMarker, names.dump(1) + "\n");
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(kTempMarker);
    if (at == std::string::npos || at + kTempMarker.size() + 6 != name.size()) continue;
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

}  // namespace phrisim
