#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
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
