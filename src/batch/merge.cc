// phrisim merge: joins the outputs of `batch --shard I/N` runs into one batch output.
#include <algorithm>
#include <map>
#include <regex>

#include "batch/batch.h"
#include "batch/records.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "runner/runner.h"

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

struct ShardManifest {
  fs::path dir, file;
  int index = 0, count = 0;
  json files;  // the batch description, compared between shards
};

std::vector<ShardManifest> find_manifests(const std::vector<fs::path>& dirs) {
  static const std::regex name(R"(^shard-(\d+)-of-(\d+)\.json$)");
  std::vector<ShardManifest> found;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw InputError(dir.string() + ": error: not a directory (expected a shard's output)");
    size_t in_dir = 0;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    for (const fs::path& p : entries) {
      std::smatch m;
      const std::string fname = p.filename().string();
      if (!std::regex_match(fname, m, name)) continue;
      bool ok = false;
      const std::string text = read_text_file(p, &ok);
      const json j = json::parse(text, nullptr, false);
      if (!ok || !j.is_object() || !j.contains("phrisim_shard") || !j.contains("files"))
        throw InputError(p.string() + ": error: not a phrisim shard manifest");
      ShardManifest s;
      s.dir = dir;
      s.file = p;
      try {
        s.index = j["phrisim_shard"].at("index").get<int>();
        s.count = j["phrisim_shard"].at("count").get<int>();
      } catch (const json::exception&) {
        throw InputError(p.string() + ": error: not a phrisim shard manifest");
      }
      if (fname != "shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) + ".json")
        throw InputError(p.string() + ": error: the manifest's shard does not match its name");
      s.files = j["files"];
      found.push_back(std::move(s));
      ++in_dir;
    }
    if (in_dir == 0)
      throw InputError(dir.string() +
                       ": error: no shard manifest (shard-I-of-N.json) in this directory: is it "
                       "the output of `phrisim batch --shard I/N`?");
  }
  return found;
}

// Where two batch descriptions first differ, for the message.
std::string first_difference(const std::vector<FileRecord>& a, const std::vector<FileRecord>& b) {
  if (a.size() != b.size())
    return std::to_string(a.size()) + " file(s) against " + std::to_string(b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    if (a[f].name != b[f].name) return "file " + a[f].name + " against " + b[f].name;
    if (a[f].points.size() != b[f].points.size())
      return "file " + a[f].name + " has " + std::to_string(a[f].points.size()) +
             " points against " + std::to_string(b[f].points.size());
    for (size_t i = 0; i < a[f].points.size(); ++i) {
      const PointRecord &p = a[f].points[i], &q = b[f].points[i];
      if (p.folder != q.folder) return "point " + p.folder + " against " + q.folder;
      if (p.resolved_hash != q.resolved_hash)
        return "file " + a[f].name + " point '" + p.folder + "' has a different resolved scenario";
    }
    if (a[f].sweep_keys != b[f].sweep_keys) return "file " + a[f].name + " sweep keys";
  }
  return "point details";
}

bool same_path(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

// Hard-links (else copies) every file of `from` into `to` (created), recursively.
void link_tree(const fs::path& from, const fs::path& to) {
  ensure_directory(to);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(from, ec)) {
    const fs::path target = to / e.path().filename();
    if (e.is_directory()) {
      link_tree(e.path(), target);
      continue;
    }
    fs::create_hard_link(e.path(), target, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(e.path(), target, fs::copy_options::overwrite_existing, ec);
      if (ec)
        throw RunError("cannot copy " + e.path().string() + " to " + target.string() + ": " +
                       ec.message());
    }
  }
  if (ec) throw RunError("cannot read " + from.string() + ": " + ec.message());
}

}  // namespace

