// The batch machinery seen from outside: the phrisim binary run as a child process, killed,
// interrupted, sharded and merged; outputs compared file by file with an uninterrupted batch.
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "phrisim-batch-test-XXXXXX").string();
    if (!::mkdtemp(t.data())) std::abort();
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// Starts `phrisim ARGS...` with stdout and stderr into `log`; CI=1 unless `ci` is false.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log, bool ci = true) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (ci)
      ::setenv("CI", "1", 1);
    else
      ::unsetenv("CI");
    std::vector<std::string> all = {PHRISIM_BIN};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

int phrisim(const std::vector<std::string>& args, const fs::path& log, bool ci = true) {
  return wait_exit(spawn(args, log, ci));
}

// Every file of a tree (relative path -> bytes), summary.json without "resources".
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    // phrisim's own bookkeeping (locks, which file made a folder) is not a result.
    if (e.path().filename().string().rfind(".phrisim", 0) == 0) continue;
    std::string data = read(e.path());
    if (e.path().filename() == "summary.json") {
      json j = json::parse(data);
      j.erase("resources");
      data = j.dump(2);
    }
    out[fs::relative(e.path(), root).string()] = data;
  }
  return out;
}

void expect_same_tree(const fs::path& a, const fs::path& b) {
  const auto ta = tree(a), tb = tree(b);
  std::vector<std::string> only_a, only_b, differ;
  for (const auto& [k, v] : ta) {
    auto it = tb.find(k);
    if (it == tb.end())
      only_a.push_back(k);
    else if (it->second != v)
      differ.push_back(k);
  }
  for (const auto& [k, v] : tb)
    if (!ta.count(k)) only_b.push_back(k);
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size() && i < 5; ++i) s += " " + v[i];
    return s;
  };
  EXPECT_TRUE(only_a.empty()) << "only in " << a << ":" << list(only_a);
  EXPECT_TRUE(only_b.empty()) << "only in " << b << ":" << list(only_b);
  EXPECT_TRUE(differ.empty()) << "different:" << list(differ);
  EXPECT_GT(ta.size(), 0u);
}

// No temporary folder or partial file anywhere, and every point folder complete.
void expect_nothing_half_done(const fs::path& root) {
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name.rfind(".tmp-", 0), 0u) << e.path();
    EXPECT_NE(name.rfind(".old-", 0), 0u) << e.path();
    EXPECT_EQ(name.find(".part"), std::string::npos) << e.path();
    if (e.is_directory() && name.find('=') != std::string::npos) {
      EXPECT_TRUE(fs::exists(e.path() / "summary.json")) << e.path() << " has a final name";
    }
  }
}

// A linear sweep of 3 x 3 x 4 = 36 points; the noisy human makes every point a stepped run
// (a few ms each), long enough to be interrupted.
const char* kSweep = R"(name: sweep
plant: {dof: 1, M: 10, D: 25, K: 0}
human: {model: ideal, noise: {std: 0.5, seed: 3}}
sim: {engine: linear, duration: 3, dt: 0.001}
metrics: {windows: [1.5, 3]}
sweep:
  controller.alpha: [0.2, 0.5, 0.8]
  controller.type: [cgt, lqr, ncgt]
  human.noise.seed: [1, 2, 3, 4]
)";

const char* kSmall = R"(name: small
sim: {engine: linear, duration: 2, dt: 0.001}
sweep:
  controller.alpha: [0.3, 0.7]
  controller.type: [cgt, ncgt]
)";

// Folder names in point order (last key fastest), from the sweep's own lists.
std::vector<std::string> sweep_folders() {
  std::vector<std::string> out;
  for (const char* a : {"0.2", "0.5", "0.8"})
    for (const char* t : {"cgt", "lqr", "ncgt"})
      for (const char* s : {"1", "2", "3", "4"})
        out.push_back(std::string("controller.alpha=") + a + ",controller.type=" + t +
                      ",human.noise.seed=" + s);
  return out;
}

std::vector<std::string> index_folders(const fs::path& index) {
  std::istringstream in(read(index));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    const size_t end = line.find("\",");
    out.push_back(line.substr(1, end - 1));
  }
  return out;
}

