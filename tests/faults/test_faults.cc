// Fault injection on the phrisim binary: every fault class ends the run with exit code 1 and a
// message naming the path, and never leaves an output folder that looks complete (no
// summary.json with status ok; no trajectory.csv under its final name when it was cut).
// SIGINT/SIGTERM stop a long run cleanly (130/143, the point marked "interrupted"); a second
// signal exits at once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int code = -1;    // exit code, or -1 when killed by a signal
  int signal = 0;   // the signal that killed it
  std::string err;  // stderr
};

// Starts `argv` (argv[0] a path) with `env` added, stdout to /dev/null, stderr to `err_file`.
pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
            const fs::path& err_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

Result wait_for(pid_t pid, const fs::path& err_file) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  Result r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = slurp(err_file);
  return r;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("phrisim_faults_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    // Mounts a failed test may have left (no-ops otherwise).
    ::umount2((dir_ / "ro").c_str(), MNT_DETACH);
    ::umount2((dir_ / "tiny").c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // A 1-DOF run long enough that trajectory.csv is a few hundred kB.
  fs::path scenario(double duration = 5, const std::string& human = "{model: ideal}") {
    return write("sc.yaml",
                 "name: faults\n"
                 "controller: {type: cgt, alpha: 0.5}\n"
                 "human: " +
                     human +
                     "\n"
                     "sim: {engine: linear, duration: " +
                     std::to_string(duration) +
                     ", dt: 0.001}\n"
                     "metrics: {windows: [" +
                     std::to_string(duration) + "]}\n");
  }
  Result run(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    std::vector<std::string> argv{PHRISIM_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    const fs::path err = dir_ / "stderr.txt";
    return wait_for(spawn(argv, env, err), err);
  }
  // The folder must not look complete: summary.json, if any, does not say "ok".
  static void expect_not_complete(const fs::path& out) {
    if (!fs::exists(out / "summary.json")) return;
    const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_NE(j.value("status", ""), "ok") << "summary.json says ok after a fault";
  }
  // Every temporary phrisim makes: AtomicFile's NAME.part-XXXXXX (and the .part / .partial of
  // earlier versions), a point's .tmp-NAME folder and the .old-NAME it sets aside; at any depth.
  static void expect_no_partial_files(const fs::path& out) {
    if (!fs::exists(out)) return;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".part"), std::string::npos) << "left behind: " << e.path();
      EXPECT_NE(name.rfind(".tmp-", 0), 0u) << "left behind: " << e.path();
      EXPECT_NE(name.rfind(".old-", 0), 0u) << "left behind: " << e.path();
    }
  }
  fs::path dir_;
};

// Environment that routes fopen through the full-disk shim (ASan must accept a preload).
std::vector<std::string> disk_full_env(const std::string& path_part, long bytes) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  return {std::string("LD_PRELOAD=") + FAULT_SHIM, "PHRISIM_FAULT_PATH=" + path_part,
          "PHRISIM_FAULT_BYTES=" + std::to_string(bytes),
          std::string("ASAN_OPTIONS=") + (asan ? std::string(asan) + ":" : "") +
              "verify_asan_link_order=0"};
}

