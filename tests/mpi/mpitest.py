"""What the MPI tests share: mfverify under mpiexec with this machine's flags, JSON files compared
but for times, expectations that print as they are met, and the verdict."""
import json
import os
import shutil
import subprocess
import sys

# On fewer cores than ranks Open MPI wants --oversubscribe; as root, --allow-run-as-root.
FLAGS = ["--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
failures = []


def launch(mpiexec, mfverify, ranks, args, cwd, threads=1, env=None, text=True, timeout=600):
    """mfverify ARGS on `ranks` ranks of `threads` threads each; ranks 0: without mpiexec."""
    e = dict(os.environ, OMP_NUM_THREADS=str(threads), **(env or {}))
    cmd = ([mpiexec, *FLAGS, "-n", str(ranks)] if ranks else []) + [mfverify, *args]
    return subprocess.run(cmd, capture_output=True, text=text, cwd=cwd, env=e, timeout=timeout)


def without_seconds(path):
    with open(path) as f:
        j = json.load(f)
    j.pop("seconds")
    return j


def fresh_dir(path):
    path = os.path.abspath(path)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def finish():
    print(f"{len(failures)} failure(s)")
    sys.exit(1 if failures else 0)