class Batch : public ::testing::Test {
 protected:
  TempDir tmp;
  fs::path sweep = tmp.path / "sweep.yaml";
  fs::path small = tmp.path / "small.yaml";
  void SetUp() override {
    write(sweep, kSweep);
    write(small, kSmall);
  }
  fs::path log(const std::string& name) { return tmp.path / (name + ".log"); }
  // The uninterrupted reference batch (-j 1) of both files.
  fs::path reference() {
    const fs::path ref = tmp.path / "ref";
    EXPECT_EQ(phrisim({"batch", "--no-plots", "-o", ref, sweep, small}, log("ref")), 0)
        << read(log("ref"));
    return ref;
  }
};

TEST_F(Batch, OneAndTwoWorkersGiveIdenticalFilesInPointOrder) {
  const fs::path ref = reference();
  const fs::path two = tmp.path / "two";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-j", "2", "-o", two, sweep, small}, log("two")), 0)
      << read(log("two"));
  expect_same_tree(ref, two);
  EXPECT_EQ(index_folders(two / "sweep" / "index.csv"), sweep_folders());
  expect_nothing_half_done(two);
  // The serial `run` path of the runner writes the same point folders.
  const fs::path run = tmp.path / "run";
  ASSERT_EQ(phrisim({"run", "-o", run, sweep}, log("run")), 0) << read(log("run"));
  for (const std::string& f : sweep_folders())
    for (const char* file : {"trajectory.csv", "scenario.resolved.yaml"})
      EXPECT_EQ(read(run / f / file), read(two / "sweep" / f / file)) << f << "/" << file;
}

// libav (with every codec's shared libraries) is loaded for a video only: a batch without one
// never maps it, so it does not pay its start-up. The dynamic loader's own account
// (LD_DEBUG=files) names every object it loads, dlopen'ed ones too.
TEST_F(Batch, ABatchWithoutVideoNeverLoadsLibav) {
  ::setenv("LD_DEBUG", "files", 1);
  const int rc = phrisim({"batch", "--no-plots", "-o", tmp.path / "out", sweep}, log("ld"));
  ::unsetenv("LD_DEBUG");
  const std::string ld = read(log("ld"));
  ASSERT_EQ(rc, 0) << ld;
  EXPECT_NE(ld.find("libyaml-cpp"), std::string::npos) << "no loader account:\n" << ld;
  EXPECT_EQ(ld.find("libavcodec"), std::string::npos);
  EXPECT_EQ(ld.find("libavformat"), std::string::npos);
}

TEST_F(Batch, Ur5PointsAreIdenticalWithOneAndTwoWorkers) {
  // Two workers share one mjModel, each point has its own mjData.
  write(tmp.path / "ur5.yaml", std::string("extends: ") + PHRISIM_SOURCE_DIR +
                                   "/scenarios/ur5/experiment.yaml\n" + R"(name: ur5
sim: {duration: 1}
metrics: {windows: [1]}
sweep:
  controller.type: [cgt, ncgt]
  controller.alpha: [0.2, 0.9]
)");
  const fs::path one = tmp.path / "one", two = tmp.path / "two";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-o", one, tmp.path / "ur5.yaml"}, log("one")), 0)
      << read(log("one"));
  ASSERT_EQ(
      phrisim({"batch", "--no-plots", "-j", "2", "-o", two, tmp.path / "ur5.yaml"}, log("two")), 0)
      << read(log("two"));
  expect_same_tree(one, two);
}

TEST_F(Batch, KilledAtRandomMomentsAndResumedEqualsUninterrupted) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path ref = reference();
  const double full_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path out = tmp.path / "killed";
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> when(0.0, full_s);
  for (int k = 0; k < 5; ++k) {
    std::vector<std::string> args = {"batch", "--no-plots", "-j", "2", "-o", out, sweep, small};
    // Without --resume the complete points of the killed runs are redone over their old folders.
    if (k % 2 == 1) args.insert(args.begin() + 1, "--resume");
    const pid_t pid = spawn(args, log("killed"));
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    ::kill(pid, SIGKILL);
    wait_exit(pid);
  }
  ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-j", "2", "-o", out, sweep, small},
                    log("resume")),
            0)
      << read(log("resume"));
  expect_same_tree(ref, out);
  expect_nothing_half_done(out);
}

