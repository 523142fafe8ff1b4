// The scenario loader: every bad-input class gives an InputError pointing at the exact
// FILE:LINE:COL where the offending text was written (positions located from the text of the
// bad files, see tests/data/scenarios/bad/*.yaml); defaults; matrix forms; extends; --set;
// sweeps; the resolved YAML round trip; robustness under random mutations.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "common/error.h"
#include "scenario/loader.h"
#include "support/errors.h"

namespace phrisim {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(PHRISIM_TEST_DATA_DIR) + "/scenarios";
const std::string kSource = PHRISIM_SOURCE_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// A fresh directory under the system temp dir, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("phrisim_scenario_test_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name, const std::string& text) const {
    write(path / name, text);
    return (path / name).string();
  }
};

using support::error_of;

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

#define EXPECT_ERROR(expr, prefix, fragment)                                  \
  do {                                                                        \
    const std::string msg_ = error_of([&] { (void)(expr); });                 \
    EXPECT_TRUE(starts_with(msg_, prefix)) << "message: " << msg_;            \
    EXPECT_NE(msg_.find(fragment), std::string::npos) << "message: " << msg_; \
  } while (0)

LoadedScenario text(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  return load_scenario_text(yaml, "t.yaml", sets);
}
Scenario one(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  LoadedScenario l = text(yaml, sets);
  EXPECT_EQ(l.points.size(), 1u);
  return l.points.at(0).scenario;
}

// ---------------------------------------------------------------------------------------
// The bad corpus: line 1 of each file is "# expect: LINE:COL FRAGMENT".

TEST(ScenarioBad, EveryFileOfTheCorpusFailsAtTheWrittenPosition) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kData + "/bad")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string path = entry.path().string();
    const std::string content = read(path);
    const std::string header = content.substr(0, content.find('\n'));
    std::smatch m;
    ASSERT_TRUE(std::regex_match(header, m, std::regex(R"(# expect: (\S+) (.*))"))) << path;
    const std::string pos = m[1], fragment = m[2];
    const std::string msg = error_of([&] { load_scenario(path); });
    SCOPED_TRACE(path + "\n" + msg);
    if (pos == "?:?")
      EXPECT_TRUE(std::regex_search(
          msg, std::regex("^" +
                          std::regex_replace(path, std::regex(R"([.\\+*?^$()\[\]{}|])"), R"(\$&)") +
                          R"(:\d+:\d+: error: )")));
    else
      EXPECT_TRUE(starts_with(msg, path + ":" + pos + ": error: "));
    // The fragment is on the first line (the excerpt follows on its own lines).
    EXPECT_NE(msg.substr(0, msg.find('\n')).find(fragment), std::string::npos);
  }
  EXPECT_GE(files, 100);
}

TEST(ScenarioBad, ExcerptShowsTheLineAndACaretUnderTheColumn) {
  const std::string msg = error_of([] { text("name: a\nweights:\n  Rr: -5e-05\n"); });
  std::istringstream lines(msg);
  std::string first, source, caret;
  std::getline(lines, first);
  std::getline(lines, source);
  std::getline(lines, caret);
  EXPECT_EQ(first,
            "t.yaml:3:7: error: weights.Rr must be positive definite: a scalar must be > 0 "
            "(got -5e-05)");
  EXPECT_NE(source.find("  Rr: -5e-05"), std::string::npos);
  // The caret sits under the '-' of the value.
  ASSERT_NE(caret.find('^'), std::string::npos);
  EXPECT_EQ(caret.find('^'), source.find("-5e-05"));
}

TEST(ScenarioBad, EmptyAndWhitespaceOnlyTexts) {
  EXPECT_ERROR(text(""), "t.yaml:1:1: error: ", "empty scenario file");
  EXPECT_ERROR(text("\n\n   \n"), "t.yaml:1:1: error: ", "empty scenario file");
  EXPECT_ERROR(text("~\n"), "t.yaml:1:1: error: ", "empty YAML document");
  EXPECT_ERROR(text("42\n"), "t.yaml:1:1: error: ", "expected a map of keys at the top level");
}

TEST(ScenarioBad, FileLargerThanOneMebibyte) {
  TempDir dir;
  std::string big = "name: big\n";
  while (big.size() <= (1u << 20)) big += "# padding padding padding padding padding padding\n";
  const std::string path = dir.file("big.yaml", big);
  EXPECT_ERROR(load_scenario(path), path + ":1:1: error: ", "larger than 1048576 bytes");
  // Exactly at the limit is fine.
  std::string ok = "name: ok\n";
  ok += "#" + std::string((1u << 20) - ok.size() - 2, 'x') + "\n";
  ASSERT_EQ(ok.size(), 1u << 20);
  EXPECT_EQ(load_scenario(dir.file("ok.yaml", ok)).name, "ok");
}

TEST(ScenarioBad, MissingOrUnreadableFile) {
  TempDir dir;
  const std::string missing = (dir.path / "nope.yaml").string();
  EXPECT_ERROR(load_scenario(missing), missing + ": error: ", "no such file");
  EXPECT_ERROR(load_scenario(dir.path.string()), dir.path.string() + ": error: ", "directory");
}

