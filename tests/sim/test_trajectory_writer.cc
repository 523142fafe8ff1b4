#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "common/error.h"
#include "sim/trajectory_writer.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("phrisim_test_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(TrajectoryWriter, NumbersReadBackToTheSameDouble) {
  const fs::path dir = temp_dir("traj");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::vector<Sample> written;
  {
    TrajectoryWriter w(dir / "trajectory.csv", {1, false, {"q_1"}, false});
    for (int i = 0; i < 200; ++i) {
      Sample s;
      s.t = i * 0.001;
      s.z = Eigen::Vector2d(u(rng), u(rng) * 1e-9);
      s.u_h = s.u_r = s.u_h_nominal = s.f_meas = Vec::Constant(1, u(rng) / 3);
      s.extras = {u(rng)};
      w.write(s);
      written.push_back(s);
    }
    EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));  // only the .part until closed
    w.close();
  }
  std::ifstream in(dir / "trajectory.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x_1,v_1,uh_1,ur_1,uh_nominal_1,f_meas_1,q_1");
  for (const Sample& s : written) {
    ASSERT_TRUE(std::getline(in, line));
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(v.size(), 8u);
    EXPECT_EQ(v[0], s.t);
    EXPECT_EQ(v[1], s.z(0));
    EXPECT_EQ(v[2], s.z(1));
    EXPECT_EQ(v[3], s.u_h(0));
    EXPECT_EQ(v[7], s.extras[0]);
  }
  EXPECT_FALSE(std::getline(in, line));
  fs::remove_all(dir);
}

// The writer copies a field bit-equal to a recent one of its row instead of formatting it
// again; the file must be what formatting every field gives, for +0 against -0 (equal, yet
// "0" and "-0"), NaN, infinities, repeats near and beyond the look-back, and rows of blocks.
TEST(TrajectoryWriter, RepeatedValuesWriteWhatFormattingEachFieldWrites) {
  const fs::path dir = temp_dir("traj_repeat");
  const std::vector<std::string> extras = {"e_1", "e_2", "e_3", "e_4", "e_5", "e_6", "e_7", "e_8"};
  const double pool[] = {0.0,      -0.0,      1.0 / 3, -1.0 / 3, std::nan(""),
                         HUGE_VAL, -HUGE_VAL, 1e-300,  2.5e17,   0.1};
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> pick(0, std::size(pool) - 1);
  std::string expected = "t,x_1,v_1,uh_1,ur_1,uh_nominal_1,f_meas_1";
  for (const std::string& e : extras) expected += "," + e;
  expected += "\n";
  {
    TrajectoryWriter w(dir / "trajectory.csv", {1, false, extras, false});
    for (int i = 0; i < 5000; ++i) {  // more than two of the writer's blocks
      Sample s;
      s.t = pool[pick(rng)];
      s.z = Eigen::Vector2d(pool[pick(rng)], pool[pick(rng)]);
      s.u_h = Vec::Constant(1, pool[pick(rng)]);
      s.u_r = Vec::Constant(1, pool[pick(rng)]);
      s.u_h_nominal = Vec::Constant(1, pool[pick(rng)]);
      s.f_meas = s.u_h;
      for (size_t e = 0; e < extras.size(); ++e) s.extras.push_back(pool[pick(rng)]);
      w.write(s);
      const double row[] = {s.t, s.z(0), s.z(1), s.u_h(0), s.u_r(0), s.u_h_nominal(0), s.f_meas(0)};
      std::vector<double> all(std::begin(row), std::end(row));
      all.insert(all.end(), s.extras.begin(), s.extras.end());
      for (size_t c = 0; c < all.size(); ++c) {
        // std::to_chars directly: the shortest round-trip form, "nan", "inf", "-inf"
        char buf[64];
        expected.append(buf, std::to_chars(buf, buf + sizeof buf, all[c]).ptr);
        expected += c + 1 == all.size() ? '\n' : ',';
      }
    }
    w.close();
  }
  std::ifstream in(dir / "trajectory.csv", std::ios::binary);
  const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);
  fs::remove_all(dir);
}

TEST(TrajectoryWriter, AnUnclosedWriterLeavesNoFile) {
  const fs::path dir = temp_dir("unclosed");
  { TrajectoryWriter w(dir / "trajectory.csv", {2, true, {}, false}); }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(TrajectoryWriter, UnwritableDirectoryNamesThePath) {
  try {
    TrajectoryWriter w("/nonexistent_dir_phrisim/trajectory.csv", {1, false, {}, false});
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_phrisim/trajectory.csv"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace phrisim
