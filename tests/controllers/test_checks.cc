// The controllers room's check() of its specs: each constraint flags a spec that breaks it (at
// the key it names, relative to the spec's block), the defaults pass, and no message names a
// YAML path (the loader adds "controller...." when it reports them).
#include <gtest/gtest.h>

#include <string>

#include "controllers/arbitration.h"
#include "controllers/controller_spec.h"
#include "support/problems.h"
#include "test_util.h"

namespace phrisim {
namespace {

// The key of the one problem `p` holds, and that its message names no YAML path.
std::string key_of(const Problems& p) { return support::only_key_of(p, {"controller.", "sim."}); }

TEST(ControllerChecks, DefaultsPass) {
  EXPECT_TRUE(check(SwitchingSpec{}).empty());
  EXPECT_TRUE(check(ArbitrationSpec{}).empty());
  EXPECT_TRUE(check(EnergyTankSpec{}).empty());
  EXPECT_TRUE(check(ControllerSpec{}, 0.001).empty());
}

TEST(ControllerChecks, SwitchingRule) {
  SwitchingSpec s;
  s.threshold = 0.97;  // + hysteresis 0.05 leaves (0, 1)
  EXPECT_EQ(key_of(check(s)), "hysteresis");
  EXPECT_EQ(check(s)[0].or_keys, std::vector<std::string>{"threshold"});
  s = SwitchingSpec{};
  s.hysteresis = -0.01;
  EXPECT_EQ(key_of(check(s)), "hysteresis");
  s = SwitchingSpec{};
  s.blend = -1;
  EXPECT_EQ(key_of(check(s)), "blend");
  s = SwitchingSpec{};
  s.robot_leads = s.human_leads;
  EXPECT_EQ(key_of(check(s)), "robot_leads");
  // A block that is read but not used may name one controller twice.
  EXPECT_TRUE(check(s, false).empty());
}

TEST(ControllerChecks, ArbitrationLaw) {
  ArbitrationSpec a;
  a.law = "voice";
  EXPECT_EQ(key_of(check(a)), "law");
  a = ArbitrationSpec{};
  a.alpha_min = 0.6;
  a.alpha_max = 0.4;
  EXPECT_EQ(key_of(check(a)), "alpha_max");
  a = ArbitrationSpec{};
  a.alpha_max = 1.0;
  EXPECT_EQ(key_of(check(a)), "alpha_max");
  a = ArbitrationSpec{};
  a.gain = kInf;
  EXPECT_EQ(key_of(check(a)), "gain");
  a = ArbitrationSpec{};
  a.rate_limit = -1;
  EXPECT_EQ(key_of(check(a)), "rate_limit");
}

TEST(ControllerChecks, EnergyTank) {
  EnergyTankSpec t;
  t.min = 3;  // above max = 2
  EXPECT_EQ(key_of(check(t)), "min");
  t = EnergyTankSpec{};
  t.initial = 5;
  EXPECT_EQ(key_of(check(t)), "initial");
}

TEST(ControllerChecks, Combinations) {
  ControllerSpec c;
  c.arbitration.enabled = true;
  c.alpha_schedule = {{0, 0.2}};
  EXPECT_EQ(key_of(check(c, 0.001)), "arbitration");
  c = ControllerSpec{};
  c.sharing.enabled = true;  // type cgt
  EXPECT_EQ(key_of(check(c, 0.001)), "sharing");
  c.type = ControllerType::ncgt;
  EXPECT_TRUE(check(c, 0.001).empty());
  c.sharing.update_period = 0.0015;  // 1.5 steps
  EXPECT_EQ(key_of(check(c, 0.001)), "sharing.update_period");
  c = ControllerSpec{};
  c.human_model.enabled = c.human_model.estimated = true;
  EXPECT_TRUE(check(c, 0.001).empty());
  c.human_model.update_period = 0.0105;
  EXPECT_EQ(key_of(check(c, 0.001)), "human_model.update_period");
  c.human_model.update_period = 0.01;
  c.switching = true;
  EXPECT_EQ(key_of(check(c, 0.001)), "human_model.source");
}

TEST(ControllerChecks, AlphaScheduleShape) {
  ControllerSpec c;
  c.alpha_schedule = {{0, 0.2}, {5, 0.8}};
  EXPECT_TRUE(check(c, 0.001).empty());
  c.alpha_schedule = {{0, 0.2}, {5, 1.5}};
  EXPECT_EQ(key_of(check(c, 0.001)), "alpha[1][1]");
  c.alpha_schedule = {{0, 0.2}, {5, 0.5}, {5, 0.8}};
  EXPECT_EQ(key_of(check(c, 0.001)), "alpha[2][0]");
  c.alpha_schedule = {{kInf, 0.2}};
  EXPECT_EQ(key_of(check(c, 0.001)), "alpha[0][0]");
}

TEST(ControllerChecks, HumanModelAndEstimator) {
  EXPECT_TRUE(check(EstimatorSpec{}).empty());
  EstimatorSpec e;
  e.forgetting = 1.0;  // plain RLS: the bound is closed
  EXPECT_TRUE(check(e).empty());
  for (double bad : {1.5, 0.0, -0.5, kInf}) {
    e.forgetting = bad;
    EXPECT_EQ(key_of(check(e)), "forgetting") << bad;
  }
  HumanModelSpec h;
  EXPECT_TRUE(check(h, 1).empty());  // not written: the policy computes it
  h.prior_gain = {30, 4.5};
  EXPECT_TRUE(check(h, 1).empty());
  EXPECT_EQ(key_of(check(h, 2)), "prior.gain");  // 2 DOF: 8 numbers
  h.prior_gain = {1, 2, 3};
  EXPECT_EQ(key_of(check(h, 1)), "prior.gain");
}

// The rule at t = 0, in one place: the human leads iff alpha >= threshold, with alpha clamped
// to the law's bounds first.
TEST(ControllerChecks, TypeAtStartIsTheSwitchingRule) {
  ControllerSpec c;
  c.type = ControllerType::lqr;
  EXPECT_EQ(type_at_start(c), ControllerType::lqr);
  c.switching = true;
  c.switch_spec.threshold = 0.5;
  c.alpha = 0.5;
  EXPECT_EQ(type_at_start(c), c.switch_spec.human_leads);
  c.alpha = 0.4999;
  EXPECT_EQ(type_at_start(c), c.switch_spec.robot_leads);
  c.arbitration.enabled = true;
  c.arbitration.alpha_min = 0.6;  // clamps 0.4999 up, past the threshold
  EXPECT_EQ(type_at_start(c), c.switch_spec.human_leads);
  EXPECT_EQ(leading_type(c.switch_spec, 0.7), c.switch_spec.human_leads);
  EXPECT_EQ(leading_type(c.switch_spec, 0.3), c.switch_spec.robot_leads);
}

// A policy handed a bad spec in code throws the same check, in the room's words.
TEST(ControllerChecks, PoliciesThrowTheCheckWithoutYamlPaths) {
  const Game g = test::paper_game();
  ControllerSpec c;
  c.switching = true;
  c.alpha_schedule = {{0, 0.3}, {5, 0.8}};
  c.alpha = 0.3;
  c.switch_spec.threshold = 0.97;
  try {
    (void)make_robot_policy(c, g, 0.001, {}, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("switching rule: threshold +- hysteresis must stay in (0, 1)", 0), 0u) << m;
    EXPECT_EQ(m.find("controller."), std::string::npos) << m;
  }
  c = ControllerSpec{};
  c.arbitration.enabled = true;
  c.arbitration.alpha_min = 0.7;
  c.arbitration.alpha_max = 0.3;
  try {
    (void)make_robot_policy(c, g, 0.001, {}, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("arbitration law: alpha_max must be >= alpha_min", 0), 0u) << m;
  }
  c = ControllerSpec{};
  c.alpha_schedule = {{0, 0.2}, {5, 0.5}, {5, 0.8}};
  try {
    (void)make_robot_policy(c, g, 0.001, {}, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("controller spec: alpha[2]: schedule times must increase strictly", 0), 0u)
        << m;
  }
}

}  // namespace
}  // namespace phrisim