MergeResult merge_shards(const std::vector<fs::path>& dirs, const fs::path& out, bool plots) {
  std::vector<ShardManifest> shards = find_manifests(dirs);
  const int count = shards.front().count;
  std::map<int, const ShardManifest*> by_index;
  const std::vector<FileRecord> records =
      records_from_json(json{{"files", shards.front().files}}, shards.front().file.string());
  for (const ShardManifest& s : shards) {
    if (s.count != count)
      throw InputError(s.file.string() + ": error: shard of " + std::to_string(s.count) +
                       " shards, but " + shards.front().file.string() + " is one of " +
                       std::to_string(count));
    if (auto [it, fresh] = by_index.emplace(s.index, &s); !fresh)
      throw InputError(s.file.string() + ": error: duplicate shard " + std::to_string(s.index) +
                       "/" + std::to_string(count) + " (also " + it->second->file.string() +
                       "): give each shard once");
    if (s.files != shards.front().files) {
      const auto other = records_from_json(json{{"files", s.files}}, s.file.string());
      throw InputError(s.file.string() + ": error: describes a different batch than " +
                       shards.front().file.string() + " (" + first_difference(records, other) +
                       "): shards must come from the same scenario files and options");
    }
  }
  std::string missing;
  for (int i = 1; i <= count; ++i)
    if (!by_index.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw InputError("merge: error: shard(s) " + missing + " of " + std::to_string(count) +
                     " missing: run `phrisim batch --shard I/" + std::to_string(count) +
                     " ...` for each and give every shard's output directory");

  // Every point complete in its own shard's output, with the resolved scenario it was made for.
  Outcomes outcomes(records.size());
  std::vector<std::string> incomplete;
  size_t global = 0, incomplete_count = 0;
  MergeResult result;
  result.shards = shards.size();
  for (size_t f = 0; f < records.size(); ++f) {
    outcomes[f].resize(records[f].points.size());
    for (size_t i = 0; i < records[f].points.size(); ++i, ++global) {
      const int owner = static_cast<int>(global % static_cast<size_t>(count)) + 1;
      const ShardManifest& s = *by_index.at(owner);
      const PointRecord& p = records[f].points[i];
      const fs::path dir = record_point_dir(s.dir, records[f], p);
      outcomes[f][i] = read_complete_point(dir, p);
      if (!outcomes[f][i]) {
        if (++incomplete_count <= 10)
          incomplete.push_back(dir.string() + " (shard " + std::to_string(owner) + ")");
        continue;
      }
      ++result.points;
      if (!outcomes[f][i]->ok) ++result.failed;
    }
  }
  if (incomplete_count) {
    std::string msg =
        "merge: error: " + std::to_string(incomplete_count) + " point(s) missing or incomplete:";
    for (const std::string& s : incomplete) msg += "\n  " + s;
    if (incomplete_count > incomplete.size()) msg += "\n  ...";
    msg +=
        "\nrerun those shards with `phrisim batch --resume --shard I/N ...` into the same "
        "directories, then merge again";
    throw InputError(msg);
  }

  ensure_directory(out);
  const DirLock lock(out);  // no batch or other merge writes into `out` meanwhile
  global = 0;
  for (size_t f = 0; f < records.size(); ++f) {
    for (size_t i = 0; i < records[f].points.size(); ++i, ++global) {
      const int owner = static_cast<int>(global % static_cast<size_t>(count)) + 1;
      const PointRecord& p = records[f].points[i];
      const fs::path from = record_point_dir(by_index.at(owner)->dir, records[f], p);
      const fs::path to = record_point_dir(out, records[f], p);
      if (same_path(from, to)) continue;
      const fs::path tmp = point_tmp_dir(to);
      std::error_code ec;
      fs::remove_all(tmp, ec);
      link_tree(from, tmp);
      move_into_place(tmp, to);
    }
  }
  write_indexes(out, records, outcomes, std::vector<bool>(records.size(), true));
  write_report(out, records, outcomes, plots, true);
  return result;
}

}  // namespace phrisim