TEST(ScenarioBad, NestingAndAliasLimitsAreExactlyAtTheStatedValues) {
  // 32 levels (the top map is level 1) load; 33 do not.
  auto nested = [](int levels) {
    return "description: " + std::string(levels - 1, '[') + std::string(levels - 1, ']') + "\n";
  };
  // 32 levels parse; the error is then the converter's (description is not a string).
  EXPECT_ERROR(text(nested(32)), "t.yaml:1:14: error: ", "description: expected a string");
  EXPECT_ERROR(text(nested(33)), "t.yaml:1:45: error: ", "nesting deeper than 32 levels");
  // An alias of a 10-item list is 11 nodes: 90 of them (990 nodes) load, 91 (1001) do not.
  auto aliases = [](int count) {
    std::string s =
        "weights:\n  Qhh: &q [1, 1e-4]\nvideo: {}\nx: &l [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\ny: [";
    for (int i = 0; i < count; ++i) s += i ? ", *l" : "*l";
    return s + "]\n";
  };
  EXPECT_ERROR(text(aliases(90)), "t.yaml:4:1: error: ", "unknown key 'x' at the top level");
  EXPECT_ERROR(text(aliases(91)), "t.yaml:5:", "aliases expand to more than 1000 nodes");
}

TEST(ScenarioBad, UnknownKeysListTheAllowedOnes) {
  EXPECT_ERROR(text("sim:\n  dT: 0.001\n"), "t.yaml:2:3: error: ",
               "unknown key 'dT' in sim (expected one of: engine, duration, dt, output_dt, axis, "
               "axes, sensor)");
  EXPECT_ERROR(text("controller:\n  arbitration: {lw: force}\n"), "t.yaml:2:17: error: ",
               "in controller.arbitration (expected one of: law, gain, alpha_min, alpha_max, "
               "rate_limit)");
}

TEST(ScenarioSimAxes, DefaultsFollowTheDofAndErrorsPointAtTheValue) {
  using V = std::vector<std::string>;
  EXPECT_EQ(one("sim: {axis: y}\n").sim.axes, V{"y"});
  EXPECT_EQ(one("sim: {axes: [z]}\n").sim.axes, V{"z"});
  EXPECT_EQ(one("sim: {axes: [z]}\n").sim.axis, "z");  // the two agree in 1 DOF
  EXPECT_EQ(one("sim: {axis: z, axes: [z]}\n").sim.axis, "z");
  EXPECT_EQ(one("plant: {dof: 3}\n").sim.axes, (V{"x", "y", "z"}));
  EXPECT_EQ(one("plant: {dof: 6}\n").sim.axes, (V{"x", "y", "z", "rx", "ry", "rz"}));
  EXPECT_EQ(one("plant: {dof: 2}\nsim: {axes: [rz, x]}\n").sim.axes, (V{"rz", "x"}));
  // sim.axis is not used beyond 1 DOF (files that set it for the linear engine stay valid).
  EXPECT_EQ(one("plant: {dof: 2}\nsim:\n  axis: y\n").sim.axes, (V{"x", "y"}));
  EXPECT_ERROR(text("plant: {dof: 2}\nsim: {axes: [x]}\n"), "t.yaml:2:13: error: ",
               "sim.axes has 1 entries (expected a list of 2 distinct names");
  EXPECT_ERROR(text("plant: {dof: 2}\nsim: {axes: [x, w]}\n"),
               "t.yaml:2:17: error: ", "unknown axis 'w' (expected one of: x, y, z, rx, ry, rz)");
  EXPECT_ERROR(text("plant: {dof: 2}\nsim: {axes: [ry, ry]}\n"),
               "t.yaml:2:18: error: ", "axis 'ry' appears twice");
  EXPECT_ERROR(text("sim: {axes: x}\n"), "t.yaml:1:13: error: ", "sim.axes: expected a list");
  EXPECT_ERROR(text("sim: {axis: y, axes: [x]}\n"),
               "t.yaml:1:22: error: ", "sim.axes [x] contradicts sim.axis: y");
  // The resolved YAML reproduces the axes.
  const LoadedScenario l = text("plant: {dof: 2}\nsim: {axes: [y, rx]}\n");
  const std::string yaml = l.points.at(0).resolved_yaml();
  EXPECT_NE(yaml.find("axes: [y, rx]"), std::string::npos) << yaml;
  EXPECT_EQ(one(yaml).sim.axes, (V{"y", "rx"}));
}

TEST(ScenarioVideo, ForceScaleIsPositiveAndWrittenOnlyWhenGiven) {
  const LoadedScenario given = text("video: {force_scale: 25}\n");
  EXPECT_EQ(given.points.at(0).scenario.video.force_scale, 25.0);
  const std::string yaml = given.points.at(0).resolved_yaml();
  EXPECT_NE(yaml.find("  force_scale: 25\n"), std::string::npos) << yaml;
  EXPECT_EQ(one(yaml).video.force_scale, 25.0);
  const LoadedScenario absent = text("name: d\n");
  EXPECT_FALSE(absent.points.at(0).scenario.video.force_scale);  // from the run
  EXPECT_EQ(absent.points.at(0).resolved_yaml().find("force_scale"), std::string::npos);
  EXPECT_ERROR(text("video: {force_scale: 0}\n"), "t.yaml:1:22: error: ", "video.force_scale");
  EXPECT_ERROR(text("video: {force_scale: -3}\n"), "t.yaml:1:22: error: ", "video.force_scale");
}

TEST(ScenarioBad, SweepTooLarge) {
  std::string s = "sweep:\n";
  for (const char* k : {"video.fps", "sim.sensor.bias", "human.delay", "human.lag",
                        "human.noise.std", "sim.sensor.deadband", "task.z0"})
    s += std::string("  ") + k + ": [1, 2, 3, 4, 5, 6]\n";
  EXPECT_ERROR(text(s), "t.yaml:1:1: error: ", "more than 100000 points");
}

// ---------------------------------------------------------------------------------------
// Defaults and forms.

