#include "batch/regress.h"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "batch/batch.h"
#include "batch/records.h"
#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "runner/runner.h"

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr int kTargetSamples = 100;  // stride = rows / 100: about 101 stored rows per point

struct Tolerance {
  double rtol = 0, atol = 0;
};

// Defaults for new goldens: the linear engine is exact up to rounding (1e-9 relative), MuJoCo
// agrees bit for bit per binary only, so it gets room for differently optimised builds.
json default_tolerances(const std::string& engine) {
  json t = json::object();
  if (engine == "mujoco") {
    t["default"] = {{"rtol", 1e-6}, {"atol", 1e-7}};
  } else {
    t["default"] = {{"rtol", 1e-9}, {"atol", 1e-10}};
  }
  // A residual is rounding noise: only its smallness matters.
  t["controller/residual"] = {{"rtol", 0.0}, {"atol", 1e-10}};
  return t;
}

json number_json(double x) {
  if (std::isfinite(x)) return x;
  return fmt_double(x);  // "nan", "inf", "-inf": JSON has no such numbers
}

double json_number(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) return std::strtod(j.get<std::string>().c_str(), nullptr);
  return NAN;  // null: nlohmann writes NaN as null
}

struct Trajectory {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // sampled rows
  size_t total_rows = 0;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// Rows 0, stride, 2 stride, ... and the last row, streamed (two passes when the stride follows
// from the row count): a long trajectory never sits in memory as text.
Trajectory read_trajectory(const fs::path& csv, size_t stride_or_zero) {
  constexpr size_t kMaxLine = 1 << 20;
  constexpr size_t kMaxBytes = size_t{16} << 30;
  Trajectory t;
  std::string line;
  size_t rows = 0;
  {
    BoundedLineReader count(csv, kMaxLine, kMaxBytes);
    if (!count.is_open() || !count.next(line)) return t;
    while (count.next(line))
      if (!line.empty()) ++rows;
    if (!count.error().empty()) return Trajectory{};
  }
  BoundedLineReader in(csv, kMaxLine, kMaxBytes);
  if (!in.next(line)) return t;
  t.columns = split(line);
  t.total_rows = rows;
  const size_t stride =
      stride_or_zero ? stride_or_zero : std::max<size_t>(1, rows / kTargetSamples);
  size_t r = 0;
  while (in.next(line)) {
    if (line.empty()) continue;
    if (r % stride == 0 || r + 1 == rows) {
      std::vector<double> row;
      for (const std::string& c : split(line)) row.push_back(std::strtod(c.c_str(), nullptr));
      t.rows.push_back(std::move(row));
    }
    ++r;
  }
  return t;
}

// summary.json as "a/b/0" -> leaf, without the machine-dependent and free-text parts.
void flatten(const json& j, const std::string& prefix, json& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      const std::string key = prefix.empty() ? k : prefix + "/" + k;
      if (key == "resources" || key == "warnings" || key == "inputs_hash") continue;
      flatten(v, key, out);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "/" + std::to_string(i), out);
  } else {
    out[prefix] = j;
  }
}

// One line per entry at the top levels, arrays of numbers on one line: small diffs in git.
std::string golden_text(const json& g) {
  std::string s = "{\n";
  bool first = true;
  for (const auto& [k, v] : g.items()) {
    s += first ? "" : ",\n";
    first = false;
    s += "  " + json(k).dump() + ": ";
    if (v.is_object() && (k == "tolerances" || k == "summary" || k == "trajectory")) {
      s += "{\n";
      bool f2 = true;
      for (const auto& [k2, v2] : v.items()) {
        s += f2 ? "" : ",\n";
        f2 = false;
        s += "    " + json(k2).dump() + ": ";
        if (k2 == "samples") {
          s += "[\n";
          for (size_t i = 0; i < v2.size(); ++i)
            s += "      " + v2[i].dump() + (i + 1 < v2.size() ? ",\n" : "\n");
          s += "    ]";
        } else {
          s += v2.dump();
        }
      }
      s += "\n  }";
    } else {
      s += v.dump();
    }
  }
  return s + "\n}\n";
}

