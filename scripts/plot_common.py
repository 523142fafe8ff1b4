"""What every plot script shares: one command line (RESULTS... [-o DIR], --help), inputs
checked before anything is written (a bad call creates nothing and exits 2), matplotlib
imported only when a figure is drawn (Agg, no display), and one colour cycle without yellow.
"""
import argparse
import csv
import os
import re
import sys

EXIT_USAGE = 2
# Readable on white: tab10 without its olive/yellow and grey entries.
COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
           "tab:pink", "tab:cyan", "black"]
LINESTYLE = {"cgt": "-", "lqr": "--", "ncgt": ":"}


def parser(doc):
    """An argparse parser whose --help is the script's docstring."""
    first, _, rest = doc.strip().partition("\n")
    return argparse.ArgumentParser(description=first, epilog=rest.strip() or None,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)


def add_out(ap, default):
    ap.add_argument("-o", "--out", metavar="DIR", default=None,
                    help=f"folder for the figures (default: {default}); created when the "
                         "first figure is written")


def fail(message):
    """Usage error: a message on stderr, exit 2, nothing written."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(EXIT_USAGE)


def require_dir(path, expected):
    if not os.path.isdir(path):
        fail(f"{path}: no such results folder (expected {expected})")


def require_file(path, expected):
    if not os.path.isfile(path):
        fail(f"{path}: not found (expected {expected})")


_plt = None


def pyplot():
    """matplotlib.pyplot with the Agg backend, imported on first use (it is most of the time)."""
    global _plt
    if _plt is None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        _plt = plt
    return _plt


def save(fig, out, name, exts=("png", "pdf"), dpi=130):
    """Writes OUT/NAME.EXT for each extension through a temporary name, so a file under its
    final name is complete; metadata without dates, so re-made figures are byte-stable."""
    os.makedirs(out, exist_ok=True)
    fig.tight_layout()
    for ext in exts:
        final = os.path.join(out, f"{name}.{ext}")
        part = os.path.join(out, f".{name}.part.{ext}")
        meta = {"Software": None} if ext == "png" else {"CreationDate": None, "Producer": None}
        fig.savefig(part, dpi=dpi, metadata=meta)
        os.replace(part, final)
    pyplot().close(fig)
    print(f"wrote {os.path.join(out, name)}." + "/.".join(exts))


def read_columns(path):
    """trajectory.csv as {column: [float, ...]}."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = [[] for _ in header]
        for row in reader:
            for c, v in zip(cols, row):
                c.append(float(v))
    return dict(zip(header, cols))


def read_index(folder):
    with open(os.path.join(folder, "index.csv"), newline="") as f:
        return list(csv.DictReader(f))


def read_references(folder):
    """task.ref_h and task.ref_r of the point (first component) from scenario.resolved.yaml."""
    refs = {}
    with open(os.path.join(folder, "scenario.resolved.yaml")) as f:
        for line in f:
            m = re.match(r"\s+(ref_h|ref_r): \[([^,\]]+)", line)
            if m:
                refs[m.group(1)] = float(m.group(2))
    return refs
