#include "batch/batch.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <thread>

#include "batch/progress.h"
#include "batch/records.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "runner/runner.h"
#include "runner/stop_signals.h"
#include "sim/mujoco/mujoco_scene.h"

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

Shard parse_shard(const std::string& text) {
  static const std::regex form(R"(^\s*(\d{1,9})\s*/\s*(\d{1,9})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw InputError("--shard " + text + ": error: expected I/N with whole numbers, e.g. 1/4");
  Shard s;
  s.index = std::stoi(m[1]);
  s.count = std::stoi(m[2]);
  s.given = true;
  if (s.count < 1) throw InputError("--shard " + text + ": error: N must be at least 1");
  if (s.index < 1 || s.index > s.count)
    throw InputError("--shard " + text + ": error: I must be in 1.." + std::to_string(s.count) +
                     " (shards are numbered from 1)");
  return s;
}

fs::path point_dir(const fs::path& root, const LoadedScenario& file, const ScenarioPoint& p) {
  return file.has_sweep ? root / file.name / p.folder : root / file.name;
}

int batch_exit_code(const BatchResult& r) {
  if (r.signal) return 128 + r.signal;
  return r.failed ? 1 : 0;
}

namespace {

struct Job {
  size_t file = 0, point = 0;
  fs::path final_dir, tmp_dir;
};

// Runs one point into its temporary folder and renames it into place when complete. Never
// throws: failures become a failed outcome with the reason.
PointOutcome run_job(const Job& job, const ScenarioPoint& point, const PointRecord& record,
                     const RunOptions& opt) {
  PointOutcome failed;
  failed.folder = point.folder;
  try {
    remove_tree(job.tmp_dir);
    const PointOutcome o = run_point(point, job.tmp_dir, opt);
    if (o.interrupted) {  // abandoned: never under a final name, redone by --resume
      remove_tree(job.tmp_dir);
      return o;
    }
    move_into_place(job.tmp_dir, job.final_dir);
    // The index is made from the summary as written, so a resumed batch writes the same one.
    if (auto o = read_complete_point(job.final_dir, record)) return *o;
    throw RunError("cannot read back " + (job.final_dir / "summary.json").string());
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(job.tmp_dir, ec);
    failed.reason = e.what();
  }
  failed.summary = json{{"status", "failed"}, {"reason", failed.reason}};
  return failed;
}

std::vector<std::string> folders_of(const LoadedScenario& f) {
  std::vector<std::string> folders;
  for (const ScenarioPoint& p : f.points) folders.push_back(p.folder);
  return folders;
}

// Two files of one batch with one `name` would share DIR/<name>/ (reserved names are refused
// by the loader, with their line and column).
void check_names(const std::vector<LoadedScenario>& files) {
  std::map<std::string, std::string> seen;  // name -> file
  for (const LoadedScenario& f : files) {
    const auto [it, fresh] = seen.emplace(f.name, f.path);
    if (!fresh)
      throw InputError(f.path + ": error: another file of this batch has the name '" + f.name +
                       "' (" + it->second +
                       "; a batch puts each file's results under DIR/<name>/)");
  }
}

// This shard's points: the complete ones taken as they are under --resume (counted in
// `result`), the others as jobs. An unsharded batch owns each swept file's folder: earlier
// points not of this sweep (or, without --resume, all earlier points) go before anything runs.
struct Plan {
  Outcomes outcomes;
  std::vector<Job> jobs;
  bool needs_ur5 = false;
};

Plan plan_jobs(const std::vector<LoadedScenario>& files, const std::vector<FileRecord>& records,
               const BatchOptions& opt, BatchResult& result) {
  const fs::path& root = opt.out;
  Plan plan;
  plan.outcomes.resize(files.size());
  size_t global = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    plan.outcomes[f].resize(files[f].points.size());
    if (files[f].has_sweep) {
      const fs::path dir = root / files[f].name;
      ensure_directory(dir);
      if (!opt.shard.active())
        prepare_output_dir(dir, files[f].path, folders_of(files[f]), opt.resume);
    }
    for (size_t i = 0; i < files[f].points.size(); ++i, ++global) {
      if (!opt.shard.owns(global)) continue;
      ++result.points;
      const ScenarioPoint& p = files[f].points[i];
      Job job{f, i, point_dir(root, files[f], p), {}};
      job.tmp_dir = point_tmp_dir(job.final_dir);
      remove_tree(job.tmp_dir);  // left by a killed batch
      remove_tree(point_old_dir(job.final_dir));
      if (opt.resume) {
        if (auto o = read_complete_point(job.final_dir, records[f].points[i])) {
          ++result.skipped;
          if (!o->ok) ++result.failed;
          plan.outcomes[f][i] = std::move(*o);
          continue;
        }
      }
      if (p.scenario.sim.engine == "mujoco") plan.needs_ur5 = true;
      plan.jobs.push_back(std::move(job));
    }
  }
  return plan;
}

void write_shard_manifest(const BatchOptions& opt, const std::vector<FileRecord>& records) {
  const fs::path manifest = opt.out / ("shard-" + std::to_string(opt.shard.index) + "-of-" +
                                       std::to_string(opt.shard.count) + ".json");
  json m;
  m["phrisim_shard"] = {{"index", opt.shard.index}, {"count", opt.shard.count}};
  m["files"] = records_to_json(records);
  write_file_atomic(manifest, m.dump(1) + "\n");
}

// Runs the jobs on opt.jobs workers, which take them in order; the calling thread collects the
// outcomes into plan.outcomes, draws the progress and rewrites the indexes (at most once a
// second). A signal (`stop_signal` non-zero) stops new points from starting; the running ones
// stop through run_opt.stop. Returns the number of points done.
size_t run_jobs(const std::vector<LoadedScenario>& files, const std::vector<FileRecord>& records,
                const BatchOptions& opt, const RunOptions& run_opt,
                const std::function<int()>& stop_signal, Plan& plan, BatchResult& result) {
  const std::vector<Job>& jobs = plan.jobs;
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::pair<size_t, PointOutcome>> finished;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  size_t workers_left = std::min<size_t>(std::max(opt.jobs, 1), jobs.size());
  std::vector<std::thread> workers;
  for (size_t w = 0; w < workers_left; ++w)
    workers.emplace_back([&] {
      for (;;) {
        if (stop) break;
        const size_t j = next++;
        if (j >= jobs.size()) break;
        const Job& job = jobs[j];
        PointOutcome o = run_job(job, files[job.file].points[job.point],
                                 records[job.file].points[job.point], run_opt);
        std::lock_guard<std::mutex> lock(mutex);
        finished.emplace_back(j, std::move(o));
        cv.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --workers_left;
      cv.notify_one();
    });

  BatchProgress progress(opt.progress, jobs.size());
  std::vector<bool> dirty(files.size(), false);
  auto last_index = std::chrono::steady_clock::now();
  size_t done = 0, failed_now = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      cv.wait_for(lock, std::chrono::milliseconds(100));
      if (stop_signal() && !stop) stop = true;
      while (!finished.empty()) {
        auto [j, o] = std::move(finished.front());
        finished.pop_front();
        const Job& job = jobs[j];
        if (o.interrupted) continue;  // not done
        ++done;
        if (!o.ok) {
          ++failed_now;
          result.failures.push_back(files[job.file].name +
                                    (o.folder.empty() ? "" : "/" + o.folder) + ": " + o.reason);
        }
        plan.outcomes[job.file][job.point] = std::move(o);
        dirty[job.file] = true;
      }
      lock.unlock();
      progress.update(done, failed_now);
      if (!opt.shard.active() &&
          std::chrono::steady_clock::now() - last_index > std::chrono::seconds(1)) {
        write_indexes(opt.out, records, plan.outcomes, dirty);
        std::fill(dirty.begin(), dirty.end(), false);
        last_index = std::chrono::steady_clock::now();
      }
      lock.lock();
      if (workers_left == 0 && finished.empty()) break;
    }
  }
  for (std::thread& t : workers) t.join();
  progress.finish(done, failed_now);
  result.failed += failed_now;
  return done;
}

}  // namespace

