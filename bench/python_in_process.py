#!/usr/bin/python3
"""The default suite on one CSPM three ways, side by side in one run: in-process through the
Python module (examples/python/numpy_cspm.py), the same numpy code through the subprocess
protocol (examples/python/numpy_cspm_external.py), and compiled C++ (the example plugin
examples/plugin/cspm_plugin.cpp, double) on the same check ids' patterns (the in-process run's
checks that ran); and in-process with concurrent=True (the runner's threads call it at once).
Then the same split in two, side by side with the plugin: without the moment checks, and the
moment checks alone (one call per neighbour of each sampled particle, on its stencil).

    PYTHONPATH=build/python bench/python_in_process.py build
Prints per route the checks, their statuses and the wall time, and the ratios.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
import mfverify  # noqa: E402
from numpy_cspm import cspm  # noqa: E402

MFVERIFY = os.path.join(BUILD, "verify", "mfverify")
PLUGIN = os.path.join(BUILD, "tests", "plugins", "libcspm_plugin.so")


def counts(checks):
    c = {"pass": 0, "fail": 0, "error": 0, "skipped": 0}
    for x in checks:
        c[x["status"]] += 1
    return c


def run_cli(args, tmp):
    out = os.path.join(tmp, "r.json")
    start = time.perf_counter()
    subprocess.run([MFVERIFY, "run", *args, "--json", out, "--quiet"], check=False, stdout=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    return json.load(open(out))["checks"], seconds


def main():
    rows = []
    start = time.perf_counter()
    r = mfverify.check(cspm, claims=[0, 1], same_as="cspm", name="numpy-cspm")
    rows.append(("in-process (numpy, mfverify.check)", r.checks, time.perf_counter() - start))
    start = time.perf_counter()
    rc = mfverify.check(cspm, claims=[0, 1], same_as="cspm", name="numpy-cspm", concurrent=True)
    concurrent = ("in-process, concurrent=True", rc.checks, time.perf_counter() - start)
    patterns = sorted({"/".join([p[0]] + ["*"] * (len(p) - 1)) for p in (c["id"].split("/") for c in r.checks if c["status"] != "skipped")})
    with tempfile.TemporaryDirectory() as tmp:
        filters = [a for p in patterns for a in ("--filter", p)]
        checks, seconds = run_cli(["--plugin", PLUGIN, *filters], tmp)
        rows.append(("C++ plugin (examples/plugin/cspm_plugin.cpp)", checks, seconds))
        checks, seconds = run_cli(["--external", "/usr/bin/python3 " + os.path.join(ROOT, "examples/python/numpy_cspm_external.py"),
                                   "--name", "numpy-cspm", "--claims", "0,1", "--same-as", "cspm"], tmp)
        rows.append(("subprocess (numpy, the protocol)", checks, seconds))
        split = []
        for label, chosen in (("without the moment checks", [p for p in patterns if not p.startswith("moments/")]),
                              ("the moment checks alone", [p for p in patterns if p.startswith("moments/")])):
            start = time.perf_counter()
            mine = mfverify.check(cspm, claims=[0, 1], same_as="cspm", name="numpy-cspm", filter=chosen)
            t_in = time.perf_counter() - start
            theirs, t_cpp = run_cli(["--plugin", PLUGIN, *[a for p in chosen for a in ("--filter", p)]], tmp)
            split.append((label, counts(mine.checks)["pass"], t_in, counts(theirs)["pass"], t_cpp))
    rows.append(concurrent)
    base = rows[1][2]
    print(f"{'route':48} {'checks':>7} {'pass':>6} {'fail':>5} {'error':>5} {'skipped':>7} {'seconds':>8} {'/ C++':>7}")
    for name, checks, seconds in rows:
        c = counts(checks)
        print(f"{name:48} {len(checks):7} {c['pass']:6} {c['fail']:5} {c['error']:5} {c['skipped']:7} {seconds:8.2f} {seconds / base:7.1f}")
    print(f"in-process (one call at a time) is {rows[2][2] / rows[0][2]:.1f}x faster than the subprocess protocol on the same scheme")
    for label, n_in, t_in, n_cpp, t_cpp in split:
        print(f"{label}: in-process {n_in} pass in {t_in:.2f} s, C++ plugin {n_cpp} pass in {t_cpp:.2f} s: {t_in / t_cpp:.1f}x")


if __name__ == "__main__":
    main()
