#!/usr/bin/python3
"""The files solvers write, through the command line: the same particles as CSV, VTU (VTK's and
meshio's writers, binary and zlib), VTP and HDF5 (PySPH's layout, written by h5py) give
bit-identical output of `mfverify eval`; `eval --out X.vtu` opens in meshio with every column and
`--out X.h5` in h5py, with the CSV's values; a suite case reads a .vtu and an .h5 file; damaged
VTU and HDF5 files exit 2 naming the file and write nothing.

    particle_files_cli.py MFVERIFY SOURCE_DIR WORK_DIR

Exit 0 when every expectation holds, 1 otherwise, 77 (skipped) without numpy, meshio or h5py.
"""
import csv
import os
import shutil
import subprocess
import sys

try:
    import h5py
    import meshio
    import numpy as np
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

mfverify, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
data = os.path.join(source, "tests", "particle_files", "data")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([mfverify, *args], capture_output=True, text=True, cwd=work)


EVAL = ["--scheme", "rsph2", "--kernel", "quintic", "--h", "0.3"]
reference = run("eval", "--particles", os.path.join(data, "particles.csv"), *EVAL)
expect(reference.returncode == 0 and reference.stdout.count("\n") == 21, "eval on the CSV: 20 particles")
for name, group in [("vtk-2d-binary.vtu", "/"), ("vtk-2d-binary-zlib.vtu", "/"), ("vtk-2d-appended-raw.vtu", "/"),
                    ("vtk-2d-appended-base64-zlib.vtu", "/"), ("vtk-2d-binary.vtp", "/"), ("meshio-2d-binary.vtu", "/"),
                    ("meshio-2d-zlib.vtu", "/"), ("h5py-pysph.h5", "/particles/fluid/arrays")]:
    r = run("eval", "--particles", os.path.join(data, name), "--h5-group", group, *EVAL)
    expect(r.returncode == 0 and r.stdout == reference.stdout, f"eval on {name}: the CSV's output, bit for bit")

# --out X.vtu / X.h5: every column, the CSV's values (double in VTK, the long double itself in HDF5).
rows = list(csv.DictReader(reference.stdout.splitlines()))
columns = list(rows[0])
for out in ("out.vtu", "out.h5"):
    r = run("eval", "--particles", os.path.join(data, "particles.csv"), *EVAL, "--out", out)
    expect(r.returncode == 0 and r.stdout == "" and os.path.exists(os.path.join(work, out)), f"eval --out {out}")
mesh = meshio.read(os.path.join(work, "out.vtu"))
expect(sorted(mesh.point_data) == sorted(columns), f"meshio reads out.vtu with every column: {sorted(mesh.point_data)}")
status = {"ok": 0, "ill-conditioned": 1, "singular": 2}
same = all(np.array_equal(mesh.point_data[c],
                          np.array([status[r[c]] if c == "status" else np.longdouble(r[c]) for r in rows]).astype(np.float64))
           for c in columns if c != "cond")  # (cond is printed with 6 digits)
expect(same, "out.vtu: each column the CSV's values, rounded to double")
x = np.array([[float(v) for v in line.split(",")[:2]] for line in open(os.path.join(data, "particles.csv")).read().splitlines()[1:]])
expect(np.array_equal(mesh.points[:, :2], x) and not mesh.points[:, 2].any(), "out.vtu: the particles' positions as points")
with h5py.File(os.path.join(work, "out.h5")) as h:
    expect(sorted(h) == sorted(columns + ["x", "y"]), f"h5py reads out.h5 with every column: {sorted(h)}")
    exact = all(np.array_equal(h[c][:], np.array([status[r[c]] if c == "status" else np.longdouble(r[c]) for r in rows]))
                for c in columns if c != "cond")  # (cond is printed with 6 digits)
    expect(exact and h["value"].dtype == np.longdouble, "out.h5: each column the CSV's long double values, exactly")

