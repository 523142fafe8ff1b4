// The human estimators (controllers/human_estimator.h) against truths from outside them: batch
// least squares computed here, a known law recovered, the Riccati identity behind Qh_est, the
// observer's zero error at the true law, the force integral summed here.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <random>

#include "controllers/care.h"
#include "controllers/game.h"
#include "controllers/human_estimator.h"

namespace phrisim {
namespace {

Vec v2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}
Mat row2(double a, double b) {
  Mat m(1, 2);
  m << a, b;
  return m;
}

// A 1-DOF closed loop stepped with the exact ZOH: the human's law u_h = -K (z - s) (+ noise),
// the robot's u_r = -K_r (z - s_r) + an excitation w(t).
struct Loop {
  Mat A, B, Phi, Gam;
  double dt = 0.001;
  Loop(double m, double d, double k, double dt_) : dt(dt_) {
    const PlantStateSpace ss =
        plant_state_space({Mat::Constant(1, 1, m), Mat::Constant(1, 1, d), Mat::Constant(1, 1, k)});
    A = ss.A;
    B = ss.B;
    Mat F = Mat::Zero(3, 3);
    F.topLeftCorner(2, 2) = A;
    F.topRightCorner(2, 1) = B;
    const Mat E = (F * dt).exp();
    Phi = E.topLeftCorner(2, 2);
    Gam = E.topRightCorner(2, 1);
  }
  Vec step(const Vec& z, const Vec& u) const { return Phi * z + Gam * u; }
};

struct Samples {
  std::vector<Vec> z, uh, ur;
};

Samples run(const Loop& L, const Mat& K, const Vec& s, const Mat& Kr, const Vec& sr, int steps,
            double excite, double noise = 0, unsigned seed = 3) {
  Samples out;
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0, 1);
  Vec z = Vec::Zero(2);
  for (int k = 0; k < steps; ++k) {
    const double t = k * L.dt;
    const Vec uh = -K * (z - s) + Vec::Constant(1, noise * nd(rng));
    const Vec ur =
        -Kr * (z - sr) + Vec::Constant(1, excite * (std::sin(3.1 * t) + std::sin(7.3 * t)));
    out.z.push_back(z);
    out.uh.push_back(uh);
    out.ur.push_back(ur);
    z = L.step(z, uh + ur);
  }
  return out;
}

EstimatorSetup setup_for(const Loop& L, const Mat& K0, const Vec& s0) {
  EstimatorSetup s;
  s.A = L.A;
  s.B = L.B;
  s.dt = L.dt;
  s.prior_K = K0;
  s.prior_s = s0;
  return s;
}

// The weighted ridge solution RLS computes recursively:
// theta = (l^N P0^-1 + sum l^(N-i) phi phi')^-1 (l^N P0^-1 theta0 + sum l^(N-i) phi u').
Mat batch_ls(const Samples& d, double lambda, double p0, const Mat& theta0) {
  const Eigen::Index m = theta0.rows();
  const size_t N = d.z.size();
  Mat H = std::pow(lambda, static_cast<double>(N)) / p0 * Mat::Identity(m, m);
  Mat r = std::pow(lambda, static_cast<double>(N)) / p0 * theta0;
  for (size_t i = 0; i < N; ++i) {
    Vec phi(m);
    phi << -d.z[i], 1.0;
    const double w = std::pow(lambda, static_cast<double>(N - 1 - i));
    H += w * phi * phi.transpose();
    r += w * phi * d.uh[i].transpose();
  }
  return H.ldlt().solve(r);
}

const Loop kPaper(10, 25, 0, 0.001);

// Every sample of `d`, 1 ms apart from t = 0.
void feed(HumanEstimator& est, const Samples& d) {
  for (size_t i = 0; i < d.z.size(); ++i) est.add(i * 1e-3, d.z[i], d.uh[i], d.ur[i]);
}

// The observer of the exactness tests, started at the true law: fast adaptation of Ph_est and
// of the intercept, so that any error would move them.
EstimatorSpec fast_observer() {
  EstimatorSpec spec;
  spec.kind = EstimatorKind::observer;
  spec.update = ObserverUpdate::gradient;  // Li's
  spec.gamma = 1e4;
  spec.bias_gain = 1e3;
  return spec;
}

// The true law K to 1e-9 and its set-point 1.
void expect_law(const HumanEstimate& e, const Mat& K) {
  EXPECT_LT((e.K_h - K).norm() / K.norm(), 1e-9) << e.K_h;
  EXPECT_NEAR(e.s_h(0), 1.0, 1e-9);
}

