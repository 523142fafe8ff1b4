// CARE and Lyapunov: residuals, stabilisation, closed forms, a second algorithm, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/care.h"
#include "test_util.h"

namespace phrisim {
namespace {

using test::random_matrix;
using test::random_spd;

// Residual and closed-loop check written here, independently of care.cc.
double independent_residual(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& P) {
  const Mat G = B * R.inverse() * B.transpose();
  const Mat E = A.transpose() * P + P * A - P * G * P + Q;
  const double den = (A.transpose() * P).norm() + (P * A).norm() + (P * G * P).norm() + Q.norm();
  return E.norm() / den;
}

double max_real_eig(const Mat& M) {
  return Eigen::ComplexEigenSolver<Mat>(M).eigenvalues().real().maxCoeff();
}

void expect_solved(const CareResult& r, const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                   const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  EXPECT_LE(independent_residual(A, B, Q, R, r.P), 1e-10);
  EXPECT_LE(r.residual, 1e-10);  // same definition, evaluated by care.cc
  EXPECT_TRUE(r.stabilising);
  EXPECT_LT(max_real_eig(A - B * R.inverse() * B.transpose() * r.P), 0.0);
  EXPECT_EQ((r.P - r.P.transpose()).norm(), 0.0);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat>(r.P).eigenvalues().minCoeff(), -1e-10 * r.P.norm());
  EXPECT_LE((r.K - R.inverse() * B.transpose() * r.P).norm(), 1e-9 * (1 + r.K.norm()));
}

TEST(Care, RandomStabilisableSystems2To12States) {
  std::mt19937 rng(20240601);
  for (int n = 2; n <= 12; ++n) {
    for (int trial = 0; trial < 4; ++trial) {
      const int m = 1 + trial % std::max(1, n / 2);
      const Mat A = random_matrix(rng, n, n);  // typically unstable
      const Mat B = random_matrix(rng, n, m);
      const Mat C = random_matrix(rng, 1 + trial, n);  // rank-deficient Q, detectable a.s.
      const Mat Q = C.transpose() * C;
      const Mat R = random_spd(rng, m, 0.1);
      for (CareMethod method :
           {CareMethod::automatic, CareMethod::schur_newton, CareMethod::slicot, CareMethod::sda}) {
        CareOptions opt;
        opt.method = method;
        expect_solved(solve_care(A, B, Q, R, opt), A, B, Q, R,
                      "n=" + std::to_string(n) + " trial " + std::to_string(trial) + " method " +
                          std::to_string(static_cast<int>(method)));
      }
    }
  }
}

TEST(Care, SlicotSchurAndDoublingAgreeWithoutRefinement) {
  std::mt19937 rng(7);
  for (int n = 2; n <= 12; n += 2) {
    const Mat A = random_matrix(rng, n, n);
    const Mat B = random_matrix(rng, n, 2);
    const Mat Q = random_spd(rng, n, 0.1);
    const Mat R = random_spd(rng, 2, 0.5);
    CareOptions schur, slicot;
    schur.method = CareMethod::schur_newton;
    slicot.method = CareMethod::slicot;
    schur.newton_steps = slicot.newton_steps = 0;
    CareOptions doubling = schur;
    doubling.method = CareMethod::sda;
    const CareResult a = solve_care(A, B, Q, R, schur);
    const CareResult b = solve_care(A, B, Q, R, slicot);
    const CareResult c = solve_care(A, B, Q, R, doubling);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(a.method, "schur");
    EXPECT_EQ(b.method, "slicot-sb02od");
    EXPECT_EQ(c.method, "sda");
    EXPECT_LE((a.P - b.P).norm(), 1e-9 * b.P.norm()) << "n=" << n;
    EXPECT_LE((c.P - b.P).norm(), 1e-9 * b.P.norm()) << "n=" << n;
  }
}

// The doubling on the AVX2/FMA kernels (small_kernels_apply(12)) against the ordered real Schur
// method (LAPACK dgees with the stable eigenvalues selected, no doubling code) and SLICOT's
// generalized-Schur SB02OD, over many random 12-state systems of varied
// shape: unstable A, rank-deficient Q, 2-12 inputs, R spread over decades. Each keeps its Newton
// polish (the automatic path's; the three starting points are independent): on the hardest of
// these the doubling alone stops at a residual of 1e-8..1e-6 on either kernel (portable or
// AVX2), the Schur form at 1e-10.
TEST(Care, DoublingMatchesSchurReferenceOn200Random12StateSystems) {
  std::mt19937 rng(150015);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // At least two inputs: one input on a random 12-state A is nearly uncontrollable (P with
    // condition 1e8+, where even the Schur method misses the 1e-10 residual).
    const int n = 12, m = 2 + trial % 11, q = 1 + (trial * 7) % 12;
    // A fast unstable A (scaled by 3) only with 3+ inputs: with one input that makes P so
    // ill-conditioned that the two Schur references disagree beyond 1e-9 themselves.
    const Mat A = random_matrix(rng, n, n) * (trial % 3 == 0 && m > 2 ? 3.0 : 1.0);
    const Mat B = random_matrix(rng, n, m);
    const Mat C = random_matrix(rng, q, n);
    // Rank-deficient Q only with 2+ inputs and rank 3+ (a rank-1 Q with one input likewise).
    const bool singular_q = trial % 2 == 0 && m > 1 && q > 2;
    const Mat Q = C.transpose() * C + (singular_q ? 0.0 : 0.01) * Mat::Identity(n, n);
    const Mat R = random_spd(rng, m, 0.1) * std::pow(10.0, trial % 5 - 2);
    CareOptions sda, schur, slicot;
    sda.method = CareMethod::sda;
    schur.method = CareMethod::schur_newton;
    slicot.method = CareMethod::slicot;
    const CareResult a = solve_care(A, B, Q, R, sda);
    const CareResult b = solve_care(A, B, Q, R, schur);
    const CareResult c = solve_care(A, B, Q, R, slicot);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_TRUE(c.ok()) << c.message;
    ASSERT_LE((b.P - c.P).norm(), 1e-9 * c.P.norm());  // the references agree
    ASSERT_TRUE(a.ok()) << a.message;
    EXPECT_EQ(a.method.substr(0, 3), "sda");
    // The same bounds hold for the portable path (PHRISIM_NO_AVX2=1); a wrong kernel is off by
    // O(1). 1e-8: a few of these P have condition numbers of 1e7.
    EXPECT_LE((a.P - b.P).norm(), 1e-8 * b.P.norm());
    EXPECT_LE(independent_residual(A, B, Q, R, a.P), 1e-10);
    EXPECT_LT(max_real_eig(A - B * a.K), 0.0);
    ++solved;
  }
  EXPECT_EQ(solved, 200);
}

