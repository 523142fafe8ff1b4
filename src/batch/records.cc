#include "batch/records.h"

#include "common/bounded_read.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "batch/batch.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "common/paths.h"

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string read_text_file(const fs::path& path, bool* ok, size_t max_bytes) {
  ReadFailure why = ReadFailure::none;
  std::string text = read_file_bounded(path, max_bytes, &why);
  if (ok) *ok = why == ReadFailure::none;
  return text;
}

std::vector<FileRecord> file_records(const std::vector<LoadedScenario>& files) {
  std::vector<FileRecord> out;
  std::map<std::pair<std::string, std::string>, std::string> inputs;  // (fit, engine) -> hash
  for (const LoadedScenario& f : files) {
    FileRecord r;
    r.name = f.name;
    r.has_sweep = f.has_sweep;
    r.sweep_keys = f.sweep_keys;
    for (const ScenarioPoint& p : f.points) {
      const auto key = std::make_pair(p.scenario.human.fit, p.scenario.sim.engine);
      auto it = inputs.find(key);
      if (it == inputs.end()) it = inputs.emplace(key, point_inputs_hash(p.scenario)).first;
      r.points.push_back({p.folder, p.sweep_values, p.scenario.metrics.windows,
                          text_hash(p.resolved_yaml()), it->second});
    }
    out.push_back(std::move(r));
  }
  return out;
}

json records_to_json(const std::vector<FileRecord>& files) {
  json all = json::array();
  for (const FileRecord& f : files) {
    json jf;
    jf["name"] = f.name;
    jf["has_sweep"] = f.has_sweep;
    jf["sweep_keys"] = f.sweep_keys;
    json points = json::array();
    for (const PointRecord& p : f.points) {
      json jp;
      jp["folder"] = p.folder;
      json sweep = json::array();
      for (const auto& [k, v] : p.sweep_values) sweep.push_back({k, v});
      jp["sweep"] = sweep;
      jp["windows"] = p.windows;
      jp["hash"] = p.resolved_hash;
      if (!p.inputs_hash.empty()) jp["inputs_hash"] = p.inputs_hash;
      points.push_back(jp);
    }
    jf["points"] = points;
    all.push_back(jf);
  }
  return all;
}

std::vector<FileRecord> records_from_json(const json& j, const std::string& where) {
  try {
    std::vector<FileRecord> out;
    for (const json& jf : j.at("files")) {
      FileRecord f;
      f.name = jf.at("name").get<std::string>();
      f.has_sweep = jf.at("has_sweep").get<bool>();
      f.sweep_keys = jf.at("sweep_keys").get<std::vector<std::string>>();
      for (const json& jp : jf.at("points")) {
        PointRecord p;
        p.folder = jp.at("folder").get<std::string>();
        for (const json& kv : jp.at("sweep"))
          p.sweep_values.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
        p.windows = jp.at("windows").get<std::vector<double>>();
        p.resolved_hash = jp.at("hash").get<std::string>();
        if (jp.contains("inputs_hash")) p.inputs_hash = jp.at("inputs_hash").get<std::string>();
        if (p.folder.find('/') != std::string::npos || p.folder.find("..") != std::string::npos)
          throw InputError(where + ": error: bad point folder '" + p.folder + "'");
        f.points.push_back(std::move(p));
      }
      if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == "." ||
          f.name == "..")
        throw InputError(where + ": error: bad scenario name '" + f.name + "'");
      out.push_back(std::move(f));
    }
    return out;
  } catch (const json::exception& e) {
    throw InputError(where + ": error: not a phrisim shard manifest (" + e.what() + ")");
  }
}

fs::path record_point_dir(const fs::path& root, const FileRecord& f, const PointRecord& p) {
  return f.has_sweep ? root / f.name / p.folder : root / f.name;
}

json trim_summary(const json& summary) {
  json t = json::object();
  for (const char* key : {"status", "reason", "costs", "E_u", "settling_time", "overshoot_pct"})
    if (summary.contains(key)) t[key] = summary[key];
  return t;
}