// RLS from the prior (K0, s0) over the samples `d` against weighted batch least squares from
// the same prior: the relative difference of the parameter vectors (K_h', c).
double rls_against_batch_ls(const Samples& d, const EstimatorSpec& spec, const Mat& K0,
                            const Vec& s0) {
  auto est = make_human_estimator(spec, setup_for(kPaper, K0, s0));
  feed(*est, d);
  Mat theta0(3, 1);
  theta0 << K0.transpose(), K0 * s0;
  const Mat ls = batch_ls(d, spec.forgetting, spec.initial_covariance, theta0);
  const HumanEstimate& e = est->estimate();
  Mat theta(3, 1);
  theta << e.K_h.transpose(), e.c;
  return (theta - ls).norm() / ls.norm();
}

TEST(Estimator, RlsEqualsBatchLeastSquaresWithoutForgetting) {
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 2.0, 0.5);
  EstimatorSpec spec;
  spec.forgetting = 1.0;
  spec.jump_threshold = 0;  // plain RLS
  spec.initial_covariance = 1e2;
  EXPECT_LT(rls_against_batch_ls(d, spec, row2(10, 1), v2(0.5, 0)), 1e-9);
}

TEST(Estimator, UniformForgettingRlsEqualsWeightedLeastSquares) {
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 2000, 5.0, 0.5);
  EstimatorSpec spec;
  spec.forgetting = 0.999;
  spec.directional = false;  // uniform forgetting: the weighted least squares below
  spec.jump_threshold = 0;
  spec.initial_covariance = 10;  // the data shrink P: the wind-up guard never acts
  EXPECT_LT(rls_against_batch_ls(d, spec, row2(10, 1), v2(0.2, 0)), 1e-9);
}

TEST(Estimator, TwoDofRlsEqualsBatchLeastSquares) {
  // Two DOF (the general-size path; one DOF runs on fixed-size types): directional RLS with
  // lambda = 1 is the ridge least-squares solution, each output column on the same regressor.
  const Mat I2 = Mat::Identity(2, 2);
  const PlantStateSpace ss = plant_state_space({10 * I2, 25 * I2, Mat::Zero(2, 2)});
  Mat K(2, 4), Kr(2, 4);
  K << 40, 5, 12, 1, -3, 30, 2, 9;
  Kr << 30, 0, 10, 0, 0, 20, 0, 8;
  Vec s(4), sr(4);
  s << 1, -0.5, 0, 0;
  sr << 0.5, 0.2, 0, 0;
  std::mt19937 rng(5);
  std::normal_distribution<double> nd(0, 1);
  Samples d;
  Vec z = Vec::Zero(4);
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    Vec uh = -K * (z - s), ur = -Kr * (z - sr);
    uh(0) += 0.5 * nd(rng);
    uh(1) += 0.5 * nd(rng);
    ur(0) += 2 * std::sin(3.1 * t);
    ur(1) += 2 * std::sin(7.3 * t + 1);
    d.z.push_back(z);
    d.uh.push_back(uh);
    d.ur.push_back(ur);
    z += 1e-3 * (ss.A * z + ss.B * (uh + ur));
  }
  EstimatorSpec spec;
  spec.forgetting = 1.0;
  spec.jump_threshold = 0;
  spec.initial_covariance = 1e2;
  EstimatorSetup setup;
  setup.A = ss.A;
  setup.B = ss.B;
  setup.prior_K = Mat::Constant(2, 4, 1.0);
  setup.prior_s = Vec::Zero(4);
  auto est = make_human_estimator(spec, setup);
  for (size_t i = 0; i < d.z.size(); ++i) est->add(i * 1e-3, d.z[i], d.uh[i], d.ur[i]);
  Mat theta0(5, 2);
  theta0 << setup.prior_K.transpose(), (setup.prior_K * setup.prior_s).transpose();
  const Mat ls = batch_ls(d, 1.0, spec.initial_covariance, theta0);
  const HumanEstimate& e = est->estimate();
  Mat theta(5, 2);
  theta << e.K_h.transpose(), e.c.transpose();
  EXPECT_LT((theta - ls).norm() / ls.norm(), 1e-9);
  EXPECT_TRUE(e.identifiable);
}

