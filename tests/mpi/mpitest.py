"""What the MPI tests share: mpiexec's flags for this machine, expectations that print as they
are met, and the verdict."""
import os
import shutil
import sys

# On fewer cores than ranks Open MPI wants --oversubscribe; as root, --allow-run-as-root.
FLAGS = ["--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
failures = []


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
