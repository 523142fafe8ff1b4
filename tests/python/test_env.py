"""phrisim.Env: stepping with the controller's own effort reproduces run(); the reward is
eq. 6's J_r over each step; seeding; Gymnasium's API."""
import numpy as np
import pytest

import phrisim
from conftest import bits, scenario_path


def episode(env, seed=None, policy=None):
    """(observations, infos, rewards, terminated, truncated) of one whole episode."""
    obs, info = env.reset(seed=seed)
    observations, infos, rewards = [obs], [info], []
    while True:
        u = info["u_r_controller"] if policy is None else policy(obs, info)
        obs, reward, terminated, truncated, info = env.step(u)
        observations.append(obs)
        infos.append(info)
        rewards.append(reward)
        if terminated or truncated:
            return np.array(observations), infos, rewards, terminated, truncated


def assert_reproduces(sc, r, observations, infos, stride=1):
    n = sc.dof
    tr = r.trajectory
    rows = len(tr["t"])
    assert len(observations) == (rows - 1) * stride + 1
    obs = observations[::stride]
    info = infos[::stride]
    for i in range(n):
        assert np.array_equal(bits(obs[:, i]), bits(tr[f"x_{i + 1}"]))
        assert np.array_equal(bits(obs[:, n + i]), bits(tr[f"v_{i + 1}"]))
        assert np.array_equal(bits(obs[:, 2 * n + i]), bits(tr[f"f_meas_{i + 1}"]))
        for key, col in [("u_h", "uh_"), ("u_r_controller", "ur_")]:
            got = np.array([d[key][i] for d in info])
            assert np.array_equal(bits(got), bits(tr[f"{col}{i + 1}"])), key
    assert np.array_equal(bits([d["t"] for d in info]), bits(tr["t"]))


LINEAR = [
    ("paper/base.yaml", {}),  # ideal human: run() is the closed form, Env steps
    ("paper/base.yaml", {"human.noise.std": 0.5, "controller.type": "ncgt"}),
    ("paper/base.yaml", {"human.delay": 0.03, "human.lag": 0.02, "human.saturation": 20,
                         "human.noise": {"std": 0.3, "kind": "ou", "tau": 0.05},
                         "sim.output_dt": 0.01}),
    ("beyond/mind_change_arbitrated.yaml", {}),
    ("beyond/handover_schedule.yaml", {"sweep": {}, "controller.type": "switching"}),
]


@pytest.mark.parametrize("scenario,sets", LINEAR, ids=[f"{c[0]}{c[1]}" for c in LINEAR])
def test_controller_effort_reproduces_the_stepped_run_on_the_linear_engine(scenario, sets):
    sc = phrisim.load(scenario_path(scenario), set=sets)
    r = phrisim.run(sc, stepped=True)
    observations, infos, rewards, terminated, truncated = episode(phrisim.Env(sc))
    assert truncated and not terminated
    stride = round(sets.get("sim.output_dt", 0.001) / 0.001)
    assert_reproduces(sc, r, observations, infos, stride)
    if sets:  # a run that steps anyway: run() itself is reproduced
        assert r.summary == phrisim.run(sc).summary


UR5 = [
    ("ur5/experiment.yaml", {"sweep": {}, "sim.duration": 0.4, "metrics.windows": [0.4]}),
    ("ur5/experiment.yaml", {"sweep": {}, "sim.duration": 0.3, "metrics.windows": [0.3], "controller.type": "ncgt",
                             "human.noise.std": 1.0, "sim.sensor.noise_std": 0.5}),
    ("ur5/six_dof.yaml", {"sweep": {}, "sim.duration": 0.2, "metrics.windows": [0.2]}),
]


@pytest.mark.parametrize("scenario,sets", UR5, ids=[f"{c[0]}{c[1]}" for c in UR5])
def test_controller_effort_reproduces_run_on_the_ur5(scenario, sets):
    sc = phrisim.load(scenario_path(scenario), set=sets)
    r = phrisim.run(sc)
    assert r.summary["solution"] == "stepped"
    observations, infos, rewards, terminated, truncated = episode(phrisim.Env(sc))
    assert truncated and not terminated
    assert_reproduces(sc, r, observations, infos)


