// The gain table against direct Riccati solves: exact at its nodes, within the stated bound
// between them, for every controller type, in 1 and 6 DOF.
#include <gtest/gtest.h>

#include "common/error.h"
#include "controllers/gain_table.h"
#include "support/games.h"

namespace phrisim {
namespace {

using support::cartesian6_scenario;
using support::game_of;
using support::paper_scenario;

// The bound the default table (65 Chebyshev solves resampled onto a 0.0125 logit grid, local
// cubic) is stated to meet on [0.05, 0.95]:
// relative Frobenius error of K_h, K_r, s_h and s_r against a direct solve.
constexpr double kTableBound = 2e-8;

std::vector<double> dense_alphas(double lo, double hi, int m) {
  std::vector<double> a;
  for (int i = 0; i < m; ++i) a.push_back(lo + (hi - lo) * (i + 0.5) / m);  // off the nodes
  return a;
}

void expect_bitwise(const InterpolatedGains& a, const ControllerGains& b) {
  EXPECT_TRUE(a.K_h == b.K_h);
  EXPECT_TRUE(a.K_r == b.K_r);
  EXPECT_TRUE(a.s_h == b.s_h);
  EXPECT_TRUE(a.s_r == b.s_r);
}

TEST(GainTable, OneDofWithinBoundOfDirectSolvesForEveryType) {
  const Game g = game_of(paper_scenario());
  for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
    const GainTable t(g, type, 0.05, 0.95);
    const TableError e = table_error(t, g, dense_alphas(0.05, 0.95, 900));
    EXPECT_LT(e.max_rel, kTableBound)
        << to_string(type) << " worst " << e.worst << " at alpha " << e.at_alpha;
    EXPECT_GT(e.max_rel, 0) << "interpolation between nodes cannot be exact";
  }
}

TEST(GainTable, SixDofWithinBoundOfDirectSolves) {
  const Game g = game_of(cartesian6_scenario());
  for (ControllerType type : {ControllerType::cgt, ControllerType::ncgt}) {
    const GainTable t(g, type, 0.05, 0.95);
    const TableError e = table_error(t, g, dense_alphas(0.05, 0.95, 45));
    EXPECT_LT(e.max_rel, kTableBound)
        << to_string(type) << " worst " << e.worst << " at alpha " << e.at_alpha;
  }
}

TEST(GainTable, CoarseLinearTableIsMeasurablyWorse) {
  // The error measure can fail: a 0.1-step linear table misses the bound by orders.
  const Game g = game_of(paper_scenario());
  GainTableOptions opt;
  opt.grid = GainGrid::uniform;
  opt.step = 0.1;
  opt.interp = GainInterp::linear;
  const GainTable t(g, ControllerType::cgt, 0.05, 0.95, {}, opt);
  EXPECT_GT(table_error(t, g, dense_alphas(0.05, 0.95, 200)).max_rel, 100 * kTableBound);
}

TEST(GainTable, ExactAtNodesAndAtRequestedAlphas) {
  const Game g = game_of(paper_scenario());
  const GainTable t(g, ControllerType::ncgt, 0.2, 0.8, {0.3141});
  InterpolatedGains out;
  for (double a : {0.2, t.solved_alphas()[7], 0.3141, 0.8}) {
    EXPECT_TRUE(t.eval(a, out)) << a;
    expect_bitwise(out, solve_ncgt(g, a));
  }
  EXPECT_FALSE(t.eval(0.31415, out));
  // Outside the range the ends are held.
  t.eval(0.9, out);
  expect_bitwise(out, solve_ncgt(g, 0.8));
}

TEST(GainTable, ChebyshevBarycentricAlsoMeetsTheBound) {
  const Game g = game_of(paper_scenario());
  GainTableOptions opt;
  opt.grid = GainGrid::chebyshev;
  opt.interp = GainInterp::barycentric;
  opt.chebyshev_nodes = 65;
  opt.resample_logit_step = 0;  // the global interpolant itself
  const GainTable t(g, ControllerType::cgt, 0.05, 0.95, {}, opt);
  EXPECT_LT(table_error(t, g, dense_alphas(0.05, 0.95, 500)).max_rel, kTableBound);
}

TEST(GainTable, SinglePointTable) {
  const Game g = game_of(paper_scenario());
  const GainTable t(g, ControllerType::cgt, 0.4, 0.4);
  InterpolatedGains out;
  EXPECT_TRUE(t.eval(0.4, out));
  expect_bitwise(out, solve_cgt(g, 0.4));
}

TEST(GainTable, RejectsBadRangesAndOptions) {
  const Game g = game_of(paper_scenario());
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.0, 0.5), InputError);
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.6, 0.5), InputError);
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.2, 1.0), InputError);
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.2, 0.5, {0.7}), InputError);
  GainTableOptions bad;
  bad.grid = GainGrid::uniform;
  bad.step = 0;
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.2, 0.5, {}, bad), InputError);
  GainTableOptions bary;
  bary.grid = GainGrid::uniform;
  bary.interp = GainInterp::barycentric;  // needs the Chebyshev grid
  EXPECT_THROW(GainTable(g, ControllerType::cgt, 0.2, 0.5, {}, bary), InputError);
}

TEST(GainTable, UnsolvableNodeIsARunErrorNamingTheAlpha) {
  Game g = game_of(paper_scenario());
  g.A(1, 1) = 5.0;  // unstable mode
  g.Bh.setZero();   // ... that no player can reach
  g.Br.setZero();
  try {
    GainTable t(g, ControllerType::cgt, 0.2, 0.5);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("alpha 0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace phrisim
