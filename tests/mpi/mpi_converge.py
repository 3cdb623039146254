#!/usr/bin/python3
"""Convergence studies under mpiexec: the same study on 1, 2 and 3 ranks (and 1 and 2 threads per
rank) writes the same `converge --json` file but for its "seconds", and the same verdicts, also
with more ranks than the coarsest level has planes; a halo
narrower than the support is caught (the decomposition's canary); bad input, whether every rank
or one rank meets it, ends every rank with one message and exit 2.

    mpi_converge.py MPIEXEC MFVERIFY WORK_DIR

Exit 0 when every expectation holds, 1 otherwise.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpitest import expect, finish, fresh_dir, launch, without_seconds  # noqa: E402

mpiexec, mfverify, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
work = fresh_dir(work)


def run(ranks, args, threads=1, env=None):
    return launch(mpiexec, mfverify, ranks, args, work, threads, env)


FIELD2 = "sin(2*x + 0.3)*cos(1.5*y) + exp(0.5*x)*y"
FIELD3 = "sin(2*x + 0.3)*cos(1.5*y)*exp(0.4*z) + x*y*z"
STUDIES = {
    "2d-rsph2": ["--dim", "2", "--scheme", "rsph2", "--kernel", "cubic", "--count", "9", "--levels", "3", "--field", FIELD2],
    "3d-cspm": ["--dim", "3", "--scheme", "cspm", "--kernel", "wendland-c2", "--count", "5", "--levels", "2", "--field", FIELD3],
    "1d-sph": ["--dim", "1", "--scheme", "sph", "--kernel", "quintic", "--count", "17", "--levels", "3", "--field", "sin(3*x)"],
    "2d-graded-h": ["--dim", "2", "--scheme", "rsph1", "--kernel", "cubic", "--count", "9", "--levels", "3", "--field", FIELD2,
                    "--grading", "1.05", "--h-mode", "scatter"],
    "2d-periodic-x-divergence": ["--dim", "2", "--scheme", "rsph2", "--kernel", "quintic", "--count", "12", "--levels", "2",
                                 "--periodic", "x", "--operator", "divergence",
                                 "--component", "sin(6.283185307179586*x)*y", "--component", "cos(6.283185307179586*x)+y*y"],
    "2d-interface": ["--dim", "2", "--scheme", "rsph1", "--kernel", "cubic", "--count", "9", "--levels", "3", "--split-x", "0.52",
                     "--side-field", "0=x+y*y", "--side-field", "1=2*x-y"],
}

for name, args in STUDIES.items():
    outputs = {}
    for ranks, threads in [(1, 1), (2, 1), (3, 1), (2, 2)]:
        f = f"{name}-{ranks}x{threads}.json"
        r = run(ranks, ["converge", *args, "--quiet", "--json", f], threads)
        expect(r.returncode in (0, 1) and os.path.exists(os.path.join(work, f)),
               f"{name} on {ranks} rank(s) x {threads} thread(s) ran (exit {r.returncode}) {r.stderr.strip()[-300:]}")
        if os.path.exists(os.path.join(work, f)):
            outputs[(ranks, threads)] = (without_seconds(os.path.join(work, f)), r.returncode, r.stdout.count("PASS"), r.stdout.count("FAIL"))
    if (1, 1) in outputs:
        base = outputs[(1, 1)]
        for key, got in outputs.items():
            if key == (1, 1):
                continue
            expect(got[0] == base[0], f"{name}: the JSON of {key[0]} rank(s) x {key[1]} thread(s) equals that of 1 rank but for seconds")
            expect(got[1:] == base[1:], f"{name}: exit code and PASS/FAIL counts of {key[0]} rank(s) equal those of 1 rank {got[1:]} {base[1:]}")
        expect(base[0]["levels"][-1]["particles"] > 0 and base[2] > 0, f"{name}: the study judged something ({base[2]} PASS)")

# More ranks than the coarsest level has planes: ranks without a plane take part with nothing.
FEW = {
    "2d-rsph2-5-planes": (7, ["--dim", "2", "--scheme", "rsph2", "--kernel", "cubic", "--count", "5", "--levels", "3", "--field", FIELD2]),
    "2d-graded-h-5-planes": (6, ["--dim", "2", "--scheme", "rsph1", "--kernel", "cubic", "--count", "5", "--levels", "3", "--field", FIELD2,
                                 "--grading", "1.05", "--h-mode", "scatter"]),
}
for name, (ranks, args) in FEW.items():
    got = {}
    for p in (1, ranks):
        f = f"{name}-{p}.json"
        r = run(p, ["converge", *args, "--quiet", "--json", f])
        expect(r.returncode in (0, 1) and os.path.exists(os.path.join(work, f)), f"{name} on {p} rank(s) ran (exit {r.returncode}) {r.stderr.strip()[-300:]}")
        if os.path.exists(os.path.join(work, f)):
            got[p] = without_seconds(os.path.join(work, f))
    expect(len(got) == 2 and got[1] == got[ranks], f"{name}: the JSON of {ranks} ranks (some without a plane at level 0) equals that of 1 rank")

# The canary: the halo narrowed to half the support radius must not pass unnoticed.
r = run(2, ["converge", *STUDIES["2d-rsph2"], "--quiet"], env={"MFV_TEST_HALO_SCALE": "0.5"})
expect(r.returncode == 2 and "narrower than the support radius" in r.stderr, f"a halo of half the support is caught: exit {r.returncode}, {r.stderr.strip()[:300]}")

# Bad input every rank meets: one message, exit 2.
r = run(3, ["converge", "--dim", "2", "--scheme", "rsph2", "--kernel", "cubic", "--count", "9", "--levels", "2", "--field", "sin(x"])
lines = [l for l in r.stderr.splitlines() if l.startswith("mfverify")]
expect(r.returncode == 2 and len(lines) == 1, f"a malformed field on 3 ranks: exit {r.returncode}, mfverify lines {lines}")

# Bad input one rank meets: a field periodic in x but in its top row (x y^64 is below 1e-12 of the
# field below y = 0.6), so that only the top rank of 3 finds its images wrong.
r = run(3, ["converge", "--dim", "2", "--scheme", "rsph2", "--kernel", "quintic", "--count", "12", "--levels", "2", "--periodic", "x",
            "--field", "sin(6.283185307179586*x) + x*y^64", "--quiet"])
lines = [l for l in r.stderr.splitlines() if l.startswith("mfverify")]
expect(r.returncode == 2 and len(lines) == 1 and "not periodic" in lines[0] and "(rank 2)" in lines[0],
       f"a field only the top rank finds not periodic: exit {r.returncode}, mfverify lines {lines}")
r = run(1, ["converge", "--dim", "2", "--scheme", "rsph2", "--kernel", "quintic", "--count", "12", "--levels", "2", "--periodic", "x",
            "--field", "sin(6.283185307179586*x) + x*y^64", "--quiet"])
expect(r.returncode == 2 and "not periodic" in r.stderr, f"... and the same study on 1 rank fails alike: exit {r.returncode}")

# What is not decomposed says so, on every rank alike.
r = run(2, ["converge", *STUDIES["2d-rsph2"], "--periodic", "y", "--quiet"])
expect(r.returncode == 2 and "must not be periodic" in r.stderr, f"periodic along the decomposed axis is refused: exit {r.returncode}")
r = run(2, ["eval", "--help"])
expect(r.returncode == 0, "help works under mpiexec")
r = run(2, ["kernels"])
expect(r.returncode == 2 and "runs on one rank only" in r.stderr, f"a command that is not distributed refuses: exit {r.returncode}")

finish()