def test_rewards_sum_to_minus_j_r_and_follow_eq_6():
    sets = {"human.noise.std": 0.5, "weights.Qrh": [0.3, 0], "metrics.windows": [10]}
    sc = phrisim.load(scenario_path("paper/base.yaml"), set=sets)
    observations, infos, rewards, _, _ = episode(phrisim.Env(sc))
    total = 0.0
    for reward in rewards:  # in step order, as the summary's integral adds them
        total += reward
    assert total == -phrisim.run(sc).summary["costs"]["10"]["J_r"]
    # Independently: eq. 6's integrand (z-r_h)'Qrh(z-r_h) + (z-r_r)'Qrr(z-r_r) + u_r'Rr u_r
    # by the trapezoid rule over each step (u_r held), from the observations alone.
    z = observations[:, :2]
    u_r = np.array([d["u_r_controller"][0] for d in infos])
    r_h, r_r = np.array([1.0, 0.0]), np.array([0.5, 0.0])
    Qrh, Qrr, Rr = np.diag([0.3, 0.0]), np.diag([1.0, 1e-4]), 5e-4

    def integrand(z, u):
        dh, dr = z - r_h, z - r_r
        return (np.einsum("ki,ij,kj->k", dh, Qrh, dh) + np.einsum("ki,ij,kj->k", dr, Qrr, dr)
                + Rr * u ** 2)

    trapezoid = 0.0005 * (integrand(z[:-1], u_r[:-1]) + integrand(z[1:], u_r[:-1]))
    assert np.allclose(-np.array(rewards), trapezoid, rtol=1e-3, atol=1e-12)


def test_seeds_pick_the_human_noise_and_the_sensor_seed():
    path = scenario_path("ur5/experiment.yaml")
    base = {"sweep": {}, "sim.duration": 0.2, "metrics.windows": [0.2], "human.noise.std": 1.0,
            "sim.sensor.noise_std": 0.5}
    env = phrisim.Env(phrisim.load(path, set=base))

    def run_with(noise_seed, sensor_seed):
        sc = phrisim.load(path, set={**base, "human.noise.seed": noise_seed,
                                     "sim.sensor.seed": sensor_seed})
        return sc, phrisim.run(sc)

    for seed, expected in [(None, (1, 2)), (None, (2, 3)), (5, (5, 6)), (None, (6, 7))]:
        observations, infos, _, _, _ = episode(env, seed=seed)
        sc, r = run_with(*expected)
        assert_reproduces(sc, r, observations, infos)


def test_a_hand_written_policy_drives_the_plant():
    sc = phrisim.load(scenario_path("paper/base.yaml"))
    env = phrisim.Env(sc)
    # A PD law to 0.2 m against the ideal human of the CGT game, u_h = -K_h (z - z_ref): with
    # no spring (K = 0) the plant comes to rest where the two forces cancel,
    # K_h[0] (z_ref[0] - x) = 200 (x - 0.2).
    observations, _, _, terminated, truncated = episode(
        env, policy=lambda obs, info: [-200.0 * (obs[0] - 0.2) - 50.0 * obs[1]])
    assert truncated and not terminated
    g = phrisim.gains(sc)
    k_h, z_ref = g["K_h"][0][0], g["z_ref"][0]
    x_rest = (k_h * z_ref + 200 * 0.2) / (k_h + 200)
    assert abs(observations[-1, 0] - x_rest) < 1e-6
    assert abs(observations[-1, 0] - phrisim.run(sc).trajectory["x_1"][-1]) > 0.05


def test_a_diverging_action_terminates_with_the_reason():
    env = phrisim.Env(phrisim.load(scenario_path("paper/base.yaml")))
    env.reset()
    obs, reward, terminated, truncated, info = env.step([1e13])
    for _ in range(10):
        if terminated:
            break
        obs, reward, terminated, truncated, info = env.step([1e13])
    assert terminated and not truncated and "diverged" in info["reason"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0])


def test_gymnasium_api():
    sc = phrisim.load(scenario_path("ur5/six_dof.yaml"), set={"sweep": {}, "sim.duration": 0.01, "metrics.windows": [0.01]})
    env = phrisim.Env(sc)
    n = sc.dof
    assert n == 6
    assert env.observation_space.shape == (18,) and env.action_space.shape == (6,)
    assert env.action_space.dtype == np.float64 and np.all(np.isinf(env.action_space.low))
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(n))
    obs, info = env.reset(seed=3)
    assert obs.shape == (18,) and obs.dtype == np.float64 and obs in env.observation_space
    with pytest.raises(ValueError, match="6"):
        env.step(np.zeros(5))
    steps, done = 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample() * 0.0)
        steps += 1
        done = terminated or truncated
    assert steps == 10 and truncated and isinstance(reward, float)
    with pytest.raises(ValueError, match="one point"):
        phrisim.Env(phrisim.load(scenario_path("paper/sim1.yaml")))