// The resolved scenario's hash without where the checkout is: the absolute paths the loader
// resolves (the IOC fit, table references) become relative to the scenario file, so a golden
// made in one clone matches in another. The resume records keep the exact hash.
std::string location_free_hash(const LoadedScenario& file, const ScenarioPoint& p) {
  std::string yaml = p.resolved_yaml();
  std::vector<std::string> paths = {p.scenario.human.fit};
  for (const auto* r : {&p.scenario.task.ref_h_traj, &p.scenario.task.ref_r_traj})
    if (r->has_value()) paths.push_back((*r)->file);
  const fs::path base = fs::absolute(file.path).parent_path();
  for (const std::string& path : paths) {
    if (path.empty() || !fs::path(path).is_absolute()) continue;
    const std::string rel = fs::path(path).lexically_relative(base).generic_string();
    for (size_t at = yaml.find(path); at != std::string::npos;
         at = yaml.find(path, at + rel.size()))
      yaml.replace(at, path.size(), rel);
  }
  return text_hash(yaml);
}

json make_golden(const LoadedScenario& file, const ScenarioPoint& p, const fs::path& dir,
                 const json* old) {
  json g;
  g["scenario"] = file.name;
  g["folder"] = p.folder;
  g["resolved_hash"] = location_free_hash(file, p);
  g["engine"] = p.scenario.sim.engine;
  g["tolerances"] = old && old->contains("tolerances") ? (*old)["tolerances"]
                                                       : default_tolerances(p.scenario.sim.engine);
  size_t stride = 0;
  if (old && old->contains("trajectory") && (*old)["trajectory"].contains("stride"))
    stride = (*old)["trajectory"]["stride"].get<size_t>();
  const Trajectory t = read_trajectory(dir / "trajectory.csv", stride);
  json traj;
  traj["stride"] = stride ? stride : std::max<size_t>(1, t.total_rows / kTargetSamples);
  traj["rows"] = t.total_rows;
  traj["columns"] = t.columns;
  json samples = json::array();
  for (const auto& row : t.rows) {
    json r = json::array();
    for (double x : row) r.push_back(number_json(x));
    samples.push_back(r);
  }
  traj["samples"] = samples;
  g["trajectory"] = traj;
  bool ok = false;
  const json summary = json::parse(read_text_file(dir / "summary.json", &ok), nullptr, false);
  json flat = json::object();
  if (ok && summary.is_object()) flatten(summary, "", flat);
  g["summary"] = flat;
  return g;
}

struct Deviation {
  std::string field;
  double t = NAN;  // NaN for summary fields
  std::string got, want;
  double ratio = 0;  // |d| / (atol + rtol |golden|); inf for a mismatch of kind
  double tol = 0;
};

Tolerance tolerance_for(const json& tols, const std::string& field) {
  const json* t = tols.contains(field)       ? &tols[field]
                  : tols.contains("default") ? &tols["default"]
                                             : nullptr;
  Tolerance out;
  if (t) {
    out.rtol = t->value("rtol", 0.0);
    out.atol = t->value("atol", 0.0);
  }
  return out;
}

// A tolerance above 1 (relative or absolute) would pass almost anything: the golden is refused.
void check_tolerances(const json& golden, const fs::path& path) {
  if (!golden.contains("tolerances")) return;
  const json& tols = golden["tolerances"];
  if (!tols.is_object())
    throw InputError(path.string() + ": error: tolerances must be an object of {rtol, atol}");
  for (const auto& [field, t] : tols.items())
    for (const char* key : {"rtol", "atol"}) {
      if (!t.is_object() || !t.contains(key)) continue;
      const json& v = t[key];
      if (!v.is_number() || !(v.get<double>() >= 0 && v.get<double>() <= 1))
        throw InputError(path.string() + ": error: tolerance " + field + "." + key + " = " +
                         v.dump() +
                         " (expected a number in [0, 1]: above 1 almost anything passes)");
    }
}