// Damped double integrator m a + d v = u: A = [[0,1],[0,-c]], B = [0; b] with c = d/m, b = 1/m.
// With P = [[p1,p2],[p2,p3]] the ARE's entries give
//   (1,1): q1 - (b^2/r) p2^2 = 0                      -> p2 = sqrt(q1 r) / b
//   (2,2): 2 p2 - 2 c p3 - (b^2/r) p3^2 + q2 = 0      -> p3 = (2 p2 + q2) / (c + sqrt(c^2 +
//   (b^2/r)(2 p2 + q2))) (1,2): p1 - c p2 - (b^2/r) p2 p3 = 0              -> p1 = c p2 + (b^2/r)
//   p2 p3
Mat double_integrator_P(double m, double d, double q1, double q2, double r) {
  const double c = d / m, b = 1.0 / m, g = b * b / r;
  const double p2 = std::sqrt(q1 * r) / b;
  const double p3 = (2 * p2 + q2) / (c + std::sqrt(c * c + g * (2 * p2 + q2)));
  const double p1 = c * p2 + g * p2 * p3;
  Mat P(2, 2);
  P << p1, p2, p2, p3;
  return P;
}

TEST(Care, DampedDoubleIntegratorClosedForm) {
  struct Case {
    double m, d, q1, q2, r;
  };
  for (const Case& k :
       {Case{10, 25, 1, 1e-4, 5e-4}, Case{1, 0, 1, 0, 1}, Case{2, 0.5, 3, 2, 0.1},
        Case{10, 25, 1, 1e-4, 1e-8}, Case{1, 1, 1e8, 1e-8, 1e-8}, Case{0.1, 100, 1e-4, 1e4, 1e4}}) {
    Mat A(2, 2), B(2, 1);
    A << 0, 1, 0, -k.d / k.m;
    B << 0, 1 / k.m;
    const Mat Q = test::Vec2(k.q1, k.q2).asDiagonal();
    const Mat R = Mat::Constant(1, 1, k.r);
    const Mat P_exact = double_integrator_P(k.m, k.d, k.q1, k.q2, k.r);
    const CareResult res = solve_care(A, B, Q, R);
    expect_solved(res, A, B, Q, R, "double integrator r=" + std::to_string(k.r));
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        EXPECT_NEAR(res.P(i, j), P_exact(i, j), 1e-10 * std::abs(P_exact(i, j)))
            << "entry " << i << j << " m=" << k.m << " r=" << k.r;
  }
}

