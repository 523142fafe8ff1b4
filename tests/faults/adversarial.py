#!/usr/bin/env python3
"""An adversarial pass over the whole phrisim CLI (docs/hardening.md, "Round 2").

Usage: adversarial.py PHRISIM_BINARY SCENARIO_DIR WORK_DIR [--list]

Each attempt runs the binary once with a hostile input and checks the invariants every command
promises: it ends by itself (no hang, 20 s), it is not killed by a signal (no crash, no sanitizer
abort), a non-zero exit is 1 or 2 (or 128 + the signal we sent) with `error:` on stderr, and no
file outside the output folder changes (a victim file and /dev/full are checked after every
attempt). Prints one line per failed attempt and `N passed, N failed`; exit 1 if any failed.
"""
import os
import signal
import stat
import subprocess
import sys
import time

BIN, SCEN, WORK = (os.path.abspath(a) for a in sys.argv[1:4])
os.makedirs(WORK, exist_ok=True)
VICTIM = os.path.join(WORK, "victim.txt")
PRECIOUS = b"precious\n"
BASE = os.path.join(SCEN, "paper", "base.yaml")
ENV = dict(os.environ, CI="1")


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "wb") as f:
        f.write(text if isinstance(text, bytes) else text.encode())
    return path


def small(extra="", name="adv"):
    return (f"extends: {BASE}\nname: {name}\nsim: {{engine: linear, duration: 0.2, dt: 0.001}}\n"
            f"metrics: {{windows: [0.2]}}\n" + extra)


attempts = []  # (label, argv, setup, expect) ; expect: None (any of 0/1/2) or a set of codes


def add(label, args, setup=None, codes=None, stdin=None, signal_after=None):
    attempts.append(dict(label=label, args=args, setup=setup, codes=codes, stdin=stdin,
                         signal_after=signal_after))


def out_dir(label):
    return os.path.join(WORK, "out_" + "".join(c if c.isalnum() else "_" for c in label)[:60])


# 1. Output paths: every writer's target as a symlink to the victim, a directory, a device.
targets = ["trajectory.csv", "summary.json", "scenario.resolved.yaml", "index.csv", ".phrisim-run.json",
           ".phrisim.lock"]
for name in targets:
    for planted in ("", ".part", ".part-aaaaaa", ".partial"):
        def setup(name=name, planted=planted, d=None):
            d = out_dir(f"sym_{name}{planted}")
            os.makedirs(d, exist_ok=True)
            link = os.path.join(d, name + planted)
            if os.path.lexists(link):
                os.remove(link)
            os.symlink(VICTIM, link)
            return d
        d = out_dir(f"sym_{name}{planted}")
        sweep = name == "index.csv"
        sc = write(f"sym_{name}{planted}.yaml",
                   small("sweep: {controller.alpha: [0.3, 0.6]}\n" if sweep else ""))
        add(f"run -o with {name}{planted} a symlink", ["run", sc, "-o", d], setup)
for cmd in (["model", "export", "-o"], ["ioc", os.devnull, "--scenario", BASE, "-o"],
            ["render", BASE, "--set", "sim.duration=0.1", "--set", "metrics.windows=[0.1]", "-o"]):
    for kind in ("symlink", "dir", "/dev/full", "/dev/null", "fifo"):
        ext = ".mp4" if cmd[0] == "render" else ".yaml"
        def setup(kind=kind, ext=ext, cmd=cmd):
            p = os.path.join(WORK, f"target_{cmd[0]}_{kind.strip('/').replace('/', '_')}{ext}")
            if os.path.lexists(p):
                os.system(f"rm -rf '{p}'")
            if kind == "symlink":
                os.symlink(VICTIM, p)
            elif kind == "dir":
                os.makedirs(p)
            elif kind == "fifo":
                os.mkfifo(p)
            return p
        target = kind if kind.startswith("/dev") else os.path.join(
            WORK, f"target_{cmd[0]}_{kind}{ext}")
        add(f"{cmd[0]} -o {kind}", cmd + [target], setup, codes={1, 2})
