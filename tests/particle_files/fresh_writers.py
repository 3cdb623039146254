#!/usr/bin/python3
"""The writers of the installed VTK, meshio and h5py, run now: make_fixtures.py writes the fixture
set afresh into WORK_DIR, and `mfverify eval` on each file gives the output of the same particles
as CSV, bit for bit (meshio's ASCII, which prints 12 digits, is left out), so that a newer writer
that changes its encoding is caught, not only the committed files.

    fresh_writers.py MFVERIFY SOURCE_DIR WORK_DIR

Exit 0 when every file agrees, 1 otherwise, 77 (skipped) without python3-vtk9, meshio or h5py.
"""
import os
import shutil
import subprocess
import sys

try:
    import h5py  # noqa: F401
    import meshio  # noqa: F401
    import vtk  # noqa: F401
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

mfverify, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(work, ignore_errors=True)
subprocess.run([sys.executable, os.path.join(source, "tests", "particle_files", "make_fixtures.py"), work], check=True)
groups = {"h5py-pysph.h5": "/particles/fluid/arrays", "h5part-float32.h5": "/Step#0"}


def evaluate(path, h):
    r = subprocess.run([mfverify, "eval", "--particles", path, "--h5-group", groups.get(os.path.basename(path), "/"),
                        "--scheme", "rsph2", "--kernel", "quintic", "--h", h], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


reference = {k: evaluate(os.path.join(work, csv), h) for k, (csv, h) in
             {"2d": ("particles.csv", "0.3"), "3d": ("particles3d.csv", "0.6"), "f32": ("particles-f32.csv", "0.3")}.items()}
failures = 0
files = sorted(f for f in os.listdir(work) if f.endswith((".vtu", ".vtp", ".h5")) and "meshio-2d-ascii" not in f)
for f in files:
    key = "3d" if "-3d-" in f else "f32" if "float32" in f else "2d"
    got = evaluate(os.path.join(work, f), "0.6" if key == "3d" else "0.3")
    ok = got[0] == 0 and got == reference[key]
    failures += not ok
    print(("ok   " if ok else "FAIL ") + f)
print(f"{len(files)} files, {failures} failure(s)")
sys.exit(1 if failures or len(files) < 30 else 0)
