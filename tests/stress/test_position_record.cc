// PositionRecord (bounded-memory positions of long runs, spilled to a temporary file) must give
// exactly the settling time and overshoot of the in-memory computation on the same samples,
// including when the last exit from the band lies in an early, spilled chunk.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/metrics.h"

namespace {
using phrisim::PositionRecord;

void expect_same(const std::vector<double>& pos, int n, double dt) {
  PositionRecord rec(n);
  for (size_t j = 0; j < pos.size(); j += static_cast<size_t>(n)) rec.append(&pos[j]);
  ASSERT_EQ(rec.samples(), pos.size() / static_cast<size_t>(n));
  double ts_ref = -1, os_ref = -1, ts = -2, os = -2;
  phrisim::settling_and_overshoot(pos, n, dt, ts_ref, os_ref);
  phrisim::settling_and_overshoot(rec, dt, ts, os);
  EXPECT_EQ(ts, ts_ref);  // bitwise: the same samples in the same order
  EXPECT_EQ(os, os_ref);
}

TEST(PositionRecord, SpilledRecordGivesTheInMemoryResult3Dof) {
  // 200k samples x 3 DOF = 9 chunks: a step response that settles early, plus noise that
  // crosses the band once more inside chunk 2.
  const int n = 3;
  const size_t samples = 200000;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1e-4);
  std::vector<double> pos;
  for (size_t j = 0; j < samples; ++j)
    for (int i = 0; i < n; ++i) {
      const double t = 1e-3 * static_cast<double>(j);
      double x = (1.0 + i) * (1.0 - std::exp(-5.0 * t) * std::cos(3.0 * t)) + noise(rng);
      if (j == 150000 && i == 0) x += 0.5;  // a late excursion out of the band
      pos.push_back(x);
    }
  expect_same(pos, n, 1e-3);
}

TEST(PositionRecord, LastExitInAnEarlyChunk) {
  // 1 DOF, 300k samples: settled after sample 70000 (chunk 1 of 5), exactly at the final value
  // afterwards, so the answer comes from a spilled chunk.
  std::vector<double> pos(300000, 2.0);
  for (size_t j = 0; j < 70000; ++j) pos[j] = 2.0 * static_cast<double>(j) / 70000.0 * 1.1;
  expect_same(pos, 1, 1e-3);
  double ts = 0, os = 0;
  PositionRecord rec(1);
  for (double x : pos) rec.append(&x);
  phrisim::settling_and_overshoot(rec, 1e-3, ts, os);
  // Independent: 2.2 * j / 70000 leaves the band [1.96, 2.04] upwards at j = 2.04/2.2*70000.
  EXPECT_NEAR(ts, 1e-3 * 70000, 1e-9);
  EXPECT_NEAR(os, 100.0 * (2.2 * 69999.0 / 70000.0 - 2.0) / 2.0, 1e-9);
}

TEST(PositionRecord, ShortRecordsStayInMemoryAndMatch) {
  std::vector<double> pos{0.0, 0.5, 1.2, 1.0, 1.0};
  expect_same(pos, 1, 0.1);
  expect_same({}, 1, 0.1);
  expect_same({1.0}, 1, 0.1);
}

}  // namespace