TEST(ScenarioDefaults, PaperValuesWhenNothingIsWritten) {
  const Scenario s = one("name: d\n");
  EXPECT_EQ(s.name, "d");
  ASSERT_EQ(s.dof(), 1);
  EXPECT_EQ(s.plant.M(0, 0), 10.0);
  EXPECT_EQ(s.plant.D(0, 0), 25.0);
  EXPECT_EQ(s.plant.K(0, 0), 0.0);
  EXPECT_EQ(s.task.z0, Vec::Zero(2));
  EXPECT_EQ(s.task.ref_h, (Vec(2) << 1, 0).finished());
  EXPECT_EQ(s.task.ref_r, (Vec(2) << 0.5, 0).finished());
  const Mat q = (Vec(2) << 1, 1e-4).finished().asDiagonal();
  EXPECT_EQ(s.weights.Qhh, q);
  EXPECT_EQ(s.weights.Qrr, q);
  EXPECT_EQ(s.weights.Qhr, Mat::Zero(2, 2));
  EXPECT_EQ(s.weights.Qrh, Mat::Zero(2, 2));
  EXPECT_EQ(s.weights.Rh, Mat::Constant(1, 1, 5e-4));
  EXPECT_EQ(s.weights.Rr, Mat::Constant(1, 1, 5e-4));
  EXPECT_EQ(s.weights.Rhr, Mat::Zero(1, 1));
  EXPECT_EQ(s.weights.Rrh, Mat::Zero(1, 1));
  EXPECT_EQ(s.controller.type, ControllerType::cgt);
  EXPECT_FALSE(s.controller.switching);
  EXPECT_EQ(s.controller.alpha, 0.5);
  EXPECT_TRUE(s.controller.alpha_schedule.empty());
  EXPECT_FALSE(s.controller.arbitration.enabled);
  EXPECT_EQ(s.human.model, "ideal");
  EXPECT_EQ(s.human.fit, "");
  EXPECT_EQ(s.human.noise.std, 0.0);
  EXPECT_EQ(s.human.noise.seed, 1u);
  EXPECT_EQ(s.human.saturation, kInf);
  EXPECT_EQ(s.human.rate_limit, kInf);
  EXPECT_FALSE(s.human.belief.type.has_value());
  EXPECT_FALSE(s.human.belief.alpha.has_value());
  EXPECT_EQ(s.sim.engine, "linear");
  EXPECT_EQ(s.sim.duration, 10.0);
  EXPECT_EQ(s.sim.dt, 0.001);
  EXPECT_EQ(s.sim.output_dt, 0.001);
  EXPECT_EQ(s.output_dt(), 0.001);
  EXPECT_EQ(s.sim.axis, "x");
  EXPECT_EQ(s.sim.axes, std::vector<std::string>{"x"});
  EXPECT_EQ(s.sim.sensor.seed, 2u);
  EXPECT_EQ(s.metrics.windows, std::vector<double>{10.0});
  EXPECT_FALSE(s.video.enabled);
  EXPECT_EQ(s.video.width, 640);
  EXPECT_EQ(s.video.height, 480);
  EXPECT_EQ(s.video.fps, 30.0);
}

TEST(ScenarioDefaults, DefaultsFollowTheDofAndTheDuration) {
  const Scenario s = one("plant: {dof: 2}\nsim: {duration: 4}\n");
  EXPECT_EQ(s.plant.M, 10.0 * Mat::Identity(2, 2));
  EXPECT_EQ(s.weights.Qhh, (Vec(4) << 1, 1, 1e-4, 1e-4).finished().asDiagonal().toDenseMatrix());
  EXPECT_EQ(s.task.ref_h, (Vec(4) << 1, 1, 0, 0).finished());
  EXPECT_EQ(s.task.ref_r, (Vec(4) << 0.5, 0.5, 0, 0).finished());
  EXPECT_EQ(s.metrics.windows, std::vector<double>{4.0});
}

TEST(ScenarioDefaults, NameDefaultsToASafeFileStem) {
  EXPECT_EQ(load_scenario_text("sim: {}\n", "dir/my_run-2.yaml").name, "my_run-2");
  EXPECT_EQ(load_scenario_text("sim: {}\n", "dir/my run.yaml").name, "scenario");
}

TEST(ScenarioForms, ScalarDiagonalAndFullMatricesMeanWhatTheySay) {
  const Scenario s =
      one("plant:\n  dof: 3\n  M: 2\n  D: [1, 2, 3]\n  K: [[4, 1, 0], [1, 5, 0], [0, 0, 6]]\n");
  EXPECT_EQ(s.plant.M, 2.0 * Mat::Identity(3, 3));
  Mat D = Mat::Zero(3, 3);
  D.diagonal() << 1, 2, 3;
  EXPECT_EQ(s.plant.D, D);
  Mat K(3, 3);
  K << 4, 1, 0, 1, 5, 0, 0, 0, 6;
  EXPECT_EQ(s.plant.K, K);
  // A 1x1 matrix in each form.
  for (const char* m : {"3", "[3]", "[[3]]"})
    EXPECT_EQ(one(std::string("plant: {M: ") + m + "}").plant.M(0, 0), 3.0);
}

TEST(ScenarioForms, SingularButSemidefiniteWeightsAreAccepted) {
  // [[1,1],[1,1]] has eigenvalues 0 and 2: PSD, not PD.
  const Scenario s = one("weights:\n  Qhh: [[1, 1], [1, 1]]\n");
  EXPECT_EQ(s.weights.Qhh.sum(), 4.0);
  EXPECT_ERROR(text("weights:\n  Rh: [[1, 1], [1, 1]]\nplant: {dof: 2}\n"),
               "t.yaml:2:7: error: ", "weights.Rh must be symmetric positive definite");
}

