// Reliability, one test per class of fault (issue 13), all through the phrisim binary:
// hijacked output paths, results destroyed by another file or process, resume that misses a
// changed input, slow stops, SIGPIPE, unchecked writes, unbounded readers.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Proc {
  int code = -1;  // exit code, -1 when killed
  int signal = 0;
  long max_rss_kb = 0;
  std::string out, err;
};

class Reliability : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("phrisim_rel_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // A small linear scenario; `extra` is appended (YAML).
  fs::path scenario(const std::string& file, const std::string& name, double duration = 1,
                    const std::string& extra = "") {
    return write(file, "name: " + name +
                           "\n"
                           "controller: {type: cgt, alpha: 0.5}\n"
                           "sim: {engine: linear, duration: " +
                           std::to_string(duration) +
                           ", dt: 0.001}\n"
                           "metrics: {windows: [" +
                           std::to_string(duration) + "]}\n" + extra);
  }
  // Starts phrisim with `args`; stdout and stderr to files (or `stdout_path`).
  pid_t start(const std::vector<std::string>& args, const std::string& stdout_path = "") {
    const std::string out = stdout_path.empty() ? (dir_ / "stdout.txt").string() : stdout_path;
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open((dir_ / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::setenv("CI", "1", 1);
      std::vector<std::string> argv{PHRISIM_BIN};
      argv.insert(argv.end(), args.begin(), args.end());
      std::vector<char*> a;
      for (auto& s : argv) a.push_back(s.data());
      a.push_back(nullptr);
      ::execv(a[0], a.data());
      ::_exit(127);
    }
    return pid;
  }

 public:
  Proc wait(pid_t pid, bool read_stdout = true) {
    int status = 0;
    rusage ru{};
    ::wait4(pid, &status, 0, &ru);
    Proc p;
    if (WIFEXITED(status)) p.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) p.signal = WTERMSIG(status);
    p.max_rss_kb = ru.ru_maxrss;
    if (read_stdout) p.out = slurp(dir_ / "stdout.txt");
    p.err = slurp(dir_ / "stderr.txt");
    return p;
  }

 protected:
  Proc run(const std::vector<std::string>& args, const std::string& stdout_path = "") {
    return wait(start(args, stdout_path), stdout_path.empty());
  }
  fs::path dir_;
};

// --- Output paths that cannot be hijacked ------------------------------------------------------

TEST_F(Reliability, PlantedTemporaryNamesAndSymlinkTargetsNeverReachTheVictim) {
  const fs::path victim = write("victim.txt", "precious\n");
  const fs::path sc = scenario("a.yaml", "hijack");
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  // Every name a writer once used for its temporary, planted as a symlink to the victim.
  for (const char* name : {"trajectory.csv.part", "summary.json.part",
                           "scenario.resolved.yaml.part", "index.csv.part", "video.mp4.partial"})
    fs::create_symlink(victim, out / name);
  const Proc r = run({"run", sc.string(), "-o", out.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "trajectory.csv")));

  // An explicit output that is a symlink: refused (exit 1, naming it), the victim untouched.
  const fs::path link = dir_ / "fit.yaml";
  fs::create_symlink(victim, link);
  const Proc e = run({"model", "export", "-o", link.string()});
  EXPECT_EQ(e.code, 1) << e.err;
  EXPECT_NE(e.err.find(link.string()), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("error:"), std::string::npos) << e.err;
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));
}