# 2. Scenario values that must be refused at load (exit 2) or run as a failed point (exit 1).
values = {
    "human.delay": ["1e308", "-1", ".nan", ".inf", "1e-300", "'x'", "[1]"],
    "video.fps": ["1e-300", "0", "-30", ".nan", "1e308", "'30'"],
    "video.width": ["1", "3", "0", "-2", "100000", "1e308", "641"],
    "sim.dt": ["0", "-1", "1e-300", ".nan", "1e308", "0.3"],
    "sim.duration": ["0", "1e308", "-1", ".inf", "1e-12"],
    "task.ref_h": ["[1e308, 0]", "[.nan, 0]", "[1]", "[1, 2, 3]", "'a'", "[[1]]"],
    "weights.Rr": ["0", "-1", "1e-320", ".inf", "[[1, 2]]"],
    "weights.Qhh": ["[-1, 0]", "[[1, 2], [3, 4]]", "[1e308, 1e308]"],
    "controller.alpha": ["0", "1", "2", "-0.5", ".nan", "[0.5]", "'half'"],
    "controller.type": ["'nash'", "1", "''", "[cgt]"],
    "plant.M": ["0", "-10", "1e-300", "[[1, 2], [3, 4]]", ".nan"],
    "plant.dof": ["0", "7", "1.5", "-1", "1e308"],
    "metrics.windows": ["[]", "[0]", "[-1]", "[1e308]", "[.nan]", "3.5"],
    "name": ["''", "'../x'", "'/abs'", "'report.md'", "'a b'", "'.phrisim-run.json'",
             "'x.part'", "'shard-1-of-2.json'", "'\\0'"],
    "human.noise.std": ["-1", ".nan", "1e308"],
    "human.model": ["'ioc'", "'robot'", "1"],
}
for key, vals in values.items():
    for v in vals:
        for cmd in ("validate", "run"):
            section, _, leaf = key.partition(".")
            body = f"{section}: {{{leaf}: {v}}}\n" if leaf else f"{section}: {v}\n"
            text = (f"extends: {BASE}\n" + ("name: adv\n" if key != "name" else "") +
                    "sim: {engine: linear, duration: 0.2, dt: 0.001}\nmetrics: {windows: [0.2]}\n")
            # the key's own section replaces the defaults above when they share it
            if section in ("sim", "metrics"):
                text = text.replace(f"{section}: {{", f"{section}: {{{leaf}: {v}, ", 1)
            else:
                text += body
            sc = write(f"val_{key}_{abs(hash(v))}_{cmd}.yaml", text)
            args = [cmd, sc] + (["-o", out_dir(f"val_{key}_{v}")] if cmd == "run" else [])
            add(f"{cmd} {key}={v}", args)
# 3. Usage: unknown commands and flags, missing and malformed arguments, --set.
for args in (["rnu"], ["runn", BASE], [], ["--bogus"], ["run"], ["run", BASE, "--set"],
             ["run", BASE, "--set", "nokey"], ["run", BASE, "--set", "controller.alpha=0.1 1e-4"],
             ["run", BASE, "--set", "controller.alpha=[oops"], ["run", BASE, "--set", "a.b.c.d=1"],
             ["run", BASE, "--set", "sim.duration=1e308"], ["batch"], ["batch", BASE, "-j", "0"],
             ["batch", BASE, "-j", "x"], ["batch", BASE, "--shard", "0/2"],
             ["batch", BASE, "--shard", "3/2"], ["batch", BASE, "--shard", "x"], ["merge"],
             ["merge", WORK, "-o"], ["merge", "/nonexistent", "-o", os.path.join(WORK, "m")],
             ["regress", BASE], ["regress", BASE, "--golden", "/nonexistent"],
             ["gains"], ["gains", "/nonexistent.yaml"], ["gains", "/etc/shadow"],
             ["validate", "/dev/zero"], ["validate", "/dev/null"], ["validate", WORK],
             ["ioc"], ["ioc", "/dev/zero", "--scenario", BASE], ["ioc", BASE, "--scenario", BASE],
             ["ioc", WORK, "--scenario", BASE], ["render", BASE], ["render", BASE, "-o", "x.avi"],
             ["render", BASE, "-o", os.path.join(WORK, "s.mp4"), "--snapshot", "nan"],
             ["render", BASE, "-o", os.path.join(WORK, "s.mp4"), "--snapshot", "1e308"],
             ["render", BASE, "-o", os.path.join(WORK, "s.mp4"), "--snapshot", "-1"],
             ["render", BASE, "-o", os.path.join(WORK, "s.mp4"), "--snapshot-file", "x.png"],
             ["model"], ["model", "import"], ["run", "/dev/zero"], ["run", "-"],
             ["batch", BASE, BASE]):
    add("usage: " + " ".join(a.replace(WORK, "W") for a in args), args, codes={1, 2})
# 4. Readers: hostile data files and fit files.
datas = {"empty": b"", "binary": bytes(range(256)) * 64, "nul_header": b"t,x_1\0,v_1\n",
         "long_line": b"t," + b"9" * (2 << 20) + b"\n", "only_header": b"t,x_1,v_1,uh_1\n",
         "nan": b"t,x_1,v_1,uh_1\n0,nan,0,0\n", "bad_utf8": b"t,x_\xff,v_1,uh_1\n0,0,0,0\n",
         "decreasing_t": b"t,x_1,v_1,uh_1\n1,0,0,0\n0,0,0,0\n", "crlf": b"t,x_1,v_1,uh_1\r\n0,0,0,0\r\n",
         "huge_number": b"t,x_1,v_1,uh_1\n0,1e999,0,0\n", "ragged": b"t,x_1,v_1,uh_1\n0,0\n"}