BatchResult run_batch(const std::vector<LoadedScenario>& files, const BatchOptions& opt) {
  check_names(files);
  const std::vector<FileRecord> records = file_records(files);
  const fs::path& root = opt.out;
  ensure_directory(root);
  // One writer per folder: a second batch on it fails (shards sharing a folder lock their own
  // name, and each touches only its points).
  const DirLock lock(root, opt.shard.active()
                               ? ".phrisim-shard-" + std::to_string(opt.shard.index) + "-of-" +
                                     std::to_string(opt.shard.count) + ".lock"
                               : std::string(".phrisim.lock"));
  std::vector<std::pair<std::string, std::string>> names;
  for (const LoadedScenario& f : files) names.emplace_back(f.name, f.path);
  claim_names(root, names);  // refuses a name whose results here came from another file
  remove_stale_temporaries(root);

  BatchResult result;
  Plan plan = plan_jobs(files, records, opt, result);
  if (opt.shard.active()) write_shard_manifest(opt, records);

  RunOptions run_opt;
  if (plan.needs_ur5) run_opt.ur5 = load_ur5_scene();  // one immutable mjModel for every worker
  std::optional<PlotProcess> plotter;                  // imports matplotlib while points run
  if (!opt.shard.active() && opt.plots && !swept_file_names(records).empty())
    plotter.emplace(root, swept_file_names(records));
  // SIGINT/SIGTERM: the running points stop (abandoned, their temporary folders removed), no
  // new point starts; a second signal exits at once.
  std::optional<StopSignals> signals;
  if (opt.handle_signals) {
    signals.emplace();
    run_opt.stop = &signals->flag();
  }
  const std::function<int()> stop_signal = [&] { return signals ? signals->signal() : 0; };
  const size_t done = run_jobs(files, records, opt, run_opt, stop_signal, plan, result);
  result.ran = done;
  result.signal = stop_signal();

  if (!opt.shard.active()) {
    write_indexes(root, records, plan.outcomes, std::vector<bool>(files.size(), true));
    write_report(root, records, plan.outcomes, opt.plots && !result.signal,
                 result.signal == 0 && done == plan.jobs.size(), plotter ? &*plotter : nullptr);
    for (const LoadedScenario& f : files)
      if (f.has_sweep) finish_output_dir(root / f.name, f.path, folders_of(f));
  }
  return result;
}

}  // namespace phrisim