TEST(ScenarioForms, ControllerVariants) {
  const Scenario sched = one("controller:\n  alpha: [[1, 0.2], [2, 0.8]]\n");
  ASSERT_EQ(sched.controller.alpha_schedule.size(), 2u);
  EXPECT_EQ(sched.controller.alpha_schedule[1], std::make_pair(2.0, 0.8));
  EXPECT_EQ(sched.controller.alpha, 0.2);  // held before the first point
  const Scenario arb = load_scenario(kData + "/good/arbitration.yaml").points.at(0).scenario;
  EXPECT_TRUE(arb.controller.arbitration.enabled);
  EXPECT_TRUE(arb.controller.switching);
  EXPECT_EQ(arb.controller.arbitration.rate_limit, kInf);
  EXPECT_EQ(arb.controller.arbitration.alpha_min, 0.1);
  // alpha 0.3 < threshold 0.5: the robot leads at t = 0 with the default ncgt.
  EXPECT_EQ(arb.controller.type, ControllerType::ncgt);
  const Scenario full = load_scenario(kData + "/good/full.yaml").points.at(0).scenario;
  EXPECT_EQ(full.controller.type, ControllerType::lqr);  // 0.3 < 0.4: robot_leads = lqr
  EXPECT_EQ(full.human.noise.seed, 18446744073709551615ull);
  EXPECT_EQ(full.human.noise.kind, NoiseSpec::Kind::ou);
  EXPECT_EQ(full.human.belief.type, ControllerType::lqr);
  EXPECT_EQ(full.sim.output_dt, 0.01);
  EXPECT_EQ(full.human.fit, fs::weakly_canonical(kData + "/fits/fit.yaml").string());
}

TEST(ScenarioForms, AnchorsAndAliasesWithinTheLimit) {
  const Scenario s = load_scenario(kData + "/good/anchors.yaml").points.at(0).scenario;
  EXPECT_EQ(s.weights.Qrr, s.weights.Qhh);
  EXPECT_EQ(s.weights.Qrr(1, 1), 1e-4);
}

// ---------------------------------------------------------------------------------------
// extends

TEST(ScenarioExtends, LaterFileWinsKeyByKey) {
  const LoadedScenario l = load_scenario(kData + "/extends/child.yaml");
  ASSERT_EQ(l.points.size(), 2u);  // the base's sweep
  const Scenario& s = l.points[0].scenario;
  EXPECT_EQ(s.name, "child");
  EXPECT_EQ(s.plant.M(0, 0), 10.0);  // base
  EXPECT_EQ(s.plant.D(0, 0), 30.0);  // child
  EXPECT_EQ(s.controller.type, ControllerType::lqr);
  EXPECT_EQ(s.human.noise.std, 1.5);   // child, inside a base map
  EXPECT_EQ(s.human.noise.seed, 7u);   // base, next to it
  EXPECT_EQ(s.controller.alpha, 0.2);  // the sweep replaces the base's 0.3
  EXPECT_EQ(l.points[1].folder, "controller.alpha=0.4");

  const LoadedScenario g = load_scenario(kData + "/extends/grandchild.yaml");
  ASSERT_EQ(g.points.size(), 1u);  // `sweep: {}` drops the inherited sweep
  EXPECT_FALSE(g.has_sweep);
  EXPECT_EQ(g.points[0].folder, "");
  EXPECT_EQ(g.points[0].scenario.controller.type, ControllerType::ncgt);
  EXPECT_EQ(g.points[0].scenario.controller.alpha, 0.3);
  EXPECT_EQ(g.points[0].scenario.plant.D(0, 0), 30.0);
}

TEST(ScenarioExtends, PathsAreRelativeToTheFileThatWritesThem) {
  const LoadedScenario l = load_scenario(kData + "/extends/sub/deep.yaml");
  const Scenario& s = l.points.at(0).scenario;
  EXPECT_EQ(s.name, "deep");
  EXPECT_EQ(s.plant.D(0, 0), 30.0);
  EXPECT_EQ(s.human.model, "ioc");
  EXPECT_EQ(s.human.fit, fs::weakly_canonical(kData + "/fits/fit.yaml").string());
}

TEST(ScenarioExtends, ErrorsPointIntoTheBaseFile) {
  const std::string base = kData + "/extends/bad_base.yaml";
  EXPECT_ERROR(load_scenario(kData + "/extends/child_of_bad.yaml"),
               base + ":3:6: error: ", "plant.D must be positive semidefinite");
  // A child overriding the bad value is fine.
  TempDir dir;
  fs::copy(base, dir.path / "bad_base.yaml");
  const std::string child = dir.file("c.yaml", "extends: bad_base.yaml\nplant: {D: 3}\n");
  EXPECT_EQ(load_scenario(child).points.at(0).scenario.plant.D(0, 0), 3.0);
  // A sweep written in the base with a bad item: the error is at the item, in the base.
  dir.file("sb.yaml", "sweep:\n  controller.alpha: [0.5, -1]\n");
  const std::string c2 = dir.file("c2.yaml", "extends: sb.yaml\n");
  EXPECT_ERROR(load_scenario(c2), (dir.path / "sb.yaml").string() + ":2:27: error: ",
               "controller.alpha must be in (0, 1)");
}