TEST(Estimator, RlsRecoversANoiseFreeLawAndItsSetPoint) {
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 0.0);
  auto est = make_human_estimator({}, setup_for(kPaper, row2(10, 1), v2(0.5, 0)));
  feed(*est, d);
  const HumanEstimate& e = est->estimate();
  EXPECT_LT((e.K_h - K).norm() / K.norm(), 1e-5) << e.K_h;
  EXPECT_NEAR(e.s_h(0), 1.0, 1e-5);
  EXPECT_EQ(e.s_h(1), 0.0);
  EXPECT_TRUE(e.identifiable);
}

TEST(Estimator, AtRestNothingIsIdentifiedAndTheEstimateStaysBounded) {
  // Both players aim at the start: z stays 0, u_h = 0, the regressor never moves.
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(0, 0), Kr, v2(0, 0), 10000, 0.0);
  for (int mode = 0; mode < 3; ++mode) {  // rls directional, rls uniform, observer
    const EstimatorKind kind = mode < 2 ? EstimatorKind::rls : EstimatorKind::observer;
    EstimatorSpec spec;
    spec.kind = kind;
    spec.directional = mode != 1;
    spec.forgetting = 0.99;  // fast forgetting: without the guard P would grow as 0.99^-k
    const Mat K0 = row2(10, 1);
    auto est = make_human_estimator(spec, setup_for(kPaper, K0, v2(0, 0)));
    feed(*est, d);
    const HumanEstimate& e = est->estimate();
    EXPECT_FALSE(e.identifiable) << mode;
    EXPECT_TRUE(e.K_h.allFinite());
    EXPECT_LT((e.K_h - K0).norm(), 1e-9) << mode << ": " << e.K_h;
    EXPECT_LT(e.c.norm(), 1e-9);
  }
}

class RlsModes : public ::testing::TestWithParam<bool> {};

TEST_P(RlsModes, FollowsAMindChangeWithoutSpoilingTheGain) {
  // The set-point moves from 1 to 0.3 at 3 s (at rest): the jump detector lets c follow at
  // once, K_h keeps its value.
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  Samples a = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 0.0);
  EstimatorSpec spec;
  spec.directional = GetParam();
  auto est = make_human_estimator(spec, setup_for(kPaper, row2(10, 1), v2(0.5, 0)));
  feed(*est, a);
  EXPECT_NEAR(est->estimate().s_h(0), 1.0, 1e-5);
  Vec z = a.z.back();
  z = kPaper.step(z, a.uh.back() + a.ur.back());
  for (int k = 0; k < 2000; ++k) {
    const Vec uh = -K * (z - v2(0.3, 0)), ur = -Kr * (z - v2(0.5, 0));
    est->add(3 + k * 1e-3, z, uh, ur);
    z = kPaper.step(z, uh + ur);
  }
  EXPECT_NEAR(est->estimate().s_h(0), 0.3, 1e-5);
  EXPECT_LT((est->estimate().K_h - K).norm() / K.norm(), 1e-5);
  EXPECT_GE(est->estimate().jumps, 1);  // the change (the first samples may count one too)
  EXPECT_LE(est->estimate().jumps, 3);
}

INSTANTIATE_TEST_SUITE_P(Estimator, RlsModes, ::testing::Bool());

TEST(Estimator, ObserverIsExactAtTheTrueLaw) {
  // Started at the true law, the observer's prediction is the plant's own ZOH step: its error
  // stays 0 and Ph_est does not move.
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 1.0);
  auto est = make_human_estimator(fast_observer(), setup_for(kPaper, K, v2(1, 0)));
  feed(*est, d);
  const HumanEstimate& e = est->estimate();
  expect_law(e, K);
  // L_h = B' Ph (R_h = I) with Ph symmetric.
  EXPECT_LT((kPaper.B.transpose() * e.Ph - e.K_h).norm(), 1e-9);
  EXPECT_EQ(e.Ph(0, 1), e.Ph(1, 0));
}

TEST(Estimator, ObserverSetPointLawIsExactWhereverTheErrorIsCentred) {
  // setpoint_law: the law -K z + c is absolute; z_ref only centres the error. Started at the
  // true law, the estimate stays exact while the centre jumps around (the intercept is
  // re-based at each move), and the set-point is the true one (not counted twice).
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 1.0);
  EstimatorSetup setup = setup_for(kPaper, K, v2(1, 0));
  setup.setpoint_law = true;
  auto est = make_human_estimator(fast_observer(), setup);
  for (size_t i = 0; i < d.z.size(); ++i) {
    const Vec centre = v2(i < 1000 ? 1.0 : (i < 2000 ? 0.3 : -2.0), 0);
    est->add(i * 1e-3, d.z[i], d.uh[i], d.ur[i], centre);
    if (i == 0 || i == 1500) {
      EXPECT_NEAR(est->estimate().s_h(0), 1.0, 1e-9) << i;
    }
  }
  expect_law(est->estimate(), K);
}