// Ratio of the deviation to the tolerance (<= 1 passes).
double deviation_ratio(double got, double want, const Tolerance& tol, double* allowed) {
  *allowed = tol.atol + tol.rtol * std::abs(want);
  if (!std::isfinite(got) || !std::isfinite(want)) {
    const bool same = (std::isnan(got) && std::isnan(want)) || got == want;
    return same ? 0 : INFINITY;
  }
  const double d = std::abs(got - want);
  if (d == 0) return 0;
  return *allowed > 0 ? d / *allowed : INFINITY;
}

// Compares one point; returns every field's worst deviation (passing ones too).
std::vector<Deviation> compare(const json& golden, const json& now) {
  std::vector<Deviation> out;
  const json& tols = golden.contains("tolerances") ? golden["tolerances"] : json::object();
  const json& gt = golden["trajectory"];
  const json& nt = now["trajectory"];
  if (gt["columns"] != nt["columns"]) {
    out.push_back(
        {"trajectory columns", NAN, nt["columns"].dump(), gt["columns"].dump(), INFINITY, 0});
  } else if (gt["rows"] != nt["rows"] || gt["samples"].size() != nt["samples"].size()) {
    out.push_back({"trajectory rows", NAN, nt["rows"].dump(), gt["rows"].dump(), INFINITY, 0});
  } else {
    const auto& cols = gt["columns"];
    for (size_t c = 0; c < cols.size(); ++c) {
      const std::string name = cols[c].get<std::string>();
      const Tolerance tol = tolerance_for(tols, name);
      Deviation worst{name, NAN, "", "", -1, 0};
      for (size_t r = 0; r < gt["samples"].size(); ++r) {
        const double want = json_number(gt["samples"][r][c]);
        const double got = json_number(nt["samples"][r][c]);
        double allowed = 0;
        const double ratio = deviation_ratio(got, want, tol, &allowed);
        if (ratio > worst.ratio)
          worst = {
              name,   json_number(nt["samples"][r][0]), fmt_double(got), fmt_double(want), ratio,
              allowed};
      }
      out.push_back(worst);
    }
  }
  const json& gs = golden["summary"];
  const json& ns = now["summary"];
  for (const auto& [field, want] : gs.items()) {
    if (!ns.contains(field)) {
      out.push_back({field, NAN, "(missing)", want.dump(), INFINITY, 0});
      continue;
    }
    const json& got = ns[field];
    if (want.is_string() || want.is_boolean() || got.is_string() || got.is_boolean()) {
      out.push_back({field, NAN, got.dump(), want.dump(), got == want ? 0.0 : INFINITY, 0});
      continue;
    }
    double allowed = 0;
    const double ratio =
        deviation_ratio(json_number(got), json_number(want), tolerance_for(tols, field), &allowed);
    out.push_back(
        {field, NAN, fmt_double(json_number(got)), fmt_double(json_number(want)), ratio, allowed});
  }
  for (const auto& [field, got] : ns.items())
    if (!gs.contains(field)) out.push_back({field, NAN, got.dump(), "(missing)", INFINITY, 0});
  return out;
}

std::string describe(const Deviation& d) {
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, std::isfinite(d.ratio) ? "%.3g" : "inf", d.ratio);
  std::string s = d.field;
  if (std::isfinite(d.t)) s += " at t=" + fmt_double(d.t);
  s += ": " + d.got + " vs golden " + d.want;
  if (d.tol > 0) s += " (tolerance " + fmt_double(d.tol) + ")";
  return s + ", " + ratio + " x tolerance";
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "phrisim-regress-XXXXXX").string();
    if (!::mkdtemp(tmpl.data()))
      throw RunError("cannot create a temporary directory in " +
                     fs::temp_directory_path().string());
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!keep_) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  void keep() { keep_ = true; }

 private:
  fs::path path_;
  bool keep_ = false;
};

}  // namespace