for name, data in datas.items():
    p = write(f"data_{name}.csv", data)
    add(f"ioc data {name}", ["ioc", p, "--scenario", BASE], codes={1, 2})
    fit = write(f"fit_{name}.yaml", data)
    sc = write(f"fit_{name}_sc.yaml", small(f"human: {{model: ioc, fit: {fit}}}\n"))
    add(f"human.fit {name}", ["validate", sc], codes={1, 2})
for ext in ("/etc/shadow", "/dev/zero", "/nonexistent", WORK, "sub/../../x.yaml"):
    sc = write(f"ext_{abs(hash(ext))}.yaml", f"extends: {ext}\nname: e\n")
    add(f"extends: {ext}", ["validate", sc], codes={2})
# 5. Signals in each long phase: SIGINT/SIGTERM after a short while; exit 128+sig (or done).
long_run = write("long.yaml", small("human: {model: ideal, noise: {std: 0.1, seed: 1}}\n",
                                    "long").replace("duration: 0.2", "duration: 3000")
                 .replace("windows: [0.2]", "windows: [3000]")
                 .replace("dt: 0.001}", "dt: 0.001, output_dt: 1}"))
video = write("video.yaml", f"extends: {BASE}\nname: vid\nsim: {{engine: linear, duration: 100000,"
              " dt: 0.001, output_dt: 100000}\nmetrics: {windows: [100000]}\n"
              "video: {width: 64, height: 48}\n")
for sig in (signal.SIGINT, signal.SIGTERM):
    for delay in (0.05, 0.3, 1.0):
        add(f"run long, signal {sig} after {delay}s", ["run", long_run, "-o", out_dir(f"sig{sig}{delay}")],
            codes={128 + sig, 0}, signal_after=(sig, delay))
        add(f"batch long, signal {sig} after {delay}s", ["batch", long_run, "-o", out_dir(f"bsig{sig}{delay}")],
            codes={128 + sig, 0}, signal_after=(sig, delay))
        add(f"render video, signal {sig} after {delay}s",
            ["render", video, "-o", os.path.join(WORK, f"v{sig}{delay}.mp4")],
            codes={128 + sig, 0}, signal_after=(sig, delay))

if "--list" in sys.argv:
    for a in attempts:
        print(a["label"])
    sys.exit(0)


def devices_ok():
    st = os.lstat("/dev/full")
    return stat.S_ISCHR(st.st_mode) and stat.S_ISCHR(os.lstat("/dev/null").st_mode)


passed = failed = 0
for a in attempts:
    with open(VICTIM, "wb") as f:
        f.write(PRECIOUS)
    if a["setup"]:
        a["setup"]()
    t0 = time.monotonic()
    p = subprocess.Popen([BIN] + a["args"], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=ENV, cwd=WORK)
    if a["signal_after"]:
        time.sleep(a["signal_after"][1])
        p.send_signal(a["signal_after"][0])
        t_sig = time.monotonic()
    problems = []
    try:
        out, err = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        problems.append("hung (20 s)")
    code = p.returncode
    err = err.decode(errors="replace")
    early_signal = a["signal_after"] and code == -a["signal_after"][0]
    if code < 0 and not early_signal:  # the signal's default action before the handlers are set
        problems.append(f"killed by signal {-code}")
    elif a["codes"] is not None and code not in a["codes"] and not early_signal:
        problems.append(f"exit {code}, expected one of {sorted(a['codes'])}")
    elif a["codes"] is None and code not in (0, 1, 2):
        problems.append(f"exit {code}")
    if code not in (0, None) and code > 0 and code < 128 and "error:" not in err:
        problems.append("a failure without `error:` on stderr: " + err[:200].replace("\n", " | "))
    if a["signal_after"] and code == 128 + a["signal_after"][0] and time.monotonic() - t_sig > 2.0:
        problems.append(f"stopped {time.monotonic() - t_sig:.2f} s after the signal")
    with open(VICTIM, "rb") as f:
        if f.read() != PRECIOUS:
            problems.append("the victim file changed")
    if not os.path.islink(VICTIM) and not devices_ok():
        problems.append("a device node was replaced")
    if problems:
        failed += 1
        print(f"FAIL {a['label']}: {'; '.join(problems)}")
    else:
        passed += 1
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
