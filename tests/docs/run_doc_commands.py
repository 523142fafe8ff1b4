#!/usr/bin/python3
"""Doc test: runs every marked command block of README.md and docs/*.md as written.

    run_doc_commands.py SOURCE_DIR BUILD_DIR WORK_DIR [--only FILE.md]

Each block runs under `bash -euo pipefail` in WORK_DIR (emptied first), a stand-in for the
top of a fresh build: scenarios/, scripts/, models/, tests/ and data/ link to the source tree,
build/ to BUILD_DIR, and BUILD_DIR is first on PATH (so `phrisim` and `build/phrisim` both
work). Blocks of one file run in order in the same WORK_DIR (a later block may use an earlier
one's results). Exit 1 naming FILE:LINE of every failing block.
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True
from doc_blocks import documents, runnable_blocks  # noqa: E402

LINKED = ["scenarios", "scripts", "models", "tests", "data", "bench"]  # not docs/: blocks must not write there


def prepare(work, source, build):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in LINKED:
        if os.path.exists(os.path.join(source, name)):
            os.symlink(os.path.join(source, name), os.path.join(work, name))
    os.symlink(build, os.path.join(work, "build"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("source")
    ap.add_argument("build")
    ap.add_argument("work")
    ap.add_argument("--only", help="run the blocks of this file only (a name like README.md)")
    args = ap.parse_args()
    source, build, work = (os.path.abspath(p) for p in (args.source, args.build, args.work))
    env = dict(os.environ, PATH=build + os.pathsep + os.environ.get("PATH", ""), CI="1")
    failures, ran = [], 0
    for doc in documents(source):
        rel = os.path.relpath(doc, source)
        if args.only and rel != args.only and os.path.basename(doc) != args.only:
            continue
        blocks = runnable_blocks(doc)
        if not blocks:
            continue
        prepare(work, source, build)
        for line, text in blocks:
            ran += 1
            print(f"== {rel}:{line}\n{text}", flush=True)
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=work, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if r.returncode != 0:
                print(r.stdout[-4000:])
                failures.append(f"{rel}:{line}: exit {r.returncode}")
    print(f"{ran} command blocks run, {len(failures)} failed")
    for f in failures:
        print("FAILED " + f)
    if ran == 0:
        print("no marked command block found (<!-- doctest --> before a fenced block)")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
