#!/usr/bin/python3
"""The Fig. 4 sweep done with SciPy/NumPy, as the baseline for phrisim's speed goal.

Same work as `phrisim run scenarios/paper/fig4.yaml`: for 19 alphas x 3 controllers, solve the
gains (CARE; NCGT by Lyapunov iteration), the exact closed-loop trajectory on a 1 ms grid over
10 s (matrix exponential), the exact costs on [0, 10] (Van Loan), and write trajectory.csv
(shortest round-trip numbers via repr) and summary.json per point.
Usage: fig4_scipy.py OUT_DIR
"""
import json
import os
import sys

import numpy as np
from scipy.linalg import expm, solve_continuous_are, solve_continuous_lyapunov

out = sys.argv[1]
M, D = 10.0, 25.0
A = np.array([[0, 1], [0, -D / M]])
B = np.array([[0], [1 / M]])
Qhh = Qrr = np.diag([1, 1e-4])
Qhr = Qrh = np.zeros((2, 2))
Rh = Rr = np.array([[5e-4]])
rh, rr = np.array([1.0, 0]), np.array([0.5, 0])
dt, T = 1e-3, 10.0


def gains(ctype, a):
    Qh, Qr = a * Qhh + (1 - a) * Qrh, a * Qhr + (1 - a) * Qrr
    if ctype == "cgt":
        Bj = np.hstack([B, B])
        R = np.diag([a * Rh[0, 0], (1 - a) * Rr[0, 0]])
        P = solve_continuous_are(A, Bj, Qh + Qr, R)
        K = np.linalg.solve(R, Bj.T @ P)
        z = np.linalg.pinv(Qh + Qr) @ (Qh @ rh + Qr @ rr)
        return K[:1], K[1:], z, z
    Kh = np.linalg.solve(Rh, B.T @ solve_continuous_are(A, B, Qh, Rh))
    Kr = np.linalg.solve(Rr, B.T @ solve_continuous_are(A, B, Qr, Rr))
    if ctype == "ncgt":
        for _ in range(500):
            Acl = A - B @ Kh - B @ Kr
            Ph = solve_continuous_lyapunov(Acl.T, -(Qh + Kh.T @ Rh @ Kh))
            Pr = solve_continuous_lyapunov(Acl.T, -(Qr + Kr.T @ Rr @ Kr))
            Khn, Krn = np.linalg.solve(Rh, B.T @ Ph), np.linalg.solve(Rr, B.T @ Pr)
            done = np.abs(Khn - Kh).max() + np.abs(Krn - Kr).max() < 1e-14
            Kh, Kr = 0.5 * (Kh + Khn), 0.5 * (Kr + Krn)
            if done:
                break
    return Kh, Kr, rh, rr


def run(ctype, a, d):
    Kh, Kr, sh, sr = gains(ctype, a)
    F = np.zeros((3, 3))
    F[:2, :2] = A - B @ Kh - B @ Kr
    F[:2, 2] = B @ Kh @ sh + B @ Kr @ sr
    E = expm(F * dt)
    n = int(round(T / dt))
    V = np.empty((n + 1, 3))
    V[0] = [0, 0, 1]
    for k in range(n):
        V[k + 1] = E @ V[k]
    Z = V[:, :2]
    uh = -(Z - sh) @ Kh.T
    ur = -(Z - sr) @ Kr.T
    t = np.arange(n + 1) * dt
    cols = np.column_stack([t, Z, uh, ur, uh, uh])
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "trajectory.csv"), "w") as f:
        f.write("t,x_1,v_1,uh_1,ur_1,uh_nominal_1,f_meas_1\n")
        f.write("\n".join(",".join(repr(float(x)) for x in row) for row in cols))
        f.write("\n")
    # Exact costs by Van Loan on v = [z; 1].
    L = np.zeros((5, 3))
    L[:2, :2] = np.eye(2)
    L[2, :2], L[2, 2] = -Kh, (Kh @ sh)[0]
    L[3, :2], L[3, 2] = -Kr, (Kr @ sr)[0]
    L[4, 2] = 1
    def form(Qa, ra, Qb, rb, R, row):
        Pa = np.hstack([np.eye(2), np.zeros((2, 2)), -ra[:, None]])
        Pb = np.hstack([np.eye(2), np.zeros((2, 2)), -rb[:, None]])
        Pu = np.zeros((1, 5)); Pu[0, row] = 1
        S = Pa.T @ Qa @ Pa + Pb.T @ Qb @ Pb + Pu.T @ R @ Pu
        return L.T @ S @ L
    costs = {}
    for name, S in (("J_h", form(Qhh, rh, Qhr, rr, Rh, 2)), ("J_r", form(Qrh, rh, Qrr, rr, Rr, 3))):
        H = np.block([[-F.T, S], [np.zeros((3, 3)), F]])
        X = expm(H * T)
        W = X[3:, 3:].T @ X[:3, 3:]
        v0 = np.array([0, 0, 1.0])
        costs[name] = float(v0 @ W @ v0)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"controller": {"type": ctype, "alpha": a, "K_h": Kh.tolist(), "K_r": Kr.tolist()},
                   "costs": {"10": costs}}, f, indent=2)


alphas = [round(0.05 * i, 2) for i in range(1, 20)]
for a in alphas:
    for c in ("cgt", "lqr", "ncgt"):
        run(c, a, os.path.join(out, f"controller.alpha={a},controller.type={c}"))
