#!/usr/bin/python3
"""Time scipy.linalg.solve_continuous_are on the problems bench_controllers wrote.

Usage: /usr/bin/python3 scipy_care.py [care_problems.txt]
Residual: ||A'P + PA - PGP + Q||_F / (||A'P|| + ||PA|| + ||PGP|| + ||Q||), G = B R^-1 B' (care.h).
"""
import sys
import time
import timeit

import numpy as np
import scipy
import scipy.linalg as sl


def read_problems(path):
    lines = [l.split() for l in open(path) if l.strip()]
    i, out = 0, []
    while i < len(lines):
        name, n, m = lines[i][0], int(lines[i][1]), int(lines[i][2])
        i += 1
        mats = []
        for rows in (n, n, n, m):
            mats.append(np.array([[float(x) for x in lines[i + k]] for k in range(rows)]))
            i += rows
        out.append((name, *mats))
    return out


def residual(A, B, Q, R, P):
    G = B @ np.linalg.solve(R, B.T)
    AtP, PA, PGP = A.T @ P, P @ A, P @ G @ P
    E = AtP + PA - PGP + Q
    den = sum(np.linalg.norm(M) for M in (AtP, PA, PGP, Q))
    return np.linalg.norm(E) / den


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "care_problems.txt"
    print(f"scipy {scipy.__version__}, numpy {np.__version__}")
    for name, A, B, Q, R in read_problems(path):
        f = lambda: sl.solve_continuous_are(A, B, Q, R)
        reps = 200
        best = min(timeit.repeat(f, number=reps, repeat=5)) / reps
        # CPU time too: on a loaded machine wall time includes waiting for a core, and the
        # Google Benchmark side reports both.
        cpu = min(timeit.repeat(f, number=reps, repeat=5, timer=time.process_time)) / reps
        P = f()
        print(f"{name}: scipy solve_continuous_are {best * 1e6:.1f} us wall, "
              f"{cpu * 1e6:.1f} us CPU, residual {residual(A, B, Q, R, P):.3e}")


if __name__ == "__main__":
    main()
