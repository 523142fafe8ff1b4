"""phrisim.run / run_all / gains / ioc against the CLI's own files (parsed here, bit for bit)."""
import concurrent.futures
import json

import numpy as np
import pytest

import phrisim
from conftest import bits, cli, read_csv_bits, read_summary, scenario_path

# (scenario, --set overrides): closed form, stepped (noise, delay, lag, output_dt), role
# arbitration (alpha, active), a ref_h schedule (refh_*), NCGT, the UR5 (engine extras).
CASES = [
    ("paper/sim1.yaml", ["sweep={}", "controller.alpha=0.7"]),
    ("paper/base.yaml", ["human.noise.std=0.5", "controller.type=ncgt"]),
    ("paper/base.yaml", ["sim.output_dt=0.01", "human.delay=0.05", "human.lag=0.02",
                         "human.noise={std: 0.3, kind: ou, tau: 0.05, seed: 7}"]),
    ("beyond/mind_change_arbitrated.yaml", []),
    ("beyond/handover_schedule.yaml", ["sweep={}", "controller.type=switching"]),
    ("ur5/experiment.yaml", ["sweep={}", "sim.duration=0.5", "metrics.windows=[0.25, 0.5]",
                             "controller.type=lqr"]),
    ("ur5/six_dof.yaml", ["sweep={}", "sim.duration=0.2", "metrics.windows=[0.2]"]),
]


@pytest.mark.parametrize("scenario,sets", CASES, ids=[f"{c[0]}{c[1]}" for c in CASES])
def test_run_equals_the_cli_files_bit_for_bit(cli_run, scenario, sets):
    header, csv_bits, summary = cli_run(scenario_path(scenario), sets)
    r = phrisim.run(phrisim.load(scenario_path(scenario), set=sets))
    assert r.ok and r.status == "ok"
    assert list(r.trajectory) == header
    for name in header:
        a = r.trajectory[name]
        assert a.dtype == np.float64 and a.flags.c_contiguous
        assert np.array_equal(bits(a), csv_bits[name]), name
    assert r.summary == summary


def test_set_as_a_dict_means_the_same_overrides():
    path = scenario_path("paper/base.yaml")
    a = phrisim.load(path, set={"controller.alpha": 0.7, "human.noise": {"std": 0.25},
                                "task.ref_h": np.array([0.8, 0.0]), "controller.type": "lqr"})
    b = phrisim.load(path, set=["controller.alpha=0.7", "human.noise={std: 0.25}",
                                "task.ref_h=[0.8, 0.0]", "controller.type=lqr"])
    assert a.resolved_yaml == b.resolved_yaml
    assert "alpha: 0.7" in a.resolved_yaml


def test_stepped_run_of_an_ideal_human_is_the_step_loop(cli_run):
    # The closed form and the step loop are different computations of the same LTI loop: the
    # stepped run must say so and agree with the exact one to the discretisation's order.
    sc = phrisim.load(scenario_path("paper/base.yaml"))
    exact, stepped = phrisim.run(sc), phrisim.run(sc, stepped=True)
    assert exact.summary["solution"] == "closed_form" and stepped.summary["solution"] == "stepped"
    assert np.max(np.abs(exact.trajectory["x_1"] - stepped.trajectory["x_1"])) < 1e-2


def test_fig4_sweep_with_two_workers_equals_the_cli(tmp_path):
    path = scenario_path("paper/fig4.yaml")
    cli("run", path, "-o", str(tmp_path))
    sc = phrisim.load(path)
    results = phrisim.run_all(sc, jobs=2)
    assert [r.folder for r in results] == sc.folders and len(results) == 57
    for r in results:
        header, csv_bits = read_csv_bits(tmp_path / r.folder / "trajectory.csv")
        assert all(np.array_equal(bits(r.trajectory[h]), csv_bits[h]) for h in header), r.folder
        assert r.summary == read_summary(tmp_path / r.folder / "summary.json")
    assert results[0].point == {"controller.alpha": "0.05", "controller.type": "cgt"}


def test_threads_running_run_in_parallel_give_identical_results():
    path = scenario_path("paper/base.yaml")
    scs = [phrisim.load(path, set={"human.noise.std": 0.2, "human.noise.seed": s,
                                   "controller.type": t, "sim.duration": 3, "metrics.windows": [3]})
           for s in (1, 2) for t in ("cgt", "lqr", "ncgt")]
    serial = [phrisim.run(sc) for sc in scs]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(phrisim.run, scs * 2))
    for i, r in enumerate(parallel):
        s = serial[i % len(scs)]
        assert r.summary == s.summary
        for name, a in s.trajectory.items():
            assert np.array_equal(bits(r.trajectory[name]), bits(a)), name


def test_gains_is_the_gains_json_object():
    for scenario, sets in [("paper/base.yaml", ["controller.type=ncgt"]), ("paper/sim1.yaml", [])]:
        args = ["gains", scenario_path(scenario), "--json"]
        for s in sets:
            args += ["--set", s]
        expected = json.loads(cli(*args).stdout)
        assert phrisim.gains(phrisim.load(scenario_path(scenario), set=sets)) == expected


def test_ioc_fits_what_the_cli_fits(tmp_path):
    sc_path = scenario_path("paper/base.yaml")
    cli("run", sc_path, "-o", str(tmp_path), "--set", "human.noise.std=0.5",
        "--set", "controller.type=ncgt")
    data = tmp_path / "trajectory.csv"
    fit_file = tmp_path / "ncgt.yaml"  # `phrisim ioc` takes no --set: the game in a file
    fit_file.write_text(phrisim.load(sc_path, set={"controller.type": "ncgt"}).resolved_yaml)
    fit = phrisim.ioc(data, phrisim.load(fit_file))
    assert fit["yaml"] == cli("ioc", str(data), "--scenario", str(fit_file)).stdout
    assert fit["game"] == "ncgt" and fit["gain"].shape == (1, 2)
    # The human's true weights (base.yaml: Qhh = diag(1, 1e-4), Rh = 5e-4) come back.
    assert abs(fit["Rh"][0, 0] - 5e-4) / 5e-4 < 0.05


def test_a_failed_run_raises_run_error_with_the_result():
    sc = phrisim.loads("name: unstable\nweights: {Rr: 1e-9}\nhuman: {noise: {std: 0.1}}\n"
                       "sim: {engine: linear, duration: 50, dt: 0.05}\nmetrics: {windows: [50]}\n")
    with pytest.raises(phrisim.RunError, match="diverged") as e:
        phrisim.run(sc)
    (r,) = e.value.results
    assert not r.ok and r.summary["status"] == "diverged" and r.status == "diverged"
    assert len(r.trajectory["t"]) > 1 and "t_diverged" in r.summary
    assert not phrisim.run(sc, check=False).ok


def test_run_refuses_a_sweep_and_points_can_be_picked():
    sc = phrisim.load(scenario_path("paper/sim1.yaml"))
    with pytest.raises(ValueError, match="run_all"):
        phrisim.run(sc)
    one = sc[4]
    assert len(one) == 1 and sc.folders[4] == phrisim.run(one).folder