TEST(ScenarioExtends, CyclesAndMissingBasesFailAtTheExtendsLine) {
  EXPECT_ERROR(load_scenario(kData + "/extends/cycle_a.yaml"),
               kData + "/extends/cycle_b.yaml:2:10: error: ", "extends cycle");
  EXPECT_ERROR(load_scenario(kData + "/extends/self.yaml"),
               kData + "/extends/self.yaml:1:10: error: ", "extends cycle");
  TempDir dir;
  const std::string p = dir.file("a.yaml", "name: a\nextends: gone/base.yaml\n");
  EXPECT_ERROR(load_scenario(p), p + ":2:10: error: ", "cannot read base file 'gone/base.yaml'");
  // A base that is itself broken YAML: the error is in the base.
  dir.file("broken.yaml", "plant: {M: 1\n");
  const std::string q = dir.file("q.yaml", "extends: broken.yaml\n");
  EXPECT_ERROR(load_scenario(q), (dir.path / "broken.yaml").string() + ":", "invalid YAML");
}

// ---------------------------------------------------------------------------------------
// --set

TEST(ScenarioSet, OverridesNestedKeysAndLists) {
  const Scenario s =
      one("name: s\nhuman: {noise: {std: 1, seed: 9}}\n",
          {"controller.alpha=0.3", "weights.Qrr=[0.1, 1e-4]", "human.noise.std=2",
           "task.ref_h=[2, 0]", "video.enabled=true", "plant.M=[[4]]", "sim.sensor={bias: 0.5}"});
  EXPECT_EQ(s.controller.alpha, 0.3);
  EXPECT_EQ(s.weights.Qrr, (Vec(2) << 0.1, 1e-4).finished().asDiagonal().toDenseMatrix());
  EXPECT_EQ(s.human.noise.std, 2.0);
  EXPECT_EQ(s.human.noise.seed, 9u);  // the untouched sibling stays
  EXPECT_EQ(s.task.ref_h(0), 2.0);
  EXPECT_TRUE(s.video.enabled);
  EXPECT_EQ(s.plant.M(0, 0), 4.0);
  EXPECT_EQ(s.sim.sensor.bias, 0.5);
  // The later --set of the same key wins; a schedule through --set.
  const Scenario t =
      one("name: t\n", {"controller.alpha=0.3", "controller.alpha=[[0, 0.7], [1, 0.2]]"});
  EXPECT_EQ(t.controller.alpha, 0.7);
  EXPECT_EQ(t.controller.alpha_schedule.size(), 2u);
}

TEST(ScenarioSet, AppliesAfterExtends) {
  const LoadedScenario l = load_scenario(kData + "/extends/child.yaml", {"plant.D=40"});
  EXPECT_EQ(l.points.at(0).scenario.plant.D(0, 0), 40.0);
}

TEST(ScenarioSet, ErrorsNameTheSetKey) {
  EXPECT_ERROR(one("name: a\n", {"controller.alhpa=0.3"}),
               "--set controller.alhpa: error: ", "'alhpa' is not a key of controller");
  EXPECT_ERROR(one("name: a\n", {"controller.alpha=2"}),
               "--set controller.alpha: error: ", "controller.alpha must be in (0, 1)");
  EXPECT_ERROR(one("name: a\n", {"weights.Qrr=[0.1,"}),
               "--set weights.Qrr: error: ", "invalid YAML");
  EXPECT_ERROR(one("name: a\n", {"controller.alpha"}),
               "--set controller.alpha: error: ", "expected KEY=VALUE");
  EXPECT_ERROR(one("name: a\n", {"human.noise={std: 1, foo: 2}"}),
               "--set human.noise: error: ", "unknown key 'foo' in human.noise");
  EXPECT_ERROR(one("name: a\n", {"sim.dt="}),
               "--set sim.dt: error: ", "sim.dt: expected a number, got nothing");
  EXPECT_ERROR(one("name: a\n", {"extends=b.yaml"}), "--set extends: error: ", "command line");
  EXPECT_ERROR(one("name: a\n", {"plant.M.x=1"}), "--set plant.M.x: error: ", "has no sub-keys");
  EXPECT_ERROR(one("name: a\n", {"name=a b"}), "--set name: error: ", "not a safe folder name");
  // plant.dof=2 with the default matrices is valid; a 1-DOF ref_h written in the file is not,
  // and that error is at the file's value.
  EXPECT_EQ(one("name: a\n", {"plant.dof=2"}).dof(), 2);
  EXPECT_ERROR(one("task: {ref_h: [1, 0]}\n", {"plant.dof=2"}),
               "t.yaml:1:15: error: ", "task.ref_h has 2 entries (expected 4");
  // A section written as a scalar in the file cannot take a sub-key.
  EXPECT_ERROR(one("human: 5\n", {"human.delay=0.1"}),
               "t.yaml:1:8: error: ", "human: expected a map of keys");
}

TEST(ScenarioSet, SweptKeysAreEditedThroughTheSweep) {
  const std::string f = "name: a\nsweep:\n  controller.alpha: [0.2, 0.5]\n";
  EXPECT_ERROR(text(f, {"controller.alpha=0.3"}), "--set controller.alpha: error: ",
               "controller.alpha is swept (sweep key 'controller.alpha' at t.yaml:3:3)");
  EXPECT_ERROR(text(f, {"controller={alpha: 0.3}"}), "--set controller: error: ", "is swept");
  const LoadedScenario l = text(f, {"sweep.controller.alpha=[0.1, 0.7, 0.8]"});
  ASSERT_EQ(l.points.size(), 3u);
  EXPECT_EQ(l.points[2].folder, "controller.alpha=0.8");
  EXPECT_EQ(l.points[2].scenario.controller.alpha, 0.8);
  const LoadedScenario added = text(f, {"sweep.controller.type=[lqr, ncgt]"});
  ASSERT_EQ(added.points.size(), 4u);
  EXPECT_EQ(added.points[1].folder, "controller.alpha=0.2,controller.type=ncgt");
  const LoadedScenario none = text(f, {"sweep={}", "controller.alpha=0.3"});
  ASSERT_EQ(none.points.size(), 1u);
  EXPECT_EQ(none.points[0].scenario.controller.alpha, 0.3);
  EXPECT_ERROR(text(f, {"sweep.controller.alpha=[0.1, 3]"}),
               "--set sweep.controller.alpha: error: ", "controller.alpha must be in (0, 1)");
  EXPECT_ERROR(text(f, {"sweep.controller.alhpa=[0.1]"}),
               "--set sweep.controller.alhpa: error: ", "not a key of controller");
}

