#!/usr/bin/python3
"""Independent reference for phrisim's gains, trajectories and costs (SciPy, not our code).

Usage: reference_check.py PHRISIM_BINARY WORKDIR

For random 1- and 2-DOF games (full matrices) and the paper's parameters it runs
`phrisim gains --json` and `phrisim run`, and compares with:
  - CGT / LQR gains from scipy.linalg.solve_continuous_are,
  - NCGT gains from a Lyapunov iteration with scipy.linalg.solve_continuous_lyapunov,
  - the closed-loop trajectory from scipy.linalg.expm,
  - the costs of eqs. 5-6 by composite Simpson on a fine grid of the exact solution.
Exits non-zero on any mismatch.
"""
import json
import os
import subprocess
import sys

import numpy as np
from scipy.linalg import expm, solve_continuous_are, solve_continuous_lyapunov

BIN, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(name, got, want, rtol, atol=0.0):
    got, want = np.asarray(got, float), np.asarray(want, float)
    if got.shape != want.shape or not np.allclose(got, want, rtol=rtol, atol=atol):
        failures.append(f"{name}: got {got.tolist()} want {want.tolist()}")


def mat_yaml(m):
    return "[" + ", ".join("[" + ", ".join(repr(float(x)) for x in row) + "]" for row in m) + "]"


def vec_yaml(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def spd(rng, n, scale):
    a = rng.normal(size=(n, n))
    return scale * (a @ a.T / n + 0.5 * np.eye(n))


def psd_diag(rng, n):
    return np.diag(rng.uniform(0.05, 2.0, size=n))


def game(case):
    n = case["n"]
    M, D, K = case["M"], case["D"], case["K"]
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ D]])
    B = np.vstack([np.zeros((n, n)), Mi])
    return A, B


def reference(case, ctype, alpha):
    A, B = game(case)
    n = case["n"]
    Qh = alpha * case["Qhh"] + (1 - alpha) * case["Qrh"]
    Qr = alpha * case["Qhr"] + (1 - alpha) * case["Qrr"]
    rh, rr = case["ref_h"], case["ref_r"]
    if ctype == "cgt":
        Bj = np.hstack([B, B])
        Rgt = np.block([[alpha * case["Rh"], np.zeros((n, n))],
                        [np.zeros((n, n)), (1 - alpha) * case["Rr"]]])
        P = solve_continuous_are(A, Bj, Qh + Qr, Rgt)
        Kj = np.linalg.solve(Rgt, Bj.T @ P)
        zref = np.linalg.pinv(Qh + Qr) @ (Qh @ rh + Qr @ rr)
        return Kj[:n], Kj[n:], zref, zref
    Ph = solve_continuous_are(A, B, Qh, case["Rh"])
    Pr = solve_continuous_are(A, B, Qr, case["Rr"])
    Kh = np.linalg.solve(case["Rh"], B.T @ Ph)
    Kr = np.linalg.solve(case["Rr"], B.T @ Pr)
    if ctype == "ncgt":
        for _ in range(5000):
            Acl = A - B @ Kh - B @ Kr
            Ph = solve_continuous_lyapunov(Acl.T, -(Qh + Kh.T @ case["Rh"] @ Kh))
            Pr = solve_continuous_lyapunov(Acl.T, -(Qr + Kr.T @ case["Rr"] @ Kr))
            Kh_new = np.linalg.solve(case["Rh"], B.T @ Ph)
            Kr_new = np.linalg.solve(case["Rr"], B.T @ Pr)
            step = np.abs(Kh_new - Kh).max() + np.abs(Kr_new - Kr).max()
            Kh, Kr = 0.5 * (Kh + Kh_new), 0.5 * (Kr + Kr_new)
            if step < 1e-13 * (1 + np.abs(Kh).max() + np.abs(Kr).max()):
                break
    return Kh, Kr, rh, rr


def write_scenario(path, case, ctype, alpha, duration, windows):
    with open(path, "w") as f:
        f.write(f"name: ref\nplant: {{dof: {case['n']}, M: {mat_yaml(case['M'])}, "
                f"D: {mat_yaml(case['D'])}, K: {mat_yaml(case['K'])}}}\n")
        f.write(f"task: {{z0: {vec_yaml(case['z0'])}, ref_h: {vec_yaml(case['ref_h'])}, "
                f"ref_r: {vec_yaml(case['ref_r'])}}}\n")
        f.write("weights: {" + ", ".join(f"{k}: {mat_yaml(case[k])}" for k in
                                          ("Qhh", "Qhr", "Qrh", "Qrr", "Rh", "Rr")) + "}\n")
        f.write(f"controller: {{type: {ctype}, alpha: {alpha!r}}}\n")
        f.write(f"sim: {{engine: linear, duration: {duration!r}, dt: 0.001, output_dt: 0.01}}\n")
        f.write(f"metrics: {{windows: {vec_yaml(windows)}}}\n")


