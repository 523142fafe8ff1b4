"""phrisim from Python: in-process runs as numpy arrays, and a step-by-step environment.

    import phrisim
    sc = phrisim.load("scenarios/paper/base.yaml", set={"controller.alpha": 0.7})
    r = phrisim.run(sc)            # r.trajectory["x_1"] (numpy), r.summary (summary.json)
    env = phrisim.Env(sc)          # the robot's effort comes from Python
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(info["u_r_controller"])

The C++ work runs in the _phrisim extension with the GIL released. See docs/python.md.
"""

import json
import math
import re

import numpy as np

from ._phrisim import Scenario  # noqa: F401  (a loaded file; sc[i] is one sweep point)
from . import _phrisim

__all__ = ["load", "loads", "run", "run_all", "gains", "ioc", "Env", "Box", "Result",
           "Scenario", "ScenarioError", "RunError"]

_LOCATION = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<column>\d+): error: ")
_NO_LINE = re.compile(r"^(?P<file>.+?): error: ")


class ScenarioError(ValueError):
    """A bad scenario or bad usage (the CLI's exit code 2). str() is the CLI's message,
    "FILE:LINE:COL: error: WHAT (expected ...)"; .file, .line, .column locate it (None when
    the message has no such part, e.g. "--set KEY: error: ..." has only .file)."""

    def __init__(self, message):
        super().__init__(message)
        self.file = self.line = self.column = None
        m = _LOCATION.match(message) or _NO_LINE.match(message)
        if m:
            self.file = m.group("file")
            if "line" in m.groupdict():
                self.line, self.column = int(m.group("line")), int(m.group("column"))


class RunError(RuntimeError):
    """A run that failed (the CLI's exit code 1): no stabilising solution, divergence, ...
    .results holds what was computed (the failed points included, with .ok False)."""

    def __init__(self, message, results=None):
        super().__init__(message)
        self.results = results or []


class Box:
    """A box-shaped space: what Gymnasium's spaces.Box offers to wrappers (shape, low, high,
    dtype, sample, contains), without depending on Gymnasium."""

    def __init__(self, low, high, shape, dtype=np.float64):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, self.dtype), self.shape).copy()
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform where bounded, normal where unbounded (as Gymnasium's Box)."""
        low, high = self.low, self.high
        out = self._rng.standard_normal(self.shape)
        both = np.isfinite(low) & np.isfinite(high)
        out[both] = self._rng.uniform(low[both], high[both])
        lower = np.isfinite(low) & ~np.isfinite(high)
        out[lower] = low[lower] + self._rng.exponential(size=lower.sum())
        upper = ~np.isfinite(low) & np.isfinite(high)
        out[upper] = high[upper] - self._rng.exponential(size=upper.sum())
        return out.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Result:
    """One simulated point: .trajectory (numpy arrays keyed by trajectory.csv column, the very
    doubles the CLI writes), .summary (summary.json less "resources"), .ok, .status ("ok",
    "failed", "diverged"), .reason, .folder (the sweep folder, "" without a sweep) and .point
    (its sweep values as written)."""

    def __init__(self, raw):
        self.ok, self.status, self.reason, self.folder, point, self.trajectory, summary = raw
        self.point = dict(point)
        self.summary = json.loads(summary)

    def __repr__(self):
        rows = len(self.trajectory.get("t", ()))
        return f"<phrisim.Result {self.folder or self.summary.get('name')}: {self.status}, {rows} rows>"


def _yaml_value(v):
    """A Python value as the YAML text a --set VALUE would carry."""
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)  # shortest round-trip form
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    if v is None:
        return "null"
    raise TypeError(f"cannot write {type(v).__name__} as a scenario value")


def _overrides(set):
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in set.items()]
    return list(set)  # "KEY=VALUE" strings, as on the command line


def load(path, set=None):
    """Loads a scenario file: `set` overrides keys like --set (a dict {"key.path": value} or a
    list of "KEY=VALUE" strings). Raises ScenarioError with the CLI's message."""
    return _phrisim._load(str(path), _overrides(set))


def loads(text, set=None, path="<string>"):
    """The same from YAML text; `path` names it in messages and anchors relative paths."""
    return _phrisim._loads(text, str(path), _overrides(set))


def _check(results, check):
    failed = [r for r in results if not r.ok]
    if check and failed:
        what = "; ".join(f"{r.folder or r.summary.get('name')}: {r.reason}" for r in failed)
        raise RunError(f"{len(failed)} of {len(results)} point(s) failed: {what}", results)
    return results


def run(sc, *, stepped=False, check=True):
    """Runs one scenario point in memory; returns a Result. `stepped`: the step loop even where
    the closed form applies (a linear plant with a noise-free ideal human), as Env steps.
    A failed run raises RunError (check=False returns it with .ok False)."""
    if len(sc) != 1:
        raise ValueError(f"run takes one point; {sc.path} has {len(sc)} (use run_all, or sc[i])")
    return _check([Result(r) for r in _phrisim._run_points(sc, 1, stepped)], check)[0]


def run_all(sc, jobs=1, *, stepped=False, check=True):
    """Runs every point of a sweep (point order) on `jobs` worker threads."""
    return _check([Result(r) for r in _phrisim._run_points(sc, int(jobs), stepped)], check)


def gains(sc):
    """The `phrisim gains --json` object: the controller dict, a list of {folder, controller}
    for a sweep."""
    return json.loads(_phrisim._gains_json(sc))


def ioc(csv_path, sc):
    """`phrisim ioc DATA.csv --scenario SC`: the fit as a dict (numpy matrices; "yaml" is the
    fit file the CLI writes)."""
    return _phrisim._ioc(str(csv_path), sc)


class Env(_phrisim._Env):
    """One scenario point, stepped with the robot's effort from Python (Gymnasium's API).

    observation: [z, f_meas] = [dx_1..dx_n, v_1..v_n, f_1..f_n], what the robot measures.
    action: u_r, the robot's virtual effort (n values) held over the step.
    reward: minus the robot's cost J_r (eq. 6) over the step (the sum over an episode is
        -J_r on [0, duration], as in summary.json).
    info: t, u_r_controller (what the scenario's controller would do now), u_h (the human's
        effort over the step); "reason" when the episode terminated early.
    terminated: the run failed (divergence, a limit); truncated: t reached sim.duration.

    Env always steps (never the closed form): step(info["u_r_controller"]) throughout gives
    run(sc, stepped=True) bit for bit, and run(sc) too whenever the run steps anyway.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, sc):
        super().__init__(sc)
        self.scenario = sc
        n = self.dof
        self.observation_space = Box(-np.inf, np.inf, (3 * n,), np.float64)
        self.action_space = Box(-np.inf, np.inf, (n,), np.float64)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (obs, info). seed: human.noise.seed = seed and
        sim.sensor.seed = seed + 1; None: the last seeds (at first the scenario's) plus the
        number of episodes since, so the first reset() reproduces the scenario's run."""
        if seed is not None:
            self.observation_space.seed(seed)
            self.action_space.seed(seed)
        return self._reset(seed)

    def close(self):
        pass

    @property
    def unwrapped(self):
        return self