TEST_F(Batch, ResumeSkipsCompletePointsAndRedoesIncompleteOrChangedOnes) {
  const fs::path out = tmp.path / "out";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-o", out, small}, log("a")), 0);
  ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-o", out, small}, log("b")), 0);
  EXPECT_NE(read(log("b")).find("0 run, 4 already complete"), std::string::npos) << read(log("b"));
  // An incomplete point (no summary.json) is redone, the others are not.
  const fs::path point = out / "small" / "controller.alpha=0.7,controller.type=ncgt";
  fs::remove(point / "summary.json");
  ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-o", out, small}, log("c")), 0);
  EXPECT_NE(read(log("c")).find("1 run, 3 already complete"), std::string::npos) << read(log("c"));
  EXPECT_TRUE(fs::exists(point / "summary.json"));
  // A changed scenario is redone everywhere and ends equal to a fresh batch of it.
  std::string changed = kSmall;
  changed.replace(changed.find("duration: 2"), 11, "duration: 1");
  write(small, changed);
  ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-o", out, small}, log("d")), 0);
  EXPECT_NE(read(log("d")).find("4 run, 0 already complete"), std::string::npos) << read(log("d"));
  const fs::path fresh = tmp.path / "fresh";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-o", fresh, small}, log("e")), 0);
  expect_same_tree(fresh, out);
}

TEST_F(Batch, AFailingPointIsRecordedAndTheOthersGoOn) {
  // An effort weight of 1e-300 is positive (a valid file) but no Riccati solver can use it:
  // those points fail with the solver's reason, the Rh = 5e-4 ones (the paper's) run.
  write(tmp.path / "fail.yaml", R"(name: fail
sim: {engine: linear, duration: 1, dt: 0.001}
sweep:
  controller.type: [cgt, ncgt, lqr]
  weights.Rh: [5e-4, 1e-300]
)");
  const fs::path out = tmp.path / "out";
  const int rc =
      phrisim({"batch", "--no-plots", "-j", "2", "-o", out, tmp.path / "fail.yaml"}, log("fail"));
  const std::string index = read(out / "fail" / "index.csv");
  size_t ok = 0, failed = 0;
  std::istringstream in(index);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.find(",ok,") != std::string::npos) ++ok;
    if (line.find(",failed,") != std::string::npos) {
      ++failed;
      EXPECT_NE(line.back(), ',') << "a failed row needs its reason: " << line;
    }
  }
  EXPECT_EQ(ok + failed, 6u) << index;
  EXPECT_EQ(ok, 3u) << index;
  EXPECT_EQ(failed, 3u) << index;
  EXPECT_NE(index.find("weights.Rh=1e-300\",\"cgt\",\"1e-300\",failed"), std::string::npos)
      << index;
  EXPECT_EQ(rc, 1) << read(log("fail"));
  EXPECT_NE(read(log("fail")).find("batch: error: point failed: fail/"), std::string::npos);
  EXPECT_NE(read(out / "report.md").find("**failed**"), std::string::npos);
  expect_nothing_half_done(out);
}

TEST_F(Batch, ShardsMergedEqualTheUnshardedBatch) {
  const fs::path ref = reference();
  // Three shards into three directories.
  std::vector<std::string> dirs;
  for (int i = 1; i <= 3; ++i) {
    const fs::path d = tmp.path / ("shard" + std::to_string(i));
    ASSERT_EQ(
        phrisim({"batch", "--no-plots", "--shard", std::to_string(i) + "/3", "-o", d, sweep, small},
                log("shard")),
        0)
        << read(log("shard"));
    dirs.push_back(d);
  }
  const fs::path merged = tmp.path / "merged";
  std::vector<std::string> args = {"merge", "--no-plots"};
  args.insert(args.end(), dirs.begin(), dirs.end());
  args.insert(args.end(), {"-o", merged.string()});
  ASSERT_EQ(phrisim(args, log("merge")), 0) << read(log("merge"));
  expect_same_tree(ref, merged);
  // Two shards sharing one directory, merged into another.
  const fs::path shared = tmp.path / "shared";
  for (const char* s : {"2/2", "1/2"})
    ASSERT_EQ(
        phrisim({"batch", "--no-plots", "--shard", s, "-o", shared, sweep, small}, log("shared")),
        0);
  ASSERT_EQ(phrisim({"merge", "--no-plots", shared, "-o", tmp.path / "m2"}, log("m2")), 0)
      << read(log("m2"));
  expect_same_tree(ref, tmp.path / "m2");
}