def simpson_costs(case, Kh, Kr, sh, sr, T):
    A, B = game(case)
    nz = A.shape[0]
    F = np.zeros((nz + 1, nz + 1))
    F[:nz, :nz] = A - B @ Kh - B @ Kr
    F[:nz, nz] = B @ Kh @ sh + B @ Kr @ sr
    N = 4000
    E = expm(F * T / N)
    v = np.append(case["z0"], 1.0)
    jh = np.zeros(N + 1)
    jr = np.zeros(N + 1)
    for i in range(N + 1):
        z = v[:nz]
        uh, ur = -Kh @ (z - sh), -Kr @ (z - sr)
        eh, er = z - case["ref_h"], z - case["ref_r"]
        jh[i] = eh @ case["Qhh"] @ eh + er @ case["Qhr"] @ er + uh @ case["Rh"] @ uh
        jr[i] = eh @ case["Qrh"] @ eh + er @ case["Qrr"] @ er + ur @ case["Rr"] @ ur
        v = E @ v
    w = np.ones(N + 1)
    w[1:-1:2], w[2:-1:2] = 4, 2
    h = T / N
    return (w @ jh) * h / 3, (w @ jr) * h / 3


def run_case(label, case, ctype, alpha):
    path = os.path.join(WORK, f"{label}_{ctype}_{alpha}.yaml")
    duration, windows = 3.0, [1.25, 3.0]
    write_scenario(path, case, ctype, alpha, duration, windows)
    out = subprocess.run([BIN, "gains", path, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        failures.append(f"{label} {ctype}: gains exit {out.returncode}: {out.stderr.strip()}")
        return
    g = json.loads(out.stdout)
    Kh, Kr, sh, sr = reference(case, ctype, alpha)
    tag = f"{label} {ctype} alpha={alpha}"
    check(f"{tag} K_h", g["K_h"], Kh, 1e-8, 1e-10)
    check(f"{tag} K_r", g["K_r"], Kr, 1e-8, 1e-10)
    if ctype == "cgt":
        check(f"{tag} z_ref", g["z_ref"], sh, 1e-9, 1e-12)
    d = os.path.join(WORK, f"out_{label}_{ctype}_{alpha}")
    out = subprocess.run([BIN, "run", path, "-o", d], capture_output=True, text=True)
    if out.returncode != 0:
        failures.append(f"{tag}: run exit {out.returncode}: {out.stderr.strip()}")
        return
    data = np.genfromtxt(os.path.join(d, "trajectory.csv"), delimiter=",", names=True)
    A, B = game(case)
    nz = A.shape[0]
    F = np.zeros((nz + 1, nz + 1))
    F[:nz, :nz] = A - B @ Kh - B @ Kr
    F[:nz, nz] = B @ Kh @ sh + B @ Kr @ sr
    n = case["n"]
    for t_check in (0.5, 1.0, 3.0):
        row = int(round(t_check / 0.01))
        zt = (expm(F * t_check) @ np.append(case["z0"], 1.0))[:nz]
        got = [data[f"x_{i + 1}"][row] for i in range(n)] + [data[f"v_{i + 1}"][row] for i in range(n)]
        check(f"{tag} z({t_check})", got, zt, 1e-8, 1e-10)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    for T in windows:
        jh, jr = simpson_costs(case, Kh, Kr, sh, sr, T)
        key = repr(T) if T != int(T) else str(int(T))
        check(f"{tag} J_h[{T}]", s["costs"][key]["J_h"], jh, 1e-6)
        check(f"{tag} J_r[{T}]", s["costs"][key]["J_r"], jr, 1e-6)


def paper_case():
    return dict(n=1, M=np.array([[10.0]]), D=np.array([[25.0]]), K=np.zeros((1, 1)),
                z0=np.zeros(2), ref_h=np.array([1.0, 0]), ref_r=np.array([0.5, 0]),
                Qhh=np.diag([1, 1e-4]), Qhr=np.zeros((2, 2)), Qrh=np.zeros((2, 2)),
                Qrr=np.diag([1, 1e-4]), Rh=np.array([[5e-4]]), Rr=np.array([[5e-4]]))


def random_case(rng, n):
    c = dict(n=n, M=spd(rng, n, 5.0), D=spd(rng, n, 10.0), K=spd(rng, n, 2.0) * rng.integers(0, 2),
             z0=rng.normal(size=2 * n) * 0.2, ref_h=np.concatenate([rng.normal(size=n), np.zeros(n)]),
             ref_r=np.concatenate([rng.normal(size=n), np.zeros(n)]))
    for k in ("Qhh", "Qrr"):
        c[k] = spd(rng, 2 * n, 1.0)
    for k in ("Qhr", "Qrh"):
        c[k] = psd_diag(rng, 2 * n) * 0.3
    c["Rh"] = spd(rng, n, 1e-3)
    c["Rr"] = spd(rng, n, 2e-3)
    return c


rng = np.random.default_rng(20261213)
cases = [("paper", paper_case())] + [(f"rand{i}_n{n}", random_case(rng, n))
                                     for i, n in enumerate((1, 2, 2, 3))]
for label, case in cases:
    for ctype in ("cgt", "lqr", "ncgt"):
        for alpha in (0.2, 0.5, 0.85):
            run_case(label, case, ctype, alpha)

if failures:
    print(f"{len(failures)} mismatches:")
    for f in failures[:40]:
        print("  " + f)
    print(f"0 passed, {len(failures)} failed")
    sys.exit(1)
print(f"reference check: {len(cases) * 9} cases agree with SciPy")