TEST(ScenarioSet, FitPathFromTheCommandLineIsRelativeToTheWorkingDirectory) {
  const fs::path fit = fs::path(kData) / "fits" / "fit.yaml";
  const fs::path rel = fs::relative(fit, fs::current_path());
  const Scenario s = one("name: a\n", {"human.model=ioc", "human.fit=" + rel.string()});
  EXPECT_EQ(s.human.fit, fs::weakly_canonical(fit).string());
  EXPECT_ERROR(one("name: a\n", {"human.model=ioc", "human.fit=nope/fit.yaml"}),
               "--set human.fit: error: ", "no such file");
}

// ---------------------------------------------------------------------------------------
// sweep

TEST(ScenarioSweep, CartesianProductInFileOrderLastKeyFastest) {
  const LoadedScenario l = load_scenario(kSource + "/scenarios/paper/sim1.yaml");
  EXPECT_TRUE(l.has_sweep);
  EXPECT_EQ(l.name, "sim1");
  EXPECT_EQ(l.sweep_keys, (std::vector<std::string>{"controller.alpha", "controller.type"}));
  ASSERT_EQ(l.points.size(), 9u);
  const double alphas[] = {0.2, 0.5, 0.9};
  const ControllerType types[] = {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt};
  const char* names[] = {"cgt", "lqr", "ncgt"};
  const char* texts[] = {"0.2", "0.5", "0.9"};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const ScenarioPoint& p = l.points[3 * i + j];
      EXPECT_EQ(p.scenario.controller.alpha, alphas[i]);
      EXPECT_EQ(p.scenario.controller.type, types[j]);
      EXPECT_EQ(p.scenario.name, "sim1");
      EXPECT_EQ(p.folder,
                std::string("controller.alpha=") + texts[i] + ",controller.type=" + names[j]);
      ASSERT_EQ(p.sweep_values.size(), 2u);
      EXPECT_EQ(p.sweep_values[0],
                std::make_pair(std::string("controller.alpha"), std::string(texts[i])));
      EXPECT_EQ(p.scenario.metrics.windows, (std::vector<double>{3.5, 10}));
    }
}

TEST(ScenarioSweep, PaperFilesHaveThePapersPoints) {
  const LoadedScenario f4 = load_scenario(kSource + "/scenarios/paper/fig4.yaml");
  ASSERT_EQ(f4.points.size(), 57u);
  for (int i = 0; i < 19; ++i)
    for (int j = 0; j < 3; ++j)
      // Written as literals 0.05, 0.1, ...: exactly the double of (i + 1) / 20.
      EXPECT_EQ(f4.points[3 * i + j].scenario.controller.alpha, (i + 1) / 20.0);
  EXPECT_EQ(f4.points[0].scenario.metrics.windows, std::vector<double>{10});
  const LoadedScenario s2 = load_scenario(kSource + "/scenarios/paper/sim2.yaml");
  ASSERT_EQ(s2.points.size(), 18u);
  EXPECT_EQ(s2.points[0].scenario.weights.Qrr(0, 0), 0.1);
  EXPECT_EQ(s2.points[0].scenario.controller.alpha, 0.01);
  const LoadedScenario s3 = load_scenario(kSource + "/scenarios/paper/sim3.yaml");
  ASSERT_EQ(s3.points.size(), 9u);
  EXPECT_EQ(s3.points[0].folder, "weights.Rr=5e-5,controller.type=cgt");
  EXPECT_EQ(s3.points[8].scenario.weights.Rr(0, 0), 1e-3);
  EXPECT_EQ(s3.points[8].scenario.controller.alpha, 0.5);
  for (const LoadedScenario* l : {&f4, &s2, &s3}) {
    const Scenario& s = l->points[0].scenario;
    EXPECT_EQ(s.plant.M(0, 0), 10.0);
    EXPECT_EQ(s.plant.D(0, 0), 25.0);
    EXPECT_EQ(s.sim.duration, 10.0);
    EXPECT_EQ(s.sim.dt, 0.001);
    EXPECT_EQ(s.task.ref_r(0), 0.5);
  }
}

TEST(ScenarioSweep, NonScalarValuesAndQuotedStrings) {
  const LoadedScenario l =
      text("sweep:\n  weights.Qrr: [[1, 1e-4], [0.1, 1e-4]]\n  video.camera: [\"top\", side]\n");
  ASSERT_EQ(l.points.size(), 4u);
  EXPECT_EQ(l.points[0].folder, "weights.Qrr=[1,1e-4],video.camera=top");
  EXPECT_EQ(l.points[3].scenario.weights.Qrr(0, 0), 0.1);
  EXPECT_EQ(l.points[3].scenario.video.camera, "side");
}

