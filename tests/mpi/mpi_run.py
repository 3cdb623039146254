#!/usr/bin/python3
"""Suites under mpiexec: `mfverify run` on 1, 2 and 3 ranks writes the same --json file (but for its
"seconds"), the same summary, exit code and --vtk maps as without mpiexec: the default suite, the
convergence suite (its studies decomposed over the ranks), broken schemes (the mutants' plugin)
that fail, and a suite whose studies cannot all be decomposed (walls, periodic along the last axis:
they run whole, spread over the ranks) with a study whose field only one rank finds not periodic
(an error result on every rank alike, and the run goes on). The halo canary fails a suite run.

    mpi_run.py MPIEXEC MFVERIFY MUTANTS_PLUGIN SOURCE_DIR WORK_DIR

Exit 0 when every expectation holds, 1 otherwise.
"""
import filecmp
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpitest import expect, finish, fresh_dir, launch, without_seconds  # noqa: E402

mpiexec, mfverify, mutants, source, work = sys.argv[1], *(os.path.abspath(a) for a in sys.argv[2:6])
work = fresh_dir(work)


def run(ranks, args, env=None):
    """ranks 0: without mpiexec."""
    return launch(mpiexec, mfverify, ranks, args, work, env=env)


def summary(stdout, maps_dir):
    """The printed summary without its wall time and the name of the maps' directory."""
    return [l.split(" in ")[0] if l.startswith("RESULT") else l.replace(maps_dir, "DIR") for l in stdout.splitlines()]


def same_on_every_rank_count(name, args, counts, expected_exit, maps=False):
    """Runs the suite without mpiexec and on each count of ranks; returns the JSON of the first."""
    got = {}
    for p in [0, *counts]:
        f = f"{name}-{p}.json"
        extra = ["--vtk", f"{name}-maps-{p}"] if maps else []
        r = run(p, ["run", *args, "--json", f, *extra])
        where = "without mpiexec" if p == 0 else f"on {p} rank(s)"
        expect(r.returncode == expected_exit and os.path.exists(os.path.join(work, f)),
               f"{name} {where}: exit {r.returncode} (expected {expected_exit}) {r.stderr.strip()[-300:]}")
        if os.path.exists(os.path.join(work, f)):
            got[p] = (without_seconds(os.path.join(work, f)), summary(r.stdout, f"{name}-maps-{p}"))
    if 0 not in got:
        return None
    for p, (j, text) in got.items():
        if p == 0:
            continue
        expect(j == got[0][0], f"{name}: the --json of {p} rank(s) equals the one without mpiexec but for seconds")
        expect(text == got[0][1], f"{name}: the summary printed on {p} rank(s) equals the one without mpiexec")
        if maps:
            a, b = os.path.join(work, f"{name}-maps-0"), os.path.join(work, f"{name}-maps-{p}")
            names = sorted(os.listdir(a)) if os.path.isdir(a) else []
            same = os.path.isdir(b) and sorted(os.listdir(b)) == names and all(
                filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False) for n in names)
            expect(names and same, f"{name}: the {len(names)} --vtk maps of {p} rank(s) are byte-identical to those without mpiexec")
    return got[0][0]


suites = os.path.join(source, "verify", "suites")
j = same_on_every_rank_count("default", [os.path.join(suites, "default.toml"), "--quiet"], [2, 3], 0)
if j:
    expect(len(j["checks"]) > 10000 and any(c["id"].startswith("canary/") and c["status"] == "pass" for c in j["checks"]),
           f"default: the suite judged its {len(j['checks'])} checks, its canary caught")

j = same_on_every_rank_count("convergence", [os.path.join(suites, "convergence.toml"), "--quiet"], [2, 3], 0)
if j:
    studies = [c for c in j["checks"] if c["type"] == "convergence" and c["status"] == "pass"]
    expect(len(studies) > 50, f"convergence: {len(studies)} convergence checks passed")