std::optional<PointOutcome> read_complete_point(const fs::path& dir, const PointRecord& p) {
  bool ok = false;
  const std::string summary_text = read_text_file(dir / "summary.json", &ok);
  if (!ok) return std::nullopt;
  const std::string resolved = read_text_file(dir / "scenario.resolved.yaml", &ok);
  if (!ok || text_hash(resolved) != p.resolved_hash) return std::nullopt;
  const json summary = json::parse(summary_text, nullptr, /*allow_exceptions=*/false);
  if (!summary.is_object()) return std::nullopt;
  auto text = [&](const char* key) {
    return summary.contains(key) && summary[key].is_string() ? summary[key].get<std::string>()
                                                             : std::string();
  };
  if (text("inputs_hash") != p.inputs_hash) return std::nullopt;  // the fit or model changed
  const std::string status = text("status");
  if (status == "interrupted" || (status != "ok" && text("failure") == "io")) return std::nullopt;
  PointOutcome o;
  o.folder = p.folder;
  o.ok = status == "ok";
  o.reason = text("reason");
  o.summary = trim_summary(summary);
  return o;
}

namespace {

// The index.csv of the done points of one file, through the runner's own write_index.
void write_file_index(const fs::path& path, const FileRecord& f,
                      const std::vector<std::optional<PointOutcome>>& outcomes) {
  LoadedScenario subset;
  subset.name = f.name;
  subset.has_sweep = f.has_sweep;
  subset.sweep_keys = f.sweep_keys;
  std::vector<PointOutcome> done;
  for (size_t i = 0; i < f.points.size(); ++i) {
    if (!outcomes[i]) continue;
    ScenarioPoint p;
    p.folder = f.points[i].folder;
    p.sweep_values = f.points[i].sweep_values;
    p.scenario.metrics.windows = f.points[i].windows;
    subset.points.push_back(std::move(p));
    done.push_back(*outcomes[i]);
  }
  write_index(subset, done, path);
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string number_cell(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return "";
  return fmt_readable(j[key].get<double>());
}

}  // namespace

PlotProcess::PlotProcess(const fs::path& root, const std::vector<std::string>& names) {
  const fs::path python = "/usr/bin/python3";
  fs::path script;
  try {
    script = data_dir() / "scripts" / "plot_batch.py";
  } catch (const RunError&) {
  }
  std::error_code ec;
  if (!fs::exists(python, ec)) {
    why_ = "/usr/bin/python3 is not installed";
    return;
  }
  if (script.empty() || !fs::exists(script, ec)) {
    why_ = "scripts/plot_batch.py was not found";
    return;
  }
  int sv[2];  // a socket, not a pipe: send(MSG_NOSIGNAL) to a dead child raises no SIGPIPE
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    why_ = "cannot start python";
    return;
  }
  std::vector<std::string> args = {python.string(), script.string(), "--wait-for-go",
                                   root.string()};
  args.insert(args.end(), names.begin(), names.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(sv[0]);
    ::close(sv[1]);
    why_ = "cannot start python";
    return;
  }
  if (pid_ == 0) {
    ::dup2(sv[1], 0);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
    sigset_t none;  // the batch blocks SIGINT/SIGTERM in its threads; the plotter must not
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(sv[1]);
  to_child_ = sv[0];
}

PlotProcess::~PlotProcess() { finish(false, nullptr); }

bool PlotProcess::finish(bool plot, std::string* why) {
  if (pid_ <= 0) {
    if (why) *why = why_;
    return false;
  }
  if (plot) ::send(to_child_, "plot\n", 5, MSG_NOSIGNAL);
  ::close(to_child_);  // without "plot" the script exits at once
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (plot && WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  if (why)
    *why = WIFEXITED(status) && WEXITSTATUS(status) == 3
               ? "matplotlib is not available to /usr/bin/python3"
               : "scripts/plot_batch.py failed";
  return false;
}

std::vector<std::string> swept_file_names(const std::vector<FileRecord>& files) {
  std::vector<std::string> names;
  for (const FileRecord& f : files)
    if (f.has_sweep) names.push_back(f.name);
  return names;
}

void write_indexes(const fs::path& root, const std::vector<FileRecord>& files,
                   const Outcomes& outcomes, const std::vector<bool>& which) {
  for (size_t f = 0; f < files.size(); ++f)
    if (files[f].has_sweep && which[f])
      write_file_index(root / files[f].name / "index.csv", files[f], outcomes[f]);
}

void write_report(const fs::path& root, const std::vector<FileRecord>& files,
                  const Outcomes& outcomes, bool plots, bool complete, PlotProcess* plotter) {
  size_t total = 0, done = 0, failed = 0;
  for (size_t f = 0; f < files.size(); ++f)
    for (const auto& o : outcomes[f]) {
      ++total;
      if (o) ++done;
      if (o && !o->ok) ++failed;
    }
  std::vector<std::string> plotted;
  std::string plot_note;
  if (!plots) {
    plot_note = "Plots: not made (--no-plots).";
  } else if (!complete) {
    plot_note = "Plots: not made (the batch was interrupted).";
  } else {
    const std::vector<std::string> names = swept_file_names(files);
    std::optional<PlotProcess> started_here;
    if (!plotter && !names.empty()) plotter = &started_here.emplace(root, names);
    std::string why;
    if (names.empty()) {
      plot_note = "Plots: none (no file has a sweep).";
    } else if (plotter->finish(true, &why)) {
      std::error_code ec;
      for (const std::string& n : names)
        if (fs::exists(root / "plots" / (n + ".png"), ec)) plotted.push_back(n);
    } else {
      plot_note = "Plots: not made (" + why + ").";
    }
  }

  std::string md = "# Batch report\n\n";
  md += std::to_string(total) + " point(s) in " + std::to_string(files.size()) +
        " file(s): " + std::to_string(done) + " done, " + std::to_string(failed) + " failed" +
        (done < total ? ", " + std::to_string(total - done) + " not run (interrupted)" : "") +
        ".\n";
  for (size_t fi = 0; fi < files.size(); ++fi) {
    const FileRecord& f = files[fi];
    std::vector<std::string> windows;
    for (const PointRecord& p : f.points)
      for (double T : p.windows)
        if (std::find(windows.begin(), windows.end(), fmt_double(T)) == windows.end())
          windows.push_back(fmt_double(T));
    md += "\n## " + md_cell(f.name) + "\n\n";
    if (f.has_sweep) md += "Index: [" + f.name + "/index.csv](" + f.name + "/index.csv)\n\n";
    md += "| folder |";
    for (const std::string& k : f.sweep_keys) md += " " + md_cell(k) + " |";
    md += " status |";
    for (const std::string& w : windows) md += " J_h(" + w + ") | J_r(" + w + ") |";
    md += " E_u | settling_time | overshoot_pct | reason |\n|";
    const size_t cols = 6 + f.sweep_keys.size() + 2 * windows.size();
    for (size_t c = 0; c < cols; ++c) md += "---|";
    md += "\n";
    for (size_t i = 0; i < f.points.size(); ++i) {
      const auto& o = outcomes[fi][i];
      if (!o) continue;
      const PointRecord& p = f.points[i];
      md += "| " + md_cell(p.folder.empty() ? f.name : p.folder) + " |";
      for (const auto& kv : p.sweep_values) md += " " + md_cell(kv.second) + " |";
      const bool diverged = o->summary.contains("status") && o->summary["status"] == "diverged";
      md += o->ok ? " ok |" : diverged ? " **diverged** |" : " **failed** |";
      for (const std::string& w : windows) {
        const json* c = o->summary.contains("costs") && o->summary["costs"].contains(w)
                            ? &o->summary["costs"][w]
                            : nullptr;
        md += " " + (c ? number_cell(*c, "J_h") : "") + " | " + (c ? number_cell(*c, "J_r") : "") +
              " |";
      }
      md += " " + number_cell(o->summary, "E_u") + " | " +
            number_cell(o->summary, "settling_time") + " | " +
            number_cell(o->summary, "overshoot_pct") + " | " + md_cell(o->ok ? "" : o->reason) +
            " |\n";
    }
    if (std::find(plotted.begin(), plotted.end(), f.name) != plotted.end())
      md += "\n![" + f.name + "](plots/" + f.name + ".png)\n";
  }
  if (!plot_note.empty()) md += "\n" + plot_note + "\n";
  write_file_atomic(root / "report.md", md);
}

}  // namespace phrisim