TEST(ScenarioSweep, NoSweepMeansOnePointWithoutAFolder) {
  const LoadedScenario l = text("name: a\n");
  EXPECT_FALSE(l.has_sweep);
  ASSERT_EQ(l.points.size(), 1u);
  EXPECT_EQ(l.points[0].folder, "");
  EXPECT_TRUE(l.points[0].sweep_values.empty());
}

// ---------------------------------------------------------------------------------------
// resolved_yaml round trip

// Scenario files under `dir` (IOC fit files, whose top-level key is `ioc:`, are not scenarios).
std::vector<std::string> yaml_files_under(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml" &&
        !std::regex_search(read(e.path().string()), std::regex("(^|\n)ioc:")))
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_round_trip(const ScenarioPoint& p, const TempDir& dir) {
  const std::string path = dir.file("resolved.yaml", p.resolved_yaml());
  const LoadedScenario again = load_scenario(path);
  ASSERT_EQ(again.points.size(), 1u);
  EXPECT_EQ(scenario_difference(p.scenario, again.points[0].scenario), "") << p.resolved_yaml();
  EXPECT_EQ(again.points[0].resolved_yaml(), p.resolved_yaml());  // a fixed point
  EXPECT_FALSE(again.has_sweep);
}

TEST(ScenarioResolved, EveryShippedScenarioRoundTripsBitForBit) {
  TempDir dir;
  const std::vector<std::string> files = yaml_files_under(kSource + "/scenarios");
  ASSERT_GE(files.size(), 5u);
  size_t points = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const LoadedScenario l = load_scenario(f);
    for (const ScenarioPoint& p : l.points) {
      expect_round_trip(p, dir);
      ++points;
    }
  }
  EXPECT_GE(points, 57u + 18 + 9 + 9 + 1);
  for (const std::string& f : yaml_files_under(kData + "/good")) {
    SCOPED_TRACE(f);
    for (const ScenarioPoint& p : load_scenario(f).points) expect_round_trip(p, dir);
  }
}

TEST(ScenarioResolved, AwkwardDoublesRoundTrip) {
  TempDir dir;
  const LoadedScenario l = text(
      "plant: {M: 1.7976931348623157e308, D: 4.9e-324, K: 0.30000000000000004}\n"
      "task: {z0: [-0, 1e-300], ref_h: [0.1, -2.5e-17]}\n"
      "controller: {alpha: 0.1234567890123456789}\n"
      "human: {saturation: 1e300, noise: {seed: 0}}\n"
      "sim: {duration: 3, dt: 0.001}\nmetrics: {windows: [0.001, 1.1, 3]}\n");
  expect_round_trip(l.points.at(0), dir);
  const Scenario& s = l.points[0].scenario;
  EXPECT_TRUE(std::signbit(s.task.z0(0)));
  EXPECT_EQ(s.plant.D(0, 0), 4.9e-324);
}

