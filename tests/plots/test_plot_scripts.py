#!/usr/bin/python3
"""The plot scripts behave as tools: `--help` exits 0 and creates nothing; a missing results
folder exits 2 with an `error:` message naming it and creates nothing (no output folder, no
__pycache__ beside the scripts).

    test_plot_scripts.py SOURCE_DIR WORK_DIR
"""
import os
import shutil
import subprocess
import sys

SCRIPTS = {  # script: the arguments of a call whose results folder does not exist
    "plot_paper.py": ["missing"],
    "plot_experiment.py": ["missing"],
    "plot_six_dof.py": ["missing", "missing_linear"],
    "plot_batch.py": ["missing", "fig4"],
    "plot_beyond.py": ["--phrisim", "missing/phrisim", "--results", "missing"],
    "plot_li2019.py": ["--phrisim", "missing/phrisim", "--results", "missing"],
    "plot_estimation.py": ["--phrisim", "missing/phrisim", "--results", "missing"],
}


def tree(path):
    return sorted(os.path.relpath(os.path.join(d, f), path)
                  for d, dirs, files in os.walk(path) for f in files + dirs)


def main():
    source, work = (os.path.abspath(p) for p in sys.argv[1:3])
    scripts = os.path.join(source, "scripts")
    failures = []
    for name, missing_args in SCRIPTS.items():
        for args, want_rc in ((["--help"], 0), (missing_args + ["-o", "out"], 2)):
            shutil.rmtree(work, ignore_errors=True)
            os.makedirs(work)
            before = tree(scripts)
            r = subprocess.run(["/usr/bin/python3", os.path.join(scripts, name), *args],
                               cwd=work, capture_output=True, text=True)
            what = f"{name} {' '.join(args)}"
            if r.returncode != want_rc:
                failures.append(f"{what}: exit {r.returncode}, expected {want_rc}\n{r.stderr}")
            if want_rc == 0 and "usage:" not in r.stdout:
                failures.append(f"{what}: no usage text on stdout")
            if want_rc == 2 and ("error:" not in r.stderr or "missing" not in r.stderr):
                failures.append(f"{what}: stderr does not name the missing folder: {r.stderr!r}")
            if os.listdir(work):
                failures.append(f"{what}: created {os.listdir(work)}")
            if tree(scripts) != before:
                failures.append(f"{what}: changed scripts/ ({set(tree(scripts)) ^ set(before)})")
    shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAILED " + f)
    print(f"{len(SCRIPTS)} scripts checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
