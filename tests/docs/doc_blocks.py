"""The runnable command blocks of the docs: a fenced block right after a line
`<!-- doctest -->` (a blank line between them is allowed). Shared by run_doc_commands.py and
check_links.py."""
import glob
import os
import re

MARKER = "<!-- doctest -->"
FENCE = re.compile(r"^(```+|~~~+)")


def documents(source):
    """README.md, BENCHMARKS.md and docs/*.md of the source tree, in a stable order."""
    docs = [os.path.join(source, "README.md"), os.path.join(source, "BENCHMARKS.md")]
    docs += sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    return [d for d in docs if os.path.isfile(d)]


def runnable_blocks(path):
    """[(first line number, text)] of the marked blocks of one file; raises ValueError for a
    marker not followed by a fenced block or a block that is never closed."""
    lines = open(path, encoding="utf-8").read().split("\n")
    blocks = []
    i = 0
    while i < len(lines):
        if lines[i].strip() != MARKER:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        m = FENCE.match(lines[j]) if j < len(lines) else None
        if not m:
            raise ValueError(f"{path}:{i + 1}: {MARKER} is not followed by a fenced code block")
        body, k = [], j + 1
        while k < len(lines) and not lines[k].startswith(m.group(1)):
            body.append(lines[k])
            k += 1
        if k == len(lines):
            raise ValueError(f"{path}:{j + 1}: the code block is never closed")
        blocks.append((j + 2, "\n".join(body)))
        i = k + 1
    return blocks