TEST(ScenarioResolved, ContainsEveryKeyAndTheSeeds) {
  const std::string y = text("name: a\n").points.at(0).resolved_yaml();
  for (const char* key : {"plant:", "dof:", "task:", "weights:", "Rhr:", "controller:",
                          "switching:", "human:", "noise: {std: 0, kind: white, tau: 0.1, seed: 1}",
                          "saturation: .inf", "sim:", "output_dt:", "sensor:", "seed: 2}",
                          "metrics:", "windows: [10]", "video:", "quality:"})
    EXPECT_NE(y.find(key), std::string::npos) << key;
  EXPECT_EQ(y.find("sweep"), std::string::npos);
  EXPECT_EQ(y.find("extends"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// task.ref_h_schedule

TEST(ScenarioRefHSchedule, DefaultIsEmptyAndAnEmptyListIsNoSchedule) {
  EXPECT_TRUE(one("name: a\n").task.ref_h_schedule.empty());
  EXPECT_TRUE(one("task: {ref_h_schedule: []}\n").task.ref_h_schedule.empty());
  // Written only when given (like controller.arbitration): files without it resolve as before.
  EXPECT_EQ(text("name: a\n").points[0].resolved_yaml().find("ref_h_schedule"), std::string::npos);
}

TEST(ScenarioRefHSchedule, PairsInFlowAndBlockForm) {
  const Scenario s =
      one("plant: {dof: 2}\nsim: {duration: 8, dt: 0.001}\ntask:\n  ref_h_schedule:\n"
          "    - [3, [0.6, 0.1, 0, 0]]\n    - [7.999, [0.7, 0.2, 0, 0.05]]\n");
  ASSERT_EQ(s.task.ref_h_schedule.size(), 2u);
  EXPECT_EQ(s.task.ref_h_schedule[0].first, 3.0);
  EXPECT_EQ(s.task.ref_h_schedule[1].first, 7.999);  // the last step before the end
  EXPECT_EQ(s.task.ref_h_schedule[1].second(3), 0.05);
  EXPECT_EQ(s.task.ref_h_schedule[0].second.size(), 4);
}

TEST(ScenarioRefHSchedule, RoundTripsAndIsPartOfTheComparison) {
  TempDir dir;
  const LoadedScenario l = text(
      "task: {ref_h: [0.3, 0], ref_h_schedule: [[3.0, [0.6, 0]], [5.0000000000000001, "
      "[0.30000000000000004, -1e-17]]]}\n");
  expect_round_trip(l.points.at(0), dir);
  EXPECT_NE(l.points[0].resolved_yaml().find(
                "ref_h_schedule: [[3, [0.6, 0]], [5, [0.30000000000000004, -1e-17]]]"),
            std::string::npos)
      << l.points[0].resolved_yaml();
  Scenario other = l.points[0].scenario;
  other.task.ref_h_schedule[1].second(1) = 0;
  EXPECT_EQ(scenario_difference(l.points[0].scenario, other), "task.ref_h_schedule");
  other.task.ref_h_schedule.pop_back();
  EXPECT_EQ(scenario_difference(l.points[0].scenario, other), "task.ref_h_schedule");
}

TEST(ScenarioRefHSchedule, SetExtendsAndSweepLikeEveryKey) {
  TempDir dir;
  const std::string base =
      dir.file("base.yaml", "task: {ref_h: [0.3, 0], ref_h_schedule: [[3, [0.6, 0]]]}\n");
  // extends: the child replaces the list whole (or removes it with []).
  const std::string child = dir.file("child.yaml", "extends: base.yaml\ntask: {z0: [0, 0]}\n");
  EXPECT_EQ(load_scenario(child).points[0].scenario.task.ref_h_schedule.size(), 1u);
  const std::string none =
      dir.file("none.yaml", "extends: base.yaml\ntask: {ref_h_schedule: []}\n");
  EXPECT_TRUE(load_scenario(none).points[0].scenario.task.ref_h_schedule.empty());
  // An inherited error points into the base file.
  const std::string bad_base =
      dir.file("bad_base.yaml", "task:\n  ref_h_schedule: [[9, [0.6, 0]]]\n");
  const std::string bad = dir.file("bad.yaml", "extends: bad_base.yaml\nsim: {duration: 5}\n");
  EXPECT_ERROR(load_scenario(bad), bad_base + ":2:21: error: ",
               "task.ref_h_schedule[0] time must be at most sim.duration - sim.dt = 4.999");
  // --set
  const Scenario s = load_scenario(base, {"task.ref_h_schedule=[[2, [0.9, 0]], [4, [0.1, 0]]]"})
                         .points[0]
                         .scenario;
  ASSERT_EQ(s.task.ref_h_schedule.size(), 2u);
  EXPECT_EQ(s.task.ref_h_schedule[1].second(0), 0.1);
  EXPECT_ERROR(load_scenario(base, {"task.ref_h_schedule=[[2, [0.9]]]"}),
               "--set task.ref_h_schedule: error: ", "ref_h has 1 entries (expected 2");
  EXPECT_ERROR(load_scenario(base, {"task.ref_h_schedule=[[0, [0.9, 0]]]"}),
               "--set task.ref_h_schedule: error: ", "time must be > 0");
  // sweep: a schedule per point, the folder its compact flow form.
  const LoadedScenario sw = text("sweep:\n  task.ref_h_schedule: [[], [[3, [0.6, 0]]]]\n");
  ASSERT_EQ(sw.points.size(), 2u);
  EXPECT_TRUE(sw.points[0].scenario.task.ref_h_schedule.empty());
  EXPECT_EQ(sw.points[1].scenario.task.ref_h_schedule.at(0).second(0), 0.6);
  EXPECT_EQ(sw.points[1].folder, "task.ref_h_schedule=[[3,[0.6,0]]]");
  // The step rule depends on sim.dt: a sweep point can make an entry invalid.
  EXPECT_ERROR(
      text("sim: {duration: 10}\ntask: {ref_h_schedule: [[2.5, [0.6, 0]], [3.0, [0.7, 0]]]}\n"
           "sweep: {sim.dt: [0.1, 1]}\n"),
      "t.yaml:2:43: error: ", "takes effect at the same step as entry 0 (t = 3;");
}

// ---------------------------------------------------------------------------------------
// Robustness: random mutations of the shipped files never crash; they load or throw
// InputError, and what loads still round-trips.

TEST(ScenarioFuzz, RandomMutationsLoadOrFailCleanly) {
  std::vector<std::string> files = yaml_files_under(kSource + "/scenarios");
  for (const std::string& f : yaml_files_under(kData + "/good")) files.push_back(f);
  ASSERT_FALSE(files.empty());
  std::mt19937 rng(20240501);
  const std::string alphabet = ":-[]{},#&*!|>'\"\t\n .0123456789eE+~?%@`\\x";
  TempDir dir;
  int loaded = 0, rejected = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const std::string& file = files[rng() % files.size()];
    std::string t = read(file);
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const size_t pos = rng() % t.size();
      switch (rng() % 5) {
        case 0:
          t.resize(pos);
          break;
        case 1:
          t.erase(pos, 1 + rng() % 8);
          break;
        case 2:
          t.insert(pos, 1, alphabet[rng() % alphabet.size()]);
          break;
        case 3:
          t[pos] = alphabet[rng() % alphabet.size()];
          break;
        case 4: {  // duplicate a line
          const size_t start = t.rfind('\n', pos);
          const size_t begin = start == std::string::npos ? 0 : start + 1;
          const size_t end = t.find('\n', pos);
          t.insert(begin, t.substr(begin, (end == std::string::npos ? t.size() : end + 1) - begin));
          break;
        }
      }
    }
    try {
      const LoadedScenario l = load_scenario_text(t, file);
      ++loaded;
      for (const ScenarioPoint& p : l.points) {
        const LoadedScenario again = load_scenario_text(p.resolved_yaml(), file);
        EXPECT_EQ(scenario_difference(p.scenario, again.points.at(0).scenario), "") << t;
      }
    } catch (const InputError& e) {
      ++rejected;
      const std::string msg = e.what();
      EXPECT_FALSE(msg.empty());
      EXPECT_NE(msg.find(": error: "), std::string::npos) << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception " << e.what() << " on:\n" << t;
    }
  }
  // Both outcomes occur, so the test exercises both paths.
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace phrisim
