// solve_care on the paper's 2-state CGT joint system and a seeded random 12-state problem.
// The problems are written to care_problems.txt (or $PHRISIM_CARE_PROBLEMS) so that
// scipy_care.py times scipy.linalg.solve_continuous_are on exactly the same matrices.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <random>

#include "controllers/care.h"
#include "controllers/controllers.h"

namespace {

using phrisim::Mat;

struct Problem {
  std::string name;
  Mat A, B, Q, R;
};

Problem paper_joint() {
  // CGT joint system of the paper at alpha = 0.5: B = [B_h B_r], R_gt = blkdiag(alpha R_h,
  // (1 - alpha) R_r), Q_gt = alpha Q_hh + (1 - alpha) Q_rr.
  Problem p{"paper_cgt_2", Mat(2, 2), Mat(2, 2), Mat::Zero(2, 2), Mat::Zero(2, 2)};
  p.A << 0, 1, 0, -2.5;
  p.B << 0, 0, 0.1, 0.1;
  p.Q.diagonal() << 1, 1e-4;
  p.R.diagonal() << 2.5e-4, 2.5e-4;
  return p;
}

Problem random12() {
  std::mt19937 rng(12);
  std::normal_distribution<double> nd;
  auto rnd = [&](int r, int c) {
    Mat M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = nd(rng);
    return M;
  };
  Problem p{"random_12", rnd(12, 12), rnd(12, 6), Mat(), Mat()};
  const Mat C = rnd(12, 12), D = rnd(6, 6);
  p.Q = C.transpose() * C / 12.0 + 0.1 * Mat::Identity(12, 12);
  p.R = D.transpose() * D / 6.0 + 0.5 * Mat::Identity(6, 6);
  return p;
}

const std::vector<Problem>& problems() {
  static const std::vector<Problem> all = [] {
    std::vector<Problem> v{paper_joint(), random12()};
    const char* env = std::getenv("PHRISIM_CARE_PROBLEMS");
    std::ofstream out(env ? env : "care_problems.txt");
    out << std::setprecision(17);
    for (const Problem& p : v) {
      out << p.name << " " << p.A.rows() << " " << p.B.cols() << "\n";
      for (const Mat* M : {&p.A, &p.B, &p.Q, &p.R})
        for (Eigen::Index i = 0; i < M->rows(); ++i) {
          for (Eigen::Index j = 0; j < M->cols(); ++j) out << (*M)(i, j) << " ";
          out << "\n";
        }
    }
    return v;
  }();
  return all;
}

void BM_SolveCare(benchmark::State& state, int problem, phrisim::CareMethod method) {
  const Problem& p = problems()[problem];
  phrisim::CareOptions opt;
  opt.method = method;
  phrisim::CareResult r;
  for (auto _ : state) {
    r = phrisim::solve_care(p.A, p.B, p.Q, p.R, opt);
    benchmark::DoNotOptimize(r.P.data());
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  state.counters["residual"] = r.residual;
  state.SetLabel(r.method);
}

void BM_SolveCgtPaper(benchmark::State& state) {
  phrisim::Plant plant{Mat::Constant(1, 1, 10.0), Mat::Constant(1, 1, 25.0), Mat::Zero(1, 1)};
  phrisim::Weights w;
  w.Qhh = Mat::Zero(2, 2);
  w.Qhh.diagonal() << 1, 1e-4;
  w.Qrr = w.Qhh;
  w.Rh = Mat::Constant(1, 1, 5e-4);
  w.Rr = w.Rh;
  phrisim::Vec rh(2), rr(2);
  rh << 1, 0;
  rr << 0.5, 0;
  const phrisim::Game g = phrisim::make_game(plant, w, rh, rr);
  const auto type = static_cast<phrisim::ControllerType>(state.range(0));
  for (auto _ : state) {
    phrisim::ControllerGains c = phrisim::solve_controller(g, type, 0.5);
    benchmark::DoNotOptimize(c.K_h.data());
  }
  state.SetLabel(phrisim::to_string(type));
}

using phrisim::CareMethod;
BENCHMARK_CAPTURE(BM_SolveCare, paper2_auto, 0, CareMethod::automatic);
BENCHMARK_CAPTURE(BM_SolveCare, paper2_schur_newton, 0, CareMethod::schur_newton);
BENCHMARK_CAPTURE(BM_SolveCare, paper2_slicot, 0, CareMethod::slicot);
BENCHMARK_CAPTURE(BM_SolveCare, paper2_sda, 0, CareMethod::sda);
BENCHMARK_CAPTURE(BM_SolveCare, random12_auto, 1, CareMethod::automatic);
BENCHMARK_CAPTURE(BM_SolveCare, random12_schur_newton, 1, CareMethod::schur_newton);
BENCHMARK_CAPTURE(BM_SolveCare, random12_slicot, 1, CareMethod::slicot);
BENCHMARK_CAPTURE(BM_SolveCare, random12_sda, 1, CareMethod::sda);
BENCHMARK(BM_SolveCgtPaper)->Arg(0)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