// CAREX (Benner, Laub, Mehrmann 1995), examples with known solutions, written out by hand.
TEST(Care, CarexLaub1979Examples) {
  {  // Example 1: double integrator, X = [[2,1],[1,2]].
    Mat A(2, 2), B(2, 1), Q(2, 2), X(2, 2);
    A << 0, 1, 0, 0;
    B << 0, 1;
    Q << 1, 0, 0, 2;
    X << 2, 1, 1, 2;
    const CareResult r = solve_care(A, B, Q, Mat::Identity(1, 1));
    expect_solved(r, A, B, Q, Mat::Identity(1, 1), "CAREX 1.1");
    EXPECT_LE((r.P - X).norm(), 1e-13 * X.norm());
  }
  {  // Example 2: C = [3 2], X = (1 + sqrt 2) [[9,6],[6,4]].
    Mat A(2, 2), B(2, 1), C(1, 2);
    A << 4, 3, -4.5, -3.5;
    B << 1, -1;
    C << 3, 2;
    const Mat Q = C.transpose() * C;
    const Mat X = (1 + std::sqrt(2.0)) * Q;
    const CareResult r = solve_care(A, B, Q, Mat::Identity(1, 1));
    expect_solved(r, A, B, Q, Mat::Identity(1, 1), "CAREX 1.2");
    EXPECT_LE((r.P - X).norm(), 1e-12 * X.norm());
  }
}

// Near-uncontrollable: A = diag(1, -2), B = [eps; 0], Q = [1 1]'[1 1], R = 1. Entry-wise
//   2 x1 - eps^2 x1^2 + 1 = 0, -x2 - eps^2 x1 x2 + 1 = 0, -4 x3 - eps^2 x2^2 + 1 = 0.
TEST(Care, NearUncontrollableClosedForm) {
  for (double eps : {1.0, 1e-2, 1e-4, 1e-6}) {
    Mat A(2, 2), B(2, 1), Q(2, 2);
    A << 1, 0, 0, -2;
    B << eps, 0;
    Q << 1, 1, 1, 1;
    const double s = std::sqrt(1 + eps * eps);
    const double x1 = (1 + s) / (eps * eps);
    const double x2 = 1 / (2 + s);
    const double x3 = (1 - eps * eps * x2 * x2) / 4;
    const CareResult r = solve_care(A, B, Q, Mat::Identity(1, 1));
    expect_solved(r, A, B, Q, Mat::Identity(1, 1),
                  "near-uncontrollable eps=" + std::to_string(eps));
    EXPECT_NEAR(r.P(0, 0), x1, 1e-10 * x1) << eps;
    EXPECT_NEAR(r.P(0, 1), x2, 1e-8 * x2) << eps;
    EXPECT_NEAR(r.P(1, 1), x3, 1e-8 * x3) << eps;
  }
}