TEST(Estimator, ObserverConvergesToTheTrueGainUnderExcitation) {
  // Li et al.'s tracking setting: e = z - z_ref(t), the human's law -L e, a moving reference.
  const Mat L = row2(40, 12), Lr = row2(30, 10);
  EstimatorSpec spec;
  spec.kind = EstimatorKind::observer;
  spec.update = ObserverUpdate::gradient;  // Li's
  spec.gamma = 2e5;
  auto est = make_human_estimator(spec, setup_for(kPaper, row2(5, 1), v2(0, 0)));
  Vec z = Vec::Zero(2);
  const double w = 2 * M_PI * 0.5;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 1e-3;
    const Vec r = v2(0.2 * std::sin(w * t), 0.2 * w * std::cos(w * t));
    const Vec uh = -L * (z - r), ur = -Lr * (z - r);
    est->add(t, z, uh, ur, r);
    z = kPaper.step(z, uh + ur);
  }
  const HumanEstimate& e = est->estimate();
  EXPECT_LT((e.K_h - L).norm() / L.norm(), 0.01) << e.K_h;
  EXPECT_TRUE(e.identifiable);
}

TEST(Estimator, LeastSquaresObserverEqualsBatchLeastSquaresOnTheTrueEffort) {
  // update: least_squares never sees u_h: it takes the effort error from the observer's
  // one-step prediction error. On the exact ZOH plant that is the true effort, so without
  // forgetting (and without jump detection) its [L_h; c] is the ridge least-squares solution on
  // the measured efforts of all samples but the last (whose successor state is not seen yet).
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 2.0, 0.5);
  EstimatorSpec spec;
  spec.kind = EstimatorKind::observer;
  spec.update = ObserverUpdate::least_squares;
  spec.forgetting = 1.0;
  spec.jump_threshold = 0;
  spec.initial_covariance = 1e2;
  const Mat K0 = row2(10, 1);
  const Vec s0 = v2(0.5, 0);
  auto est = make_human_estimator(spec, setup_for(kPaper, K0, s0));
  // u_h passed as 0: the update does not read it.
  for (size_t i = 0; i < d.z.size(); ++i) est->add(i * 1e-3, d.z[i], Vec::Zero(1), d.ur[i]);
  d.z.pop_back();
  d.uh.pop_back();
  d.ur.pop_back();
  Mat theta0(3, 1);
  theta0 << K0.transpose(), K0 * s0;
  const Mat ls = batch_ls(d, 1.0, spec.initial_covariance, theta0);
  const HumanEstimate& e = est->estimate();
  Mat theta(3, 1);
  theta << e.K_h.transpose(), e.c;
  EXPECT_LT((theta - ls).norm() / ls.norm(), 1e-8) << theta.transpose() << " / " << ls.transpose();
  EXPECT_LT((e.K_h - K).norm() / K.norm(), 0.01);  // and near the truth despite the noise
  // L_h = R_h^-1 B' Ph for the reported Ph (R_h = I).
  EXPECT_LT((kPaper.B.transpose() * e.Ph - e.K_h).norm(), 1e-9 * e.K_h.norm());
}

TEST(Estimator, LeastSquaresObserverFollowsAMindChangeAtRest) {
  // The set-point law centred at the believed set-point (as the robot's policy runs it): the
  // target moves from 1 to 0.3 at 3 s; the intercept-jump detection lets c follow, L_h keeps
  // the true gain.
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  Samples a = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3000, 0.0);
  EstimatorSpec spec;
  spec.kind = EstimatorKind::observer;
  spec.update = ObserverUpdate::least_squares;
  EstimatorSetup setup = setup_for(kPaper, row2(10, 1), v2(0.5, 0));
  setup.setpoint_law = true;
  auto est = make_human_estimator(spec, setup);
  Vec centre = v2(0.5, 0);
  for (size_t i = 0; i < a.z.size(); ++i) {
    est->add(i * 1e-3, a.z[i], a.uh[i], a.ur[i], centre);
    if (i % 10 == 9) centre = est->estimate().s_h;
  }
  EXPECT_NEAR(est->estimate().s_h(0), 1.0, 1e-5);
  Vec z = kPaper.step(a.z.back(), a.uh.back() + a.ur.back());
  for (int k = 0; k < 2000; ++k) {
    const Vec uh = -K * (z - v2(0.3, 0)), ur = -Kr * (z - v2(0.5, 0));
    est->add(3 + k * 1e-3, z, uh, ur, centre);
    if (k % 10 == 9) centre = est->estimate().s_h;
    z = kPaper.step(z, uh + ur);
  }
  EXPECT_NEAR(est->estimate().s_h(0), 0.3, 1e-5);
  EXPECT_LT((est->estimate().K_h - K).norm() / K.norm(), 1e-5);
  EXPECT_GE(est->estimate().jumps, 1);
}