# A suite whose cases are a .vtu and an .h5 file.
suite = os.path.join(work, "files.toml")
with open(suite, "w") as f:
    f.write(f"""name = "files"
tolerances = "{os.path.join(source, 'reference', 'tolerances.toml')}"
[[case]]
name = "from-vtu"
file = "{os.path.join(data, 'vtk-2d-binary-zlib.vtu')}"
kernels = ["quintic"]
h = 0.3
[[case]]
name = "from-h5"
file = "{os.path.join(data, 'h5py-pysph.h5')}"
h5_group = "/particles/fluid/arrays"
kernels = ["quintic"]
h = 0.3
[[scheme]]
name = "rsph2"
[[check]]
type = "reproduction"
""")
r = run("run", suite, "--json", "files.json", "--quiet")
expect(r.returncode == 0 and "RESULT: PASS" in r.stdout, "a suite of a .vtu and an .h5 case passes: " + (r.stdout + r.stderr).strip()[-300:])

# run --vtk DIR: a map per failing reproduction check, none for passing ones. CSPM claiming linears
# for its value (Shepard's: constants only) fails the value at degree 1 where the particle was
# evaluated; the map's worst ratio is above 1 exactly there.
cspm = ["--external", "python3 " + os.path.join(source, "examples", "external", "cspm.py"), "--name", "my-cspm",
        "--filter", "reproduction/2d-perturbed/cubic/*", "--quiet"]
r = run("run", *cspm, "--claims", "1,1", "--vtk", "maps")
maps = sorted(os.listdir(os.path.join(work, "maps"))) if os.path.isdir(os.path.join(work, "maps")) else []
expect(r.returncode == 1 and maps == ["reproduction_2d-perturbed_cubic_my-cspm.vtu"], f"run --vtk: one map of the failing check: {maps}")
if maps:
    m = meshio.read(os.path.join(work, "maps", maps[0])).point_data
    evaluated = m["evaluated"] == 1
    expect({"class", "evaluated", "achieved_value", "ratio_value", "achieved_d_x", "ratio_d_x"} <= set(m), "the map's columns")
    expect(np.array_equal(m["achieved_value"][evaluated] == 0, m["ratio_value"][evaluated] > 1) and (m["achieved_value"][evaluated] == 0).any(),
           "the map: the value reproduces degree 0 where its ratio exceeds 1, and only there")
    # (At the interface, class 4, a scheme that is not piecewise meets the other side's zero field:
    # its d_x fails even constants there, -1, which the check does not claim.)
    interface = m["class"] == 4
    expect(evaluated.all() and (m["achieved_d_x"][~interface] == 1).all() and (m["achieved_d_x"][interface] == -1).all(),
           "the map: d_x reproduces linears at every particle off the interface, not constants on it")
r = run("run", *cspm, "--claims", "0,1", "--vtk", "maps-pass")
expect(r.returncode == 0 and os.listdir(os.path.join(work, "maps-pass")) == [], "run --vtk on a passing run: no map")

# Damaged files: exit 2, the file named, nothing written.
good_vtu = open(os.path.join(data, "vtk-2d-appended-raw-zlib.vtu"), "rb").read()
good_h5 = open(os.path.join(data, "h5py-pysph.h5"), "rb").read()
damaged = {"cut.vtu": good_vtu[: len(good_vtu) * 2 // 3], "garbled.vtu": good_vtu.replace(b"Float64", b"Float65", 1),
           "cut.h5": good_h5[: len(good_h5) // 3], "noise.h5": b"\x89HDF\r\n\x1a\n" + bytes(range(256)) * 8}
for name, content in damaged.items():
    path = os.path.join(work, "damaged", name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, "wb").write(content)
    out = os.path.join(work, "damaged", "out.csv")
    r = run("eval", "--particles", path, "--h5-group", "/particles/fluid/arrays", *EVAL, "--out", out)
    expect(r.returncode == 2 and r.stderr.startswith(f"mfverify: error: {path}: ") and not os.path.exists(out),
           f"damaged {name}: exit 2 naming the file ({r.stderr.strip()[:140]})")

print(f"{len(failures)} failure(s)" if failures else "all expectations hold")
sys.exit(1 if failures else 0)
