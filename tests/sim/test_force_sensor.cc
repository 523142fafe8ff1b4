// ForceSensor against closed forms: the filter's step response and its output variance under
// white noise, the deadband's zero zone and shift, the bias, the noise's statistics, and the
// noise drawn from the portable Gaussian (the same readings for a seed on every platform).
#include "sim/force_sensor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/gaussian.h"
#include "support/vec.h"

namespace phrisim {
namespace {

// SensorSpec{noise_std, bias, filter_tau, deadband, seed} (seed 2 unless given) builds the
// specs below; its fields are in that order.
using support::vec;

TEST(ForceSensor, AnIdealSensorReadsTheTruth) {
  ForceSensor s(SensorSpec{}, 3, 0.001);
  const Vec f = vec({1.5, -2e-9, 300});
  EXPECT_EQ(s.read(f), f);
  EXPECT_EQ(s.filter_gain(), 1.0);
}

TEST(ForceSensor, BiasIsAdded) {
  ForceSensor s(SensorSpec{0, 1.5, 0, 0}, 2, 0.001);
  EXPECT_EQ(s.read(vec({10, -4})), vec({11.5, -2.5}));
  EXPECT_EQ(s.read(vec({0, 0})), vec({1.5, 1.5}));
}

TEST(ForceSensor, DeadbandZeroesInsideAndShiftsOutside) {
  ForceSensor s(SensorSpec{0, 0, 0, 0.5}, 1, 0.001);
  for (double f : {0.0, 0.2, -0.49, 0.5, -0.5}) EXPECT_EQ(s.read(vec({f}))(0), 0.0) << f;
  EXPECT_DOUBLE_EQ(s.read(vec({2.0}))(0), 1.5);
  EXPECT_DOUBLE_EQ(s.read(vec({-3.25}))(0), -2.75);
  // Continuous at the edge.
  EXPECT_NEAR(s.read(vec({0.5 + 1e-9}))(0), 0.0, 2e-9);
  // The bias comes before the deadband: -1.8 + 1.5 lies inside it.
  ForceSensor b(SensorSpec{0, 1.5, 0, 0.5}, 1, 0.001);
  EXPECT_EQ(b.read(vec({-1.8}))(0), 0.0);
  EXPECT_DOUBLE_EQ(b.read(vec({10}))(0), 11.0);
}

TEST(ForceSensor, FilterStepResponseIsTheFirstOrderClosedForm) {
  // A step of height F from rest: y_k = F (1 - exp(-k dt / tau)) at the sample times.
  const double dt = 0.001, tau = 0.02, F = 4.0;
  ForceSensor s(SensorSpec{0, 0, tau, 0}, 2, dt);
  EXPECT_NEAR(s.filter_gain(), 1 - std::exp(-dt / tau), 1e-16);
  for (int k = 1; k <= 200; ++k) {
    const Vec& y = s.read(vec({F, -F}));
    const double want = F * (1 - std::exp(-k * dt / tau));
    EXPECT_NEAR(y(0), want, 1e-12) << k;
    EXPECT_NEAR(y(1), -want, 1e-12) << k;
  }
  // One time constant reaches 1 - 1/e of the step.
  ForceSensor t(SensorSpec{0, 0, tau, 0}, 1, dt);
  for (int k = 0; k < 20; ++k) t.read(vec({1}));
  EXPECT_NEAR(t.reading()(0), 1 - std::exp(-1.0), 1e-12);
}

TEST(ForceSensor, NoiseHasTheGivenMeanAndStandardDeviationPerComponent) {
  const double sd = 0.5;
  const int N = 200000;
  ForceSensor s(SensorSpec{sd, 0, 0, 0, 7}, 2, 0.001);
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, cross = 0;
  for (int k = 0; k < N; ++k) {
    const Vec& y = s.read(vec({3, -1}));
    const double e0 = y(0) - 3, e1 = y(1) + 1;
    sum[0] += e0;
    sum[1] += e1;
    sum2[0] += e0 * e0;
    sum2[1] += e1 * e1;
    cross += e0 * e1;
  }
  for (int i = 0; i < 2; ++i) {
    // Mean within 5 standard errors; the variance's standard error is sd^2 sqrt(2 / N).
    EXPECT_NEAR(sum[i] / N, 0.0, 5 * sd / std::sqrt(N)) << i;
    EXPECT_NEAR(sum2[i] / N, sd * sd, 5 * sd * sd * std::sqrt(2.0 / N)) << i;
  }
  EXPECT_NEAR(cross / N, 0.0, 5 * sd * sd / std::sqrt(N));  // the components are independent
}

TEST(ForceSensor, FilteredNoiseHasTheFirstOrderVariance) {
  // y_k = (1 - g) y_{k-1} + g w_k with white w of variance s^2: var y = g s^2 / (2 - g).
  const double sd = 1.0, dt = 0.001, tau = 0.005;
  ForceSensor s(SensorSpec{sd, 0, tau, 0, 11}, 1, dt);
  const double g = s.filter_gain();
  for (int k = 0; k < 1000; ++k) s.read(vec({0}));  // past the start transient
  const int N = 400000;
  double sum2 = 0;
  for (int k = 0; k < N; ++k) sum2 += std::pow(s.read(vec({0}))(0), 2);
  const double want = g * sd * sd / (2 - g);
  // Samples are correlated over ~1/g steps: a 3% band is some 6 standard errors wide.
  EXPECT_NEAR(sum2 / N, want, 0.03 * want);
  EXPECT_LT(want, 0.15 * sd * sd);  // the filter does reduce the noise
}

TEST(ForceSensor, NoiseIsThePortableGaussianScaledInComponentOrder) {
  // The draws are Gaussian(seed)'s, one per component and reading: a seed gives the same
  // readings wherever the standard library's normal_distribution would differ.
  const double sd = 0.3;
  ForceSensor s(SensorSpec{sd, 0, 0, 0, 42}, 3, 0.001);
  Gaussian g(42);
  for (int k = 0; k < 50; ++k) {
    const Vec& y = s.read(Vec::Zero(3));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(y(i), sd * g()) << k << " " << i;
  }
  ForceSensor a(SensorSpec{sd, 0, 0, 0, 5}, 1, 0.001), b(SensorSpec{sd, 0, 0, 0, 5}, 1, 0.001),
      c(SensorSpec{sd, 0, 0, 0, 6}, 1, 0.001);
  const double ya = a.read(vec({0}))(0);
  EXPECT_EQ(ya, b.read(vec({0}))(0));
  EXPECT_NE(ya, c.read(vec({0}))(0));
}

TEST(ForceSensor, BadSettingsAreInputErrorsNamingTheKey) {
  auto message = [](const SensorSpec& s) {
    try {
      ForceSensor f(s, 1, 0.001);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(SensorSpec{-1, 0, 0, 0}).find("sim.sensor.noise_std"), std::string::npos);
  EXPECT_NE(message(SensorSpec{NAN, 0, 0, 0}).find("sim.sensor.noise_std"), std::string::npos);
  EXPECT_NE(message(SensorSpec{0, INFINITY, 0, 0}).find("sim.sensor.bias"), std::string::npos);
  EXPECT_NE(message(SensorSpec{0, 0, -0.1, 0}).find("sim.sensor.filter_tau"), std::string::npos);
  EXPECT_NE(message(SensorSpec{0, 0, 0, -2}).find("sim.sensor.deadband"), std::string::npos);
  ForceSensor s(SensorSpec{}, 2, 0.001);
  EXPECT_THROW(s.read(Vec::Zero(3)), RunError);
}

}  // namespace
}  // namespace phrisim
