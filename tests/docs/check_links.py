#!/usr/bin/python3
"""Link checker for README.md, BENCHMARKS.md and docs/*.md.

    check_links.py SOURCE_DIR [PHRISIM_BINARY]

Every relative link and image exists inside the repository; nothing points at the design
notes that are not shipped (math.md, interface.md, ...) or at absolute paths; every command
marker precedes a fenced block. With PHRISIM_BINARY, also: the README's synopsis names every
command and every option of `phrisim CMD --help`. Exit 1 listing every problem.
"""
import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True
from doc_blocks import documents, runnable_blocks  # noqa: E402

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
NOT_SHIPPED = re.compile(r"\b(math\.md|interface\.md|architecture\.md|paper\.txt|"
                         r"debian-notes\.md)|/work/")


def check_document(doc, source, problems):
    rel = os.path.relpath(doc, source)
    text = open(doc, encoding="utf-8").read()
    for n, line in enumerate(text.split("\n"), 1):
        for m in NOT_SHIPPED.finditer(line):
            # docs/architecture.md is the repository's own; a bare name that a docs/ file
            # carries is that file, not the design note of the same name.
            if m.group(0) != "/work/" and os.path.exists(os.path.join(source, "docs", m.group(0))):
                continue
            problems.append(f"{rel}:{n}: refers to {m.group(0)}, which is not in the repository")
        for m in LINK.finditer(line):
            target = m.group(1)
            if re.match(r"[a-z]+:", target) or target.startswith("#"):
                continue  # a URL or an anchor in this file
            path = target.split("#", 1)[0]
            if path.startswith("/"):
                problems.append(f"{rel}:{n}: absolute link {target}")
                continue
            full = os.path.normpath(os.path.join(os.path.dirname(doc), path))
            if os.path.relpath(full, source).startswith(".."):
                problems.append(f"{rel}:{n}: {target} points outside the repository")
            elif not os.path.exists(full):
                problems.append(f"{rel}:{n}: {target} does not exist")
    try:
        runnable_blocks(doc)
    except ValueError as e:
        problems.append(str(e))


def synopsis(readme):
    """The README's block under '## Commands' (indented or fenced), as one string."""
    text = open(readme, encoding="utf-8").read()
    part = text.split("## Commands", 1)[1].split("\n## ", 1)[0]
    return part


def check_synopsis(readme, phrisim, problems):
    syn = synopsis(readme)
    top = subprocess.run([phrisim, "--help"], capture_output=True, text=True).stdout
    listed = re.split(r"^subcommands:", top, maxsplit=1, flags=re.M | re.I)
    commands = re.findall(r"^\s{2}(\w+)\s{2,}", listed[-1], re.M) if len(listed) == 2 else []
    if not commands:
        problems.append("phrisim --help lists no subcommands (cannot check the synopsis)")
    for cmd in commands:
        words = [cmd] + (["export"] if cmd == "model" else [])
        help_text = subprocess.run([phrisim, *words, "--help"], capture_output=True,
                                   text=True).stdout
        if not re.search(rf"phrisim {' '.join(words)}\b", syn):
            problems.append(f"README.md synopsis: no line for `phrisim {' '.join(words)}`")
            continue
        line = next(l for l in syn.split("\n") if re.search(rf"phrisim {' '.join(words)}\b", l))
        for short, opt in re.findall(r"^\s+(-\w)?,?(--[\w-]+)", help_text, re.M):
            if opt == "--help":
                continue
            # Either spelling will do: `-o DIR` or `--output DIR`.
            named = opt in line or (short and re.search(rf"(^|[\s\[]){short}\b", line))
            if not named:
                problems.append(f"README.md synopsis: `phrisim {' '.join(words)}` lacks {opt}")


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    source = os.path.abspath(sys.argv[1])
    problems = []
    docs = documents(source)
    for doc in docs:
        check_document(doc, source, problems)
    if len(sys.argv) == 3:
        check_synopsis(os.path.join(source, "README.md"), sys.argv[2], problems)
    for p in problems:
        print(p)
    print(f"{len(docs)} documents checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