// Lightly damped oscillators (CAREX 2.x style: Hamiltonian eigenvalues close to the imaginary
// axis as eps -> 0), badly scaled states and weights spanning 1e-8..1e8.
TEST(Care, HardBenchmarks) {
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    Mat A(4, 4);
    A << -eps, 1, 0, 0, -1, -eps, 0, 0, 0, 0, eps, 1, 0, 0, -1, eps;
    const Mat B = Mat::Ones(4, 1);
    const Mat Q = Mat::Identity(4, 4), R = Mat::Identity(1, 1);
    expect_solved(solve_care(A, B, Q, R), A, B, Q, R, "oscillators eps=" + std::to_string(eps));
  }
  std::mt19937 rng(99);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 6;
    const Mat A0 = random_matrix(rng, n, n), B0 = random_matrix(rng, n, 2);
    Vec t(n);
    t << 1e-4, 1e-2, 1, 1, 1e2, 1e4;  // state scaling T: ill-conditioned A = T^-1 A0 T
    const Mat A = t.cwiseInverse().asDiagonal() * A0 * t.asDiagonal();
    const Mat B = t.cwiseInverse().asDiagonal() * B0;
    const Mat Q = t.asDiagonal() * Mat::Identity(n, n) * t.asDiagonal();
    const Mat R = Mat::Identity(2, 2);
    const CareResult r = solve_care(A, B, Q, R);
    expect_solved(r, A, B, Q, R, "badly scaled trial " + std::to_string(trial));
    // With x0 = T x, P = T P0 T where P0 solves the unscaled problem: compare by a second solve.
    const CareResult r0 = solve_care(A0, B0, Mat::Identity(n, n), R);
    ASSERT_TRUE(r0.ok());
    const Mat P_back = t.cwiseInverse().asDiagonal() * r.P * t.cwiseInverse().asDiagonal();
    EXPECT_LE((P_back - r0.P).norm(), 1e-8 * r0.P.norm()) << trial;
  }
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 4;
    const Mat A = random_matrix(rng, n, n), B = random_matrix(rng, n, 2);
    Vec q(n);
    q << 1e8, 1, 1e-4, 1e-8;
    const Mat Q = q.asDiagonal();
    // R itself well conditioned (scipy refuses cond(R) = 1e16 as numerically singular).
    Mat R = Mat::Zero(2, 2);
    R.diagonal() << (trial % 2 ? 1e-8 : 1e8), (trial % 2 ? 1e-6 : 1e8);
    expect_solved(solve_care(A, B, Q, R), A, B, Q, R,
                  "weights 1e-8..1e8 trial " + std::to_string(trial));
  }
  // Cheap control R = 1e-8: fully actuated random systems reach the tolerance.
  for (int n : {3, 8}) {
    const Mat A = random_matrix(rng, n, n), B = random_matrix(rng, n, n);
    const Mat Q = Mat::Identity(n, n), R = 1e-8 * Mat::Identity(n, n);
    expect_solved(solve_care(A, B, Q, R), A, B, Q, R, "cheap control n=" + std::to_string(n));
  }
  // Under-actuated cheap control on random A is ill-conditioned (cond P ~ 1e5..1e9; scipy's
  // residual there is 1e-8..1e-5 too): the result must be stabilising and its status honest.
  for (int n : {3, 8}) {
    const Mat A = random_matrix(rng, n, n), B = random_matrix(rng, n, 1);
    const Mat Q = Mat::Identity(n, n), R = Mat::Constant(1, 1, 1e-8);
    const CareResult r = solve_care(A, B, Q, R);
    EXPECT_TRUE(r.stabilising) << r.message;
    EXPECT_LT(max_real_eig(A - B * r.K), 0.0);
    // Honest residual: an evaluation written here agrees up to its own rounding (ill-conditioned).
    EXPECT_LE(independent_residual(A, B, Q, R, r.P), 10 * r.residual + 1e-15);
    EXPECT_EQ(r.status, r.residual <= 1e-10 ? SolveStatus::ok : SolveStatus::inaccurate);
    EXPECT_LE(r.residual, 1e-5);
    if (!r.ok()) {
      EXPECT_NE(r.message.find("relative residual"), std::string::npos) << r.message;
    }
  }
}