TEST_F(Batch, MergeRefusesMissingDuplicateMismatchingAndIncompleteShards) {
  const fs::path a = tmp.path / "a", b = tmp.path / "b", other = tmp.path / "other";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "--shard", "1/2", "-o", a, small}, log("a")), 0);
  ASSERT_EQ(phrisim({"batch", "--no-plots", "--shard", "2/2", "-o", b, small}, log("b")), 0);
  ASSERT_EQ(phrisim({"batch", "--no-plots", "--shard", "2/2", "-o", other, sweep}, log("o")), 0);
  const fs::path m = tmp.path / "m";
  EXPECT_EQ(phrisim({"merge", a, "-o", m}, log("m")), 2);
  EXPECT_NE(read(log("m")).find("shard(s) 2 of 2 missing"), std::string::npos) << read(log("m"));
  EXPECT_EQ(phrisim({"merge", a, a, b, "-o", m}, log("m")), 2);
  EXPECT_NE(read(log("m")).find("duplicate shard 1/2"), std::string::npos) << read(log("m"));
  EXPECT_EQ(phrisim({"merge", a, other, "-o", m}, log("m")), 2);
  EXPECT_NE(read(log("m")).find("different batch"), std::string::npos) << read(log("m"));
  EXPECT_EQ(phrisim({"merge", a, tmp.path / "nothing", "-o", m}, log("m")), 2);
  fs::remove(b / "small" / "controller.alpha=0.3,controller.type=ncgt" / "summary.json");
  EXPECT_EQ(phrisim({"merge", a, b, "-o", m}, log("m")), 2);
  EXPECT_NE(read(log("m")).find("missing or incomplete"), std::string::npos) << read(log("m"));
  EXPECT_NE(read(log("m")).find("controller.alpha=0.3,controller.type=ncgt"), std::string::npos);
  EXPECT_FALSE(fs::exists(m / "small" / "index.csv"));
}

TEST_F(Batch, ShardSpecificationsAreValidated) {
  for (const char* bad : {"0/2", "3/2", "1/0", "x", "1/", "-1/2", "1/2/3"}) {
    EXPECT_EQ(phrisim({"batch", "--shard", bad, "-o", tmp.path / "o", small}, log("s")), 2) << bad;
    EXPECT_NE(read(log("s")).find("--shard"), std::string::npos) << read(log("s"));
  }
  // Two files with the same name would share DIR/<name>/.
  EXPECT_EQ(phrisim({"batch", "-o", tmp.path / "o", small, small}, log("dup")), 2);
  EXPECT_NE(read(log("dup")).find("another file of this batch has the name"), std::string::npos);
}

// Waits until at least one point of `root/sweep` is complete (or `pid` ended).
void wait_for_first_point(const fs::path& root, pid_t pid) {
  for (int i = 0; i < 2000; ++i) {
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "the batch ended before the signal";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root / "sweep", ec))
      if (fs::exists(e.path() / "summary.json") && e.path().filename().string()[0] != '.') return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  FAIL() << "no point completed";
}

TEST_F(Batch, SigintAndSigtermStopCleanlyAndResumeCompletes) {
  const fs::path ref = reference();
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path out = tmp.path / ("sig" + std::to_string(sig));
    const pid_t pid = spawn({"batch", "--no-plots", "-o", out, sweep, small}, log("sig"));
    wait_for_first_point(out, pid);
    ::kill(pid, sig);
    EXPECT_EQ(wait_exit(pid), 128 + sig) << read(log("sig"));
    expect_nothing_half_done(out);
    // index.csv lists exactly the complete points, in point order.
    std::vector<std::string> complete;
    for (const std::string& f : sweep_folders())
      if (fs::exists(out / "sweep" / f / "summary.json")) complete.push_back(f);
    EXPECT_EQ(index_folders(out / "sweep" / "index.csv"), complete);
    EXPECT_LT(complete.size(), sweep_folders().size()) << "the signal did not stop the batch";
    ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-o", out, sweep, small}, log("r")), 0);
    expect_same_tree(ref, out);
  }
}

TEST_F(Batch, SecondSignalExitsAtOnceWithoutHalfFolders) {
  const fs::path out = tmp.path / "twice";
  const pid_t pid = spawn({"batch", "--no-plots", "-j", "2", "-o", out, sweep}, log("twice"));
  wait_for_first_point(out, pid);
  ::kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << read(log("twice"));
  // A point being written may stay in its .tmp- folder; no folder under a final name is partial.
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.find('=') != std::string::npos && name[0] != '.') {
      EXPECT_TRUE(fs::exists(e.path() / "summary.json")) << e.path();
    }
  }
  ASSERT_EQ(phrisim({"batch", "--resume", "--no-plots", "-o", out, sweep}, log("r")), 0);
  expect_nothing_half_done(out);
}