TEST(Estimator, NormalisedGradientIsTheGradientOverOnePlusTheErrorSquared) {
  // One step from a wrong prior: the normalised step is the plain one over 1 + |e|^2.
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 3, 1.0);
  EstimatorSpec spec;
  spec.kind = EstimatorKind::observer;
  spec.gamma = 1e4;
  spec.update = ObserverUpdate::gradient;
  auto plain = make_human_estimator(spec, setup_for(kPaper, row2(10, 1), v2(0, 0)));
  spec.update = ObserverUpdate::normalised_gradient;
  auto norm = make_human_estimator(spec, setup_for(kPaper, row2(10, 1), v2(0, 0)));
  const Vec zr = v2(-2, 0);  // e = z - zr: |e| about 2
  for (int i = 0; i < 2; ++i) {
    plain->add(i * 1e-3, d.z[i], d.uh[i], d.ur[i], zr);
    norm->add(i * 1e-3, d.z[i], d.uh[i], d.ur[i], zr);
  }
  // The first sample has no observer error (it starts on z); the second moves Ph.
  const double w = 1 + (d.z[1] - zr).squaredNorm();
  const Mat dP = plain->estimate().K_h - row2(10, 1), dN = norm->estimate().K_h - row2(10, 1);
  ASSERT_GT(dP.norm(), 0);
  EXPECT_LT((dN - dP / w).norm(), 1e-10 * dP.norm());
}

TEST(Estimator, ForceTargetIsTheIntegratedForce) {
  const Mat K = row2(40, 12), Kr = row2(30, 10);
  const Samples d = run(kPaper, K, v2(1, 0), Kr, v2(0.5, 0), 1000, 0.0);
  EstimatorSpec spec;
  spec.kind = EstimatorKind::force;
  spec.force_gain = 0.002;
  auto est = make_human_estimator(spec, setup_for(kPaper, row2(10, 1), v2(0.5, 0)));
  double integral = 0;
  for (size_t i = 0; i < d.z.size(); ++i) {
    est->add(i * 1e-3, d.z[i], d.uh[i], d.ur[i]);
    integral += 1e-3 * d.uh[i](0);
  }
  EXPECT_NEAR(est->estimate().s_h(0), 0.5 + 0.002 * integral, 1e-12);
  EXPECT_EQ(est->estimate().K_h, row2(10, 1));
}

TEST(Estimator, ImpliedHumanCostIsLiWorkedExample) {
  // math.md "Round 2 references": m = 6, damping 0.2, R = 1, Q_h = diag(100, 0): the Nash
  // gains are L_r = L_h = [5.7735, 4.7394]. The human's P is its best response to L_r, and
  // the cost implied by it is Q_h again (the Riccati identity).
  const Loop li(6, 0.2, 0, 0.001);
  const Mat Lr = row2(10 / std::sqrt(3.0), 4.7394);
  const Mat Qh = v2(100, 0).asDiagonal();
  const CareResult c = solve_care(li.A - li.B * Lr, li.B, Qh, Mat::Identity(1, 1));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR(c.K(0, 0), 5.7735, 1e-3);
  EXPECT_NEAR(c.K(0, 1), 4.7394, 2e-3);
  const Mat Q = implied_human_cost(li.A, li.B, c.P, Lr, Mat::Identity(1, 1));
  EXPECT_LT((Q - Qh).norm(), 1e-8) << Q;
}

TEST(Estimator, BadSpecsAreRefused) {
  EstimatorSpec spec;
  spec.forgetting = 1.5;
  EXPECT_THROW(make_human_estimator(spec, setup_for(kPaper, row2(1, 1), v2(0, 0))),
               std::invalid_argument);
  EXPECT_THROW(make_human_estimator({}, setup_for(kPaper, Mat::Ones(2, 2), v2(0, 0))),
               std::invalid_argument);
}

}  // namespace
}  // namespace phrisim
