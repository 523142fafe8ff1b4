"""Shared helpers: the CLI's outputs, read independently of the module under test."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

SOURCE = os.environ.get("PHRISIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("PHRISIM_BIN", os.path.join(SOURCE, "build", "phrisim"))


def scenario_path(rel):
    return os.path.join(SOURCE, "scenarios", rel)


def cli(*args, check=True):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"phrisim {' '.join(args)} -> {p.returncode}: {p.stderr}")
    return p


def read_csv_bits(path):
    """trajectory.csv as {column: uint64 bit patterns}, each field parsed with float()."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        cols[name] = np.array([float(r[j]) for r in body], dtype=np.float64).view(np.uint64)
    return header, cols


def read_summary(path):
    with open(path) as f:
        s = json.load(f)
    s.pop("resources", None)
    return s


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture
def cli_run(tmp_path):
    """Runs `phrisim run SCENARIO -o DIR --set ...` and returns (header, bit columns, summary)
    of point `folder` ("" without a sweep)."""
    def go(scenario, sets=(), folder=""):
        out = tmp_path / "cli"
        args = ["run", scenario, "-o", str(out)]
        for s in sets:
            args += ["--set", s]
        cli(*args, check=False)
        d = out / folder if folder else out
        header, cols = read_csv_bits(d / "trajectory.csv")
        return header, cols, read_summary(d / "summary.json")
    return go
