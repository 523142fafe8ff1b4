// The phrisim binary as users and scripts see it: exit codes, error messages, output files.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

// Runs the binary with `args` (a shell word list), capturing stdout and stderr.
Result run(const std::string& args, const fs::path& cwd = fs::temp_directory_path()) {
  static int counter = 0;
  const fs::path base = fs::temp_directory_path() / ("phrisim_cli_" + std::to_string(::getpid()) +
                                                     "_" + std::to_string(counter++));
  const std::string cmd = "cd '" + cwd.string() + "' && CI=1 '" PHRISIM_BIN "' " + args + " >'" +
                          base.string() + ".out' 2>'" + base.string() + ".err'";
  const int status = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(base.string() + ".out"),
           slurp(base.string() + ".err")};
  fs::remove(base.string() + ".out");
  fs::remove(base.string() + ".err");
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("phrisim_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_ / "ro", fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

const char* kSmall =
    "name: small\n"
    "controller: {type: cgt, alpha: 0.5}\n"
    "sim: {engine: linear, duration: 1, dt: 0.001}\n"
    "metrics: {windows: [0.5, 1]}\n";

std::string paper(const std::string& rel) { return std::string(PHRISIM_SOURCE_DIR) + "/" + rel; }

TEST_F(Cli, RunWritesTheThreeFilesAndExitsZero) {
  const fs::path sc = write("small.yaml", kSmall);
  const Result r = run("run '" + sc.string() + "' -o '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"scenario.resolved.yaml", "trajectory.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  const std::string summary = slurp(dir_ / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(summary.find("\"0.5\""), std::string::npos);  // cost window keys in shortest form
  // 1 s at 1 ms: header + 1001 rows, t from 0 to 1 inclusive.
  const std::string traj = slurp(dir_ / "out" / "trajectory.csv");
  EXPECT_EQ(std::count(traj.begin(), traj.end(), '\n'), 1002);
  EXPECT_EQ(traj.rfind("\n1,"), traj.rfind('\n', traj.size() - 2));
}

TEST_F(Cli, DefaultOutputIsResultsName) {
  const fs::path sc = write("small.yaml", kSmall);
  const Result r = run("run '" + sc.string() + "'", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results" / "small" / "summary.json"));
}

TEST_F(Cli, ResolvedScenarioReproducesTheRunBitForBit) {
  const fs::path sc =
      write("noisy.yaml", std::string(kSmall) + "human: {noise: {std: 0.5, seed: 7}}\n");
  ASSERT_EQ(run("run '" + sc.string() + "' -o '" + (dir_ / "a").string() + "'").code, 0);
  const Result r = run("run '" + (dir_ / "a" / "scenario.resolved.yaml").string() + "' -o '" +
                       (dir_ / "b").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "a" / "trajectory.csv"), slurp(dir_ / "b" / "trajectory.csv"));
  EXPECT_EQ(slurp(dir_ / "a" / "scenario.resolved.yaml"),
            slurp(dir_ / "b" / "scenario.resolved.yaml"));
}

TEST_F(Cli, SweepWritesOneFolderPerPointAndAnIndex) {
  const Result r =
      run("run '" + paper("scenarios/paper/sim1.yaml") + "' -o '" + (dir_ / "sim1").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = slurp(dir_ / "sim1" / "index.csv");
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 10);
  EXPECT_TRUE(
      fs::exists(dir_ / "sim1" / "controller.alpha=0.5,controller.type=ncgt" / "summary.json"));
}

TEST_F(Cli, BadScenarioIsExitTwoWithFileLineColumn) {
  const fs::path sc = write("bad.yaml", "name: bad\ncontroller: {type: cgt, alpha: 1.5}\n");
  const Result r = run("validate '" + sc.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind(sc.string() + ":2:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("error:"), std::string::npos);
  EXPECT_EQ(run("run '" + sc.string() + "' -o '" + (dir_ / "o").string() + "'").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "o" / "summary.json"));
}

TEST_F(Cli, BadSetIsExitTwoNamingTheKey) {
  const fs::path sc = write("small.yaml", kSmall);
  const Result r = run("gains '" + sc.string() + "' --set controller.alpha=-3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set controller.alpha"), std::string::npos) << r.err;
}

TEST_F(Cli, MissingFileAndBadUsageAreExitTwo) {
  EXPECT_EQ(run("run '" + (dir_ / "nope.yaml").string() + "'").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("run").code, 2);
  EXPECT_EQ(run("--help").code, 0);
}

TEST_F(Cli, UnwritableOutputIsExitOneWithThePath) {
  const fs::path sc = write("small.yaml", kSmall);
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() == 0) {
    // root ignores permissions: use a path below a regular file instead.
    write("file", "x");
    const Result r = run("run '" + sc.string() + "' -o '" + (dir_ / "file" / "out").string() + "'");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find((dir_ / "file" / "out").string()), std::string::npos) << r.err;
    return;
  }
  const Result r = run("run '" + sc.string() + "' -o '" + (dir_ / "ro" / "out").string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir_ / "ro" / "out").string()), std::string::npos) << r.err;
}

TEST_F(Cli, DivergingRunIsExitOneAndSaysWhy) {
  // A noisy human forces the stepped loop; with a huge robot gain and a coarse step the
  // discretised loop is unstable.
  const fs::path sc = write("unstable.yaml",
                            "name: unstable\n"
                            "weights: {Rr: 1e-9}\n"
                            "human: {noise: {std: 0.1}}\n"
                            "sim: {engine: linear, duration: 50, dt: 0.05}\n"
                            "metrics: {windows: [50]}\n");
  const Result r = run("run '" + sc.string() + "' -o '" + (dir_ / "u").string() + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const std::string summary = slurp(dir_ / "u" / "summary.json");
  // interface.md "Interaction safety": status diverged, and when.
  EXPECT_NE(summary.find("\"status\": \"diverged\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"t_diverged\""), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir_ / "u" / "trajectory.csv"));  // what was recorded is kept
}

TEST_F(Cli, GainsJsonIsTheControllerObject) {
  const fs::path sc = write("small.yaml", kSmall);
  const Result r = run("gains '" + sc.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("type"), "cgt");
  EXPECT_EQ(j.at("alpha").get<double>(), 0.5);
  // 1 DOF: gains 1 x 2, z_ref of 2, two closed-loop eigenvalues [re, im].
  ASSERT_EQ(j.at("K_h").size(), 1u);
  ASSERT_EQ(j.at("K_h")[0].size(), 2u);
  ASSERT_EQ(j.at("K_r").size(), 1u);
  ASSERT_EQ(j.at("K_r")[0].size(), 2u);
  ASSERT_EQ(j.at("z_ref").size(), 2u);
  ASSERT_EQ(j.at("eig_closed_loop").size(), 2u);
  // The paper's symmetric weights at alpha 0.5: both players get the same gain, and the shared
  // reference is the midpoint of ref_h = 1 and ref_r = 0.5, at rest.
  for (int c = 0; c < 2; ++c)
    EXPECT_NEAR(j["K_h"][0][c].get<double>(), j["K_r"][0][c].get<double>(),
                1e-9 * std::abs(j["K_h"][0][c].get<double>()));
  EXPECT_NEAR(j["z_ref"][0].get<double>(), 0.75, 1e-12);
  EXPECT_EQ(j["z_ref"][1].get<double>(), 0.0);
  for (const auto& e : j["eig_closed_loop"]) EXPECT_LT(e.at(0).get<double>(), 0) << e;  // stable
  EXPECT_LT(j.at("residual").get<double>(), 1e-10);
}

}  // namespace