TEST_F(Reliability, DeviceNodesAreRefusedAndStayDevices) {
  const fs::path sc = scenario("a.yaml", "dev");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"model", "export", "-o", "/dev/full"},
        std::vector<std::string>{"ioc", "/dev/null", "--scenario", sc.string(), "-o", "/dev/full"},
        std::vector<std::string>{"render", sc.string(), "-o", (dir_ / "fifo.mp4").string()}}) {
    if (args[0] == "render") {
      ASSERT_EQ(::mkfifo((dir_ / "fifo.mp4").c_str(), 0644), 0);
    }
    const Proc r = run(args);
    EXPECT_NE(r.code, 0) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
  }
  struct stat st {};
  ASSERT_EQ(::lstat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat((dir_ / "fifo.mp4").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

// --- A batch never destroys results it did not make -------------------------------------------

TEST_F(Reliability, SameNameFromAnotherFileIsRefusedAndTheFirstResultsStay) {
  const fs::path base = scenario("base.yaml", "shared_name");
  const fs::path a = write("a.yaml", "extends: base.yaml\n");
  const fs::path b = write("b.yaml", "extends: base.yaml\ncontroller: {alpha: 0.3}\n");
  const fs::path root = dir_ / "res";
  ASSERT_EQ(run({"batch", a.string(), "-o", root.string()}).code, 0);
  const std::string before = slurp(root / "shared_name" / "summary.json");
  ASSERT_FALSE(before.empty());
  const Proc r = run({"batch", b.string(), "-o", root.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("a.yaml"), std::string::npos) << r.err;  // names both files
  EXPECT_NE(r.err.find("b.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(root / "shared_name" / "summary.json"), before);
  // `run` into the folder the same way.
  const Proc s = run({"run", b.string(), "-o", (root / "shared_name").string()});
  EXPECT_EQ(s.code, 0) << "a run -o DIR of a single point claims only DIR: " << s.err;
  const Proc t = run({"run", a.string(), "-o", (root / "shared_name").string()});
  EXPECT_EQ(t.code, 2) << t.err;
}

TEST_F(Reliability, ASecondProcessOnTheSameFolderExitsOneAndTheFirstCompletes) {
  // Stepped (a noisy human) for 3000 s: some seconds of work, a small trajectory.
  const fs::path slow = write("slow.yaml",
                              "name: slow\ncontroller: {type: cgt, alpha: 0.5}\n"
                              "human: {model: ideal, noise: {std: 0.1, seed: 1}}\n"
                              "sim: {engine: linear, duration: 3000, dt: 0.001, output_dt: 1}\n"
                              "metrics: {windows: [3000]}\n");
  const fs::path root = dir_ / "res";
  const pid_t first = start({"batch", slow.string(), "-o", root.string()});
  // Wait until the first holds the folder's lock (its point's temporary folder exists).
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(root / ".tmp-slow") && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(root / ".tmp-slow"));
  const fs::path other = scenario("other.yaml", "other");
  const Proc second = run({"batch", other.string(), "-o", root.string()});
  EXPECT_EQ(second.code, 1) << second.err;
  EXPECT_NE(second.err.find("in use"), std::string::npos) << second.err;
  ::kill(first, SIGINT);  // stops the long point cleanly
  const Proc r = wait(first);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_FALSE(fs::exists(root / "other"));
}

TEST_F(Reliability, ARerunLeavesExactlyItsOwnPointFolders) {
  const fs::path three =
      scenario("s.yaml", "rerun", 0.2, "sweep: {controller.alpha: [0.2, 0.5, 0.8]}\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run({"run", three.string(), "-o", out.string()}).code, 0);
  fs::create_directories(out / "notes");  // the user's own folder: not a point, stays
  const fs::path two = scenario("s.yaml", "rerun", 0.2, "sweep: {controller.alpha: [0.3, 0.6]}\n");
  ASSERT_EQ(run({"run", two.string(), "-o", out.string()}).code, 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string()[0] != '.') names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"controller.alpha=0.3", "controller.alpha=0.6",
                                             "index.csv", "notes"}));
  // The same through a batch (the file's folder under the root).
  const fs::path root = dir_ / "res";
  ASSERT_EQ(run({"batch", three.string(), "-o", root.string()}).code, 0);
  ASSERT_EQ(run({"batch", two.string(), "-o", root.string()}).code, 0);
  size_t points = 0;
  for (const auto& e : fs::directory_iterator(root / "rerun"))
    if (e.is_directory() && e.path().filename().string()[0] != '.') ++points;
  EXPECT_EQ(points, 2u);
}

// --- Resume that notices every change ---------------------------------------------------------

TEST_F(Reliability, ResumeRedoesAPointWhoseFitFileChanged) {
  const fs::path src = fs::path(PHRISIM_SOURCE_DIR) / "data" / "ur5" / "experiment_ioc_fit.yaml";
  ASSERT_TRUE(fs::exists(src)) << "the shipped fit file is missing: " << src;
  const fs::path fit = dir_ / "fit.yaml";
  fs::copy_file(src, fit);
  const fs::path sc =
      scenario("ioc.yaml", "ioc_resume", 0.2, "human: {model: ioc, fit: fit.yaml}\n");
  const fs::path root = dir_ / "res";
  ASSERT_EQ(run({"batch", sc.string(), "-o", root.string()}).code, 0);
  const Proc same = run({"batch", sc.string(), "-o", root.string(), "--resume"});
  EXPECT_NE(same.out.find("0 run, 1 already complete"), std::string::npos) << same.out;
  std::ofstream(fit, std::ios::app) << "# edited\n";  // same values, other content: redone
  const Proc changed = run({"batch", sc.string(), "-o", root.string(), "--resume"});
  EXPECT_NE(changed.out.find("1 run, 0 already complete"), std::string::npos) << changed.out;
}

// --- Stops that are prompt --------------------------------------------------------------------

// Seconds from `sig` to the exit of a process that is busy in a long phase.
double stop_delay(Reliability* t, pid_t pid, int sig, const std::function<bool()>& busy) {
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!busy() && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto sent = Clock::now();
  ::kill(pid, sig);
  t->wait(pid);
  return std::chrono::duration<double>(Clock::now() - sent).count();
}

// The videos below would take hours to render: a bound of seconds tells "stopped at the signal"
// from "ran on" with a wide margin, even on a loaded machine (0.1-0.4 s measured unloaded).
#ifdef PHRISIM_SANITIZED
constexpr double kPromptStop = 15.0;  // instrumented code runs several times slower
#else
constexpr double kPromptStop = 5.0;
#endif

TEST_F(Reliability, SigintInsideAClosedFormVideoStopsPromptly) {
  // Closed form (ideal human, fixed gains): the trajectory is written at once, then the frames of
  // a long video are rendered one by one.
  const fs::path file =
      write("v2.yaml",
            "name: video_stop\ncontroller: {type: cgt, alpha: 0.5}\n"
            "sim: {engine: linear, duration: 100000, dt: 0.001, output_dt: 100000}\n"
            "metrics: {windows: [100000]}\n"
            "video: {width: 64, height: 48}\n");
  const fs::path out = dir_ / "v.mp4";
  const pid_t pid = start({"render", file.string(), "-o", out.string()});
  const double delay = stop_delay(this, pid, SIGINT, [&] {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind("v.mp4.part-", 0) == 0) return true;
    return false;
  });
  std::printf("stop delay: %.3f s\n", delay);
  EXPECT_LT(delay, kPromptStop);
  EXPECT_FALSE(fs::exists(out));  // nothing under the final name
}

TEST_F(Reliability, SigpipeOnProgressDoesNotStopTheBatch) {
  const fs::path sc =
      scenario("p.yaml", "piped", 0.5, "sweep: {controller.alpha: [0.2, 0.4, 0.6, 0.8]}\n");
  const fs::path root = dir_ / "res";
  const std::string cmd = "CI=1 '" PHRISIM_BIN "' batch '" + sc.string() + "' -o '" +
                          root.string() + "' 2>&1 | head -c 1 >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()) != -1, true);
  // Give a batch that outlived its reader the time to finish.
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(root / "report.md") && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(root / "report.md"));
  const std::string index = slurp(root / "piped" / "index.csv");
  size_t ok = 0;
  for (size_t at = 0; (at = index.find(",ok,", at)) != std::string::npos; ++at) ++ok;
  EXPECT_EQ(ok, 4u) << index;
}