TEST(Care, UnstabilisableReportedAsNotStabilising) {
  {  // Unstable mode 1 not reached by B.
    Mat A(2, 2), B(2, 1);
    A << 1, 0, 0, -1;
    B << 0, 1;
    for (CareMethod method :
         {CareMethod::automatic, CareMethod::schur_newton, CareMethod::slicot, CareMethod::sda}) {
      CareOptions opt;
      opt.method = method;
      const CareResult r = solve_care(A, B, Mat::Identity(2, 2), Mat::Identity(1, 1), opt);
      EXPECT_EQ(r.status, SolveStatus::not_stabilising) << r.method << " " << r.message;
      EXPECT_FALSE(r.stabilising);
      EXPECT_FALSE(r.message.empty());
    }
  }
  {  // Undamped oscillator with no input authority: Hamiltonian eigenvalues +-i.
    Mat A(2, 2);
    A << 0, 1, -1, 0;
    const CareResult r = solve_care(A, Mat::Zero(2, 1), Mat::Identity(2, 2), Mat::Identity(1, 1));
    EXPECT_EQ(r.status, SolveStatus::not_stabilising) << r.message;
  }
}

TEST(Care, InvalidInputsAreNamed) {
  const Mat A = Mat::Identity(2, 2), B = Mat::Ones(2, 1), Q = Mat::Identity(2, 2);
  const Mat R = Mat::Identity(1, 1);
  auto expect_invalid = [](const CareResult& r, const std::string& needle) {
    EXPECT_EQ(r.status, SolveStatus::invalid_input);
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
    // No candidate solution: no residual to report (a 0 would read as an exact solve).
    EXPECT_TRUE(std::isnan(r.residual)) << r.residual;
  };
  expect_invalid(solve_care(Mat::Ones(2, 3), B, Q, R), "A must be square");
  expect_invalid(solve_care(A, Mat::Ones(3, 1), Q, R), "B must have 2 rows");
  expect_invalid(solve_care(A, B, Mat::Identity(3, 3), R), "Q must be 2x2");
  expect_invalid(solve_care(A, B, Q, Mat::Identity(2, 2)), "R must be 1x1");
  Mat bad = A;
  bad(0, 1) = std::nan("");
  expect_invalid(solve_care(bad, B, Q, R), "A has non-finite");
  Mat Qns = Q;
  Qns(0, 1) = 0.5;
  expect_invalid(solve_care(A, B, Qns, R), "Q must be symmetric");
  expect_invalid(solve_care(A, B, -Q, R), "Q must be positive semi-definite");
  expect_invalid(solve_care(A, B, Q, Mat::Constant(1, 1, -1e-3)), "R must be positive definite");
  expect_invalid(solve_care(A, B, Q, Mat::Zero(1, 1)), "R must be positive definite");
}

TEST(Lyapunov, ResidualAndKroneckerSolution) {
  std::mt19937 rng(3);
  for (int n : {1, 2, 5, 12}) {
    const Mat A = random_matrix(rng, n, n) - 3.0 * std::sqrt(n) * Mat::Identity(n, n);
    const Mat Q = random_spd(rng, n);
    const LyapunovResult lr = solve_lyapunov(A, Q);
    ASSERT_TRUE(lr.ok()) << lr.message;
    const Mat& X = lr.X;
    EXPECT_LE((A.transpose() * X + X * A + Q).norm(), 1e-12 * Q.norm() * (1 + X.norm())) << n;
    // vec(A'X + XA) = (I (x) A' + A' (x) I) vec X.
    Mat L = Mat::Zero(n * n, n * n);
    for (int j = 0; j < n; ++j) {
      L.block(j * n, j * n, n, n) += A.transpose();  // I (x) A'
      for (int i = 0; i < n; ++i)
        L.block(i * n, j * n, n, n) += A(j, i) * Mat::Identity(n, n);  // A' (x) I
    }
    const Vec x = L.partialPivLu().solve(-Eigen::Map<const Vec>(Q.data(), n * n));
    EXPECT_LE((Eigen::Map<const Vec>(X.data(), n * n) - x).norm(), 1e-10 * x.norm()) << n;
  }
  EXPECT_EQ(solve_lyapunov(Mat::Identity(2, 3), Mat::Identity(2, 2)).status,
            SolveStatus::invalid_input);
  // A = 0: the Lyapunov operator is singular.
  const LyapunovResult singular = solve_lyapunov(Mat::Zero(2, 2), Mat::Identity(2, 2));
  EXPECT_EQ(singular.status, SolveStatus::no_convergence);
  EXPECT_EQ(singular.X.size(), 0);
  EXPECT_NE(singular.message.find("singular"), std::string::npos) << singular.message;
}

}  // namespace
}  // namespace phrisim