# Broken schemes: the suite fails them alike on every rank count, maps included.
j = same_on_every_rank_count("mutants", ["--plugin", mutants, "--filter", "reproduction/2d-*/cubic/*", "--filter", "canary/*", "--quiet"],
                             [2, 3], 1, maps=True)
if j:
    expect(sum(c["status"] == "fail" for c in j["checks"]) > 100, "mutants: the broken schemes fail")

# Studies that run whole (walls; periodic along y, the decomposed axis) beside decomposed ones,
# a study whose field only the top rank of 3 finds not periodic (x y^64 is below 1e-12 of the field
# below y = 0.6).
FIELD = "sin(2*x + 0.3)*cos(1.5*y) + exp(0.5*x)*y"
with open(os.path.join(work, "mixed.toml"), "w") as f:
    f.write(f"""name = "mixed"
tolerances = "{os.path.join(source, 'reference', 'tolerances.toml')}"
[[case]]
name = "plain"
generator = "lattice"
dimension = 2
count = 9
dx = 0.125
perturbation = 0.2
seed = 3
kernels = ["cubic"]
support_over_dx = 3.2
[[case]]
name = "periodic-y"
generator = "lattice"
dimension = 2
count = 12
dx = 0.0833333333333333333
periodic = ["y"]
kernels = ["quintic"]
support_over_dx = 3.2
[[case]]
name = "periodic-x"
generator = "lattice"
dimension = 2
count = 12
dx = 0.0833333333333333333
periodic = ["x"]
kernels = ["quintic"]
support_over_dx = 3.2
[[case]]
name = "walls"
generator = "lattice"
dimension = 2
count = 9
dx = 0.125
walls = 3
kernels = ["cubic"]
support_over_dx = 3.2
[[scheme]]
name = "rsph2"
[[check]]
type = "reproduction"
[[check]]
type = "convergence"
cases = ["plain", "walls"]
levels = 3
field = "{FIELD}"
[[check]]
type = "convergence"
cases = ["periodic-y"]
levels = 2
field = "sin(6.283185307179586*y) + x"
[[check]]
type = "convergence"
cases = ["periodic-x"]
levels = 2
field = "sin(6.283185307179586*x) + x*y^64"
""")
j = same_on_every_rank_count("mixed", ["mixed.toml", "--quiet", "--skipped", "warn"], [1, 2, 3], 2)
if j:
    by_id = {c["id"]: c for c in j["checks"]}
    expect(by_id.get("convergence/periodic-x/quintic/rsph2", {}).get("status") == "error" and
           "not periodic" in by_id["convergence/periodic-x/quintic/rsph2"]["message"],
           "mixed: the field the top rank finds not periodic is an error result of its study")
    expect(any(i.startswith("convergence/walls/") and c["status"] == "pass" for i, c in by_id.items()) and
           any(i.startswith("convergence/periodic-y/") and c["status"] == "pass" for i, c in by_id.items()) and
           any(i.startswith("convergence/plain/") and c["status"] == "pass" for i, c in by_id.items()),
           "mixed: the studies with walls and periodic along y (whole) and the plain one (decomposed) pass")

# The canary of the decomposition: a halo narrowed to half the support fails the run.
r = run(2, ["run", os.path.join(suites, "convergence.toml"), "--filter", "convergence/2d-study/*", "--quiet"],
        env={"MFV_TEST_HALO_SCALE": "0.5"})
expect(r.returncode == 2 and "narrower than the support radius" in r.stderr, f"run: a halo of half the support is caught: exit {r.returncode}, {r.stderr.strip()[:300]}")

# Bad input every rank meets: one message, exit 2.
r = run(3, ["run", os.path.join(work, "no-such-suite.toml")])
lines = [l for l in r.stderr.splitlines() if l.startswith("mfverify")]
expect(r.returncode == 2 and len(lines) == 1, f"run: a missing suite on 3 ranks: exit {r.returncode}, mfverify lines {lines}")

finish()