TEST_F(Faults, OutputBelowARegularFileIsExit1NamingThePath) {
  // Root ignores permission bits, so "cannot be a directory" is the unwritable directory here.
  write("plain_file", "x");
  const fs::path out = dir_ / "plain_file" / "out";
  const Result r = run({"run", scenario(0.1).string(), "-o", out.string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Faults, ReadOnlyOutputDirectoryIsExit1NamingThePath) {
  // A read-only bind mount stops root too (EROFS); skipped where mounting is not permitted.
  const fs::path ro = dir_ / "ro";
  fs::create_directories(ro);
  if (::mount(ro.c_str(), ro.c_str(), nullptr, MS_BIND, nullptr) != 0)
    GTEST_SKIP() << "cannot bind-mount here (" << std::strerror(errno)
                 << "); OutputBelowARegularFile covers an unwritable output path";
  if (::mount(nullptr, ro.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0) {
    ::umount(ro.c_str());
    GTEST_SKIP() << "cannot remount read-only (" << std::strerror(errno) << ")";
  }
  // The output directory itself read-only, and a new one below it.
  const Result in_place = run({"run", scenario(0.1).string(), "-o", ro.string()});
  const Result below = run({"run", scenario(0.1).string(), "-o", (ro / "out").string()});
  ::umount(ro.c_str());
  EXPECT_EQ(in_place.code, 1) << in_place.err;
  EXPECT_NE(in_place.err.find(ro.string()), std::string::npos) << in_place.err;
  EXPECT_NE(in_place.err.find("Read-only file system"), std::string::npos) << in_place.err;
  EXPECT_EQ(below.code, 1) << below.err;
  EXPECT_NE(below.err.find((ro / "out").string()), std::string::npos) << below.err;
  EXPECT_TRUE(fs::is_empty(ro));
}

TEST_F(Faults, FileSizeLimitIsExit1AndTrajectoryNotLeftUnderItsName) {
  const fs::path out = dir_ / "out";
  // ulimit -f counts 512-byte blocks: 128 blocks = 64 kB, far below the ~600 kB trajectory.
  const std::string cmd = "ulimit -f 128; exec '" PHRISIM_BIN "' run '" + scenario().string() +
                          "' -o '" + out.string() + "'";
  const fs::path err = dir_ / "stderr.txt";
  const Result r = wait_for(spawn({"/bin/sh", "-c", cmd}, {}, err), err);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << " (SIGXFSZ not handled?)";
  EXPECT_EQ(r.code, 1) << r.err;
  const fs::path traj = out / "trajectory.csv";
  EXPECT_NE(r.err.find(traj.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(traj));
  expect_not_complete(out);
  expect_no_partial_files(out);
  // The small summary still fits: it records the failure and its reason.
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["reason"].get<std::string>().find("trajectory.csv"), std::string::npos);
}

TEST_F(Faults, DiskFullDuringTrajectoryIsExit1) {
  const fs::path out = dir_ / "out";
  const Result r = run({"run", scenario().string(), "-o", out.string()},
                       disk_full_env("trajectory.csv", 100000));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find((out / "trajectory.csv").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  expect_not_complete(out);
  expect_no_partial_files(out);
}

TEST_F(Faults, DiskFullStopsALongRunSoonAfter) {
  // 2000 s at 1 kHz and a disk full after 100 kB (~1 s of rows): the run stops within a few
  // blocks of rows instead of simulating the remaining hour, and says how far it got.
  const fs::path out = dir_ / "out";
  const Result r =
      run({"run", scenario(2000, "{model: ideal, noise: {std: 0.5, seed: 3}}").string(), "-o",
           out.string()},
          disk_full_env("trajectory.csv", 100000));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["status"], "failed");
  ASSERT_TRUE(j.contains("t_end"));
  EXPECT_LT(j["t_end"].get<double>(), 100.0);
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  expect_no_partial_files(out);
}

TEST_F(Faults, DiskFullForTheSummaryIsExit1AndNoSummary) {
  const fs::path out = dir_ / "out";
  const Result r =
      run({"run", scenario(0.5).string(), "-o", out.string()}, disk_full_env("summary.json", 0));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find((out / "summary.json").string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  expect_no_partial_files(out);
}

TEST_F(Faults, DiskFullForEveryFileOfTheRun) {
  // The whole output folder on a disk with 2 kB left: the resolved scenario fits (barely or
  // not), nothing after it does.
  const fs::path out = dir_ / "out";
  const Result r = run({"run", scenario().string(), "-o", out.string()},
                       disk_full_env(out.string() + "/", 2000));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  expect_no_partial_files(out);
}

TEST_F(Faults, DiskFullOnARealTinyTmpfs) {
  const fs::path mnt = dir_ / "tiny";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                 << "); the LD_PRELOAD disk-full tests cover this fault";
  const fs::path out = mnt / "out";
  const Result r = run({"run", scenario().string(), "-o", out.string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  expect_not_complete(out);
  expect_no_partial_files(out);
  ::umount(mnt.c_str());
}

// A long noisy (stepped) run: 2000 s at 1 kHz, far longer than the test waits.
class Signals : public Faults {
 protected:
  pid_t start_long_run(const fs::path& out) {
    const fs::path sc = scenario(2000, "{model: ideal, noise: {std: 0.5, seed: 3}}");
    return spawn({PHRISIM_BIN, "run", sc.string(), "-o", out.string()}, {}, dir_ / "stderr.txt");
  }
  // Waits until the run is writing its trajectory (a deadline only against a hung test).
  static bool wait_until_running(const fs::path& out) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    std::error_code ec;
    while (std::chrono::steady_clock::now() < deadline) {
      for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().filename().string().rfind("trajectory.csv.part-", 0) == 0 &&
            fs::file_size(it->path(), ec) > 100000 && !ec)
          return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // Starts the long run and waits until it writes its trajectory; a run that never does is
  // killed and reaped (false).
  bool start_running(const fs::path& out, pid_t& pid) {
    pid = start_long_run(out);
    if (wait_until_running(out)) return true;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return false;
  }
  void expect_interrupted(int sig, int code) {
    const fs::path out = dir_ / "out";
    pid_t pid = 0;
    ASSERT_TRUE(start_running(out, pid)) << "the run did not start writing its trajectory";
    ::kill(pid, sig);
    const Result r = wait_for(pid, dir_ / "stderr.txt");
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_NE(r.err.find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
    ASSERT_TRUE(fs::exists(out / "summary.json"));
    const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(j["status"], "interrupted");
    const double t_end = j["t_end"].get<double>();
    EXPECT_GT(t_end, 0);
    EXPECT_LT(t_end, 2000);
    // What was simulated is kept, every row whole, the last one at t_end.
    const std::string csv = slurp(out / "trajectory.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n');
    const size_t last_start = csv.rfind('\n', csv.size() - 2) + 1;
    EXPECT_DOUBLE_EQ(std::stod(csv.substr(last_start)), t_end);
    expect_no_partial_files(out);
  }
};

TEST_F(Signals, SigintStopsTheRunAndMarksItInterrupted) { expect_interrupted(SIGINT, 130); }
TEST_F(Signals, SigtermStopsTheRunAndMarksItInterrupted) { expect_interrupted(SIGTERM, 143); }

TEST_F(Signals, SecondSignalExitsAtOnce) {
  const fs::path out = dir_ / "out";
  pid_t pid = 0;
  ASSERT_TRUE(start_running(out, pid)) << "the run did not start writing its trajectory";
  // Stopped, the process receives both signals before it can act on the first: SIGINT starts
  // the clean stop, SIGTERM (delivered right after) is the second signal.
  ::kill(pid, SIGSTOP);
  ::kill(pid, SIGINT);
  ::kill(pid, SIGTERM);
  ::kill(pid, SIGCONT);
  const Result r = wait_for(pid, dir_ / "stderr.txt");
  // Which of the two the kernel delivers first is not specified: the exit code is 128 + the
  // second one.
  EXPECT_TRUE(r.code == 128 + SIGTERM || r.code == 128 + SIGINT) << r.code << ": " << r.err;
  EXPECT_NE(r.err.find("second signal"), std::string::npos) << r.err;
  // Nothing under a final name: the half-written trajectory stays a temporary.
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
}

TEST_F(Signals, SigintDuringASweepKeepsFinishedPointsAndStartsNoOther) {
  // Point 1 is short, point 2 long: interrupted while point 2 runs, point 3 never starts.
  const fs::path sc = write("sweep.yaml",
                            "name: faults_sweep\n"
                            "controller: {type: cgt, alpha: 0.5}\n"
                            "human: {model: ideal, noise: {std: 0.5, seed: 3}}\n"
                            "sim: {engine: linear, duration: 1, dt: 0.001}\n"
                            "metrics: {windows: [1]}\n"
                            "sweep: {sim.duration: [1, 2000, 3]}\n");
  const fs::path out = dir_ / "out";
  const pid_t pid =
      spawn({PHRISIM_BIN, "run", sc.string(), "-o", out.string()}, {}, dir_ / "stderr.txt");
  // A sweep point runs in its temporary folder and is renamed into place when written.
  if (!wait_until_running(out / ".tmp-sim.duration=2000")) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL() << "the second point did not start";
  }
  ::kill(pid, SIGINT);
  const Result r = wait_for(pid, dir_ / "stderr.txt");
  EXPECT_EQ(r.code, 130) << r.err;
  const auto first = nlohmann::json::parse(slurp(out / "sim.duration=1" / "summary.json"));
  EXPECT_EQ(first["status"], "ok");
  const auto second = nlohmann::json::parse(slurp(out / "sim.duration=2000" / "summary.json"));
  EXPECT_EQ(second["status"], "interrupted");
  EXPECT_FALSE(fs::exists(out / "sim.duration=3"));
  const std::string index = slurp(out / "index.csv");
  EXPECT_NE(index.find(",interrupted,"), std::string::npos) << index;
}

}  // namespace