TEST_F(Batch, PlainProgressLinesWhenNotATerminal) {
  const fs::path out = tmp.path / "p";
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-o", out, sweep}, log("p"), /*ci=*/false), 0);
  std::istringstream in(read(log("p")));
  std::string line, last;
  int progress_lines = 0;
  while (std::getline(in, line))
    if (line.rfind("batch: ", 0) == 0 && line.find(" points, ") != std::string::npos) {
      ++progress_lines;
      last = line;
      EXPECT_EQ(line.find('\r'), std::string::npos);
    }
  EXPECT_GE(progress_lines, 1);
  EXPECT_LE(progress_lines, 11);  // every 10 %, not every point
  EXPECT_NE(last.find("36/36 points, 0 failed"), std::string::npos) << last;
  // Under CI: only the final line on stdout.
  ASSERT_EQ(phrisim({"batch", "--no-plots", "-o", out, sweep}, log("ci")), 0);
  EXPECT_EQ(read(log("ci")).find(" points, 0 failed,"), std::string::npos) << read(log("ci"));
}

TEST_F(Batch, ReportHasOneRowPerPoint) {
  const fs::path ref = reference();
  const std::string md = read(ref / "report.md");
  size_t rows = 0;
  for (size_t at = md.find("| controller.alpha="); at != std::string::npos;
       at = md.find("| controller.alpha=", at + 1))
    ++rows;
  EXPECT_EQ(rows, 36u + 4u);
  EXPECT_NE(md.find("Plots: not made (--no-plots)."), std::string::npos);
}

TEST_F(Batch, RegressPassesOnItsOwnGoldensAndReportsInjectedDeviations) {
  const fs::path golden = tmp.path / "golden";
  ASSERT_EQ(phrisim({"regress", small, "--golden", golden}, log("g")), 2);  // no goldens yet
  EXPECT_NE(read(log("g")).find("missing"), std::string::npos);
  ASSERT_EQ(phrisim({"regress", small, "--golden", golden, "--update"}, log("u")), 0)
      << read(log("u"));
  ASSERT_EQ(phrisim({"regress", small, "--golden", golden}, log("ok")), 0) << read(log("ok"));
  // Perturb one stored sample of x_1 by 1e-6 relative: far beyond the 1e-9 tolerance.
  const fs::path g = golden / "small" / "controller.alpha=0.3,controller.type=cgt" / "golden.json";
  json j = json::parse(read(g));
  const auto& cols = j["trajectory"]["columns"];
  const size_t x1 = std::find(cols.begin(), cols.end(), "x_1") - cols.begin();
  const std::string t = j["trajectory"]["samples"][7][0].dump();  // shortest form, as printed
  const double x = j["trajectory"]["samples"][7][x1].get<double>();
  ASSERT_NE(x, 0.0);
  j["trajectory"]["samples"][7][x1] = x * (1 + 1e-6);
  write(g, j.dump(1));
  EXPECT_EQ(phrisim({"regress", small, "--golden", golden}, log("dev")), 1);
  const std::string dev = read(log("dev"));
  EXPECT_NE(dev.find("DEVIATION small/controller.alpha=0.3,controller.type=cgt"), std::string::npos)
      << dev;
  EXPECT_NE(dev.find("x_1 at t=" + t + ":"), std::string::npos) << dev;
  // The same deviation within a per-field tolerance kept in the golden passes.
  j["tolerances"]["x_1"] = {{"rtol", 1e-5}, {"atol", 0}};
  write(g, j.dump(1));
  EXPECT_EQ(phrisim({"regress", small, "--golden", golden}, log("tol")), 0) << read(log("tol"));
  // A cost changed in the golden is caught as well.
  j["summary"]["costs/2/J_h"] = j["summary"]["costs/2/J_h"].get<double>() * 1.001;
  write(g, j.dump(1));
  EXPECT_EQ(phrisim({"regress", small, "--golden", golden}, log("cost")), 1);
  EXPECT_NE(read(log("cost")).find("costs/2/J_h"), std::string::npos) << read(log("cost"));
}

}  // namespace