int run_regress(const std::vector<LoadedScenario>& files, const RegressOptions& opt) {
  TempDir tmp;
  if (opt.keep) tmp.keep();
  BatchOptions bopt;
  bopt.out = tmp.path();
  bopt.jobs = opt.jobs;
  bopt.plots = false;
  const BatchResult br = run_batch(files, bopt);
  if (br.signal) return batch_exit_code(br);

  size_t points = 0, deviating = 0, written = 0;
  std::vector<std::string> missing;
  Deviation overall_worst{"", NAN, "", "", -1, 0};
  std::string overall_where;
  for (const LoadedScenario& file : files) {
    for (const ScenarioPoint& p : file.points) {
      ++points;
      const fs::path dir = point_dir(tmp.path(), file, p);
      const fs::path golden_path = point_dir(opt.golden, file, p) / "golden.json";
      const std::string where = file.name + (p.folder.empty() ? "" : "/" + p.folder);
      bool have = false;
      const std::string golden_str = read_text_file(golden_path, &have);
      const json golden = have ? json::parse(golden_str, nullptr, false) : json();
      if (have && !golden.is_object())
        throw InputError(golden_path.string() + ": error: not a JSON golden file");
      if (opt.update) {
        const json g = make_golden(file, p, dir, have ? &golden : nullptr);
        ensure_directory(golden_path.parent_path());
        write_file_atomic(golden_path, golden_text(g));
        ++written;
        continue;
      }
      if (!have) {
        missing.push_back(golden_path.string());
        continue;
      }
      check_tolerances(golden, golden_path);
      const json now = make_golden(file, p, dir, &golden);
      if (golden.value("resolved_hash", "") != now["resolved_hash"])
        std::fprintf(stderr,
                     "regress: note: %s: the scenario differs from the one the golden was made "
                     "from\n",
                     where.c_str());
      std::vector<Deviation> devs = compare(golden, now);
      if (devs.empty())
        throw InputError(golden_path.string() +
                         ": error: the golden holds no trajectory column and no summary field: "
                         "regress would compare nothing (make it with --update)");
      std::sort(devs.begin(), devs.end(),
                [](const Deviation& a, const Deviation& b) { return a.ratio > b.ratio; });
      if (!devs.empty() && devs.front().ratio > overall_worst.ratio) {
        overall_worst = devs.front();
        overall_where = where;
      }
      const size_t bad =
          std::count_if(devs.begin(), devs.end(), [](const Deviation& d) { return d.ratio > 1; });
      if (!bad) continue;
      ++deviating;
      std::fprintf(stderr, "regress: DEVIATION %s: %zu field(s) out of tolerance; worst:\n",
                   where.c_str(), bad);
      for (size_t i = 0; i < std::min<size_t>(bad, 8); ++i)
        std::fprintf(stderr, "  %s\n", describe(devs[i]).c_str());
    }
  }
  if (opt.update) {
    std::printf("regress: %zu golden(s) written under %s\n", written, opt.golden.string().c_str());
    return 0;
  }
  if (!missing.empty()) {
    std::fprintf(stderr, "regress: error: %zu golden(s) missing (make them with --update):\n",
                 missing.size());
    for (size_t i = 0; i < std::min<size_t>(missing.size(), 10); ++i)
      std::fprintf(stderr, "  %s\n", missing[i].c_str());
  }
  if (deviating) {
    tmp.keep();
    std::fprintf(stderr, "regress: outputs of this run kept in %s\n", tmp.path().c_str());
  }
  std::printf("regress: %zu point(s), %zu deviating, %zu golden(s) missing", points, deviating,
              missing.size());
  if (overall_worst.ratio > 0)
    std::printf("; worst: %s: %s", overall_where.c_str(), describe(overall_worst).c_str());
  else if (overall_worst.ratio == 0)
    std::printf("; every compared value equals its golden");
  std::printf("\n");
  if (!missing.empty()) return 2;
  return deviating ? 1 : 0;
}

}  // namespace phrisim