// --- Every write is checked -------------------------------------------------------------------

TEST_F(Reliability, StdoutOnDevFullOrClosedIsExitOne) {
  const fs::path sc = scenario("a.yaml", "stdout");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"gains", sc.string()},
                                               std::vector<std::string>{"validate", sc.string()},
                                               std::vector<std::string>{"model", "export"}}) {
    const Proc r = run(args, "/dev/full");
    EXPECT_EQ(r.code, 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("standard output"), std::string::npos) << r.err;
  }
  const std::string closed = "CI=1 '" PHRISIM_BIN "' gains '" + sc.string() + "' >&- 2>/dev/null";
  const int status = std::system(closed.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

// --- Readers bounded before they read ---------------------------------------------------------

TEST_F(Reliability, EndlessAndSparseIocInputsStayUnder64MB) {
  const fs::path sc = scenario("a.yaml", "ioc_input");
  const fs::path sparse = dir_ / "sparse.csv";
  { std::ofstream f(sparse); }
  fs::resize_file(sparse, fs::file_size(sparse) + (uintmax_t{2} << 30));  // 2 GB of holes
  // The same command on a one-line file: the process's own floor (ASan's shadow memory alone
  // is over 100 MB), against which a hostile input may add little.
  const fs::path tiny = write("tiny.csv", "t\n");
  const long floor_kb = run({"ioc", tiny.string(), "--scenario", sc.string()}).max_rss_kb;
  for (const std::string& input : {std::string("/dev/zero"), sparse.string()}) {
    const Proc r = run({"ioc", input, "--scenario", sc.string()});
    EXPECT_EQ(r.code, 2) << input << ": " << r.err;
    EXPECT_NE(r.err.find("longer than"), std::string::npos) << r.err;
    EXPECT_LT(r.max_rss_kb, floor_kb + 16 * 1024) << input << " (floor " << floor_kb << " kB)";
#ifndef PHRISIM_SANITIZED
    EXPECT_LT(r.max_rss_kb, 64 * 1024) << input;
#endif
  }
}

}  // namespace

namespace {
// `validate` checks every file it is given, as linters do: each bad one is named, exit 2.
TEST_F(Reliability, ValidateReportsEveryBadFile) {
  const fs::path good = scenario("good.yaml", "good");
  const fs::path bad1 = write("bad1.yaml", "name: b1\ncontroller: {alpha: 2}\n");
  const fs::path bad2 = write("bad2.yaml", "name: b2\nplant: {M: -1}\n");
  const Proc r = run({"validate", bad1.string(), good.string(), bad2.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("bad1.yaml:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad2.yaml:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("good.yaml: ok"), std::string::npos) << r.out;
}
}  // namespace

namespace {
// A folder phrisim never wrote keeps the user's files, even under names phrisim uses.
TEST_F(Reliability, AFirstRunKeepsTheUsersOwnFiles) {
  const fs::path out = dir_ / "mine";
  fs::create_directories(out);
  std::ofstream(out / "index.csv") << "my,own\n";
  ASSERT_EQ(run({"run", scenario("a.yaml", "first").string(), "-o", out.string()}).code, 0);
  EXPECT_EQ(slurp(out / "index.csv"), "my,own\n");  // a single point writes no index.csv
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}
}  // namespace
