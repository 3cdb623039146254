#!/usr/bin/python3
"""`mfverify eval` under mpiexec: on 1, 2 and 3 ranks the same output (CSV on standard output, or
the --out file: CSV, .vtu, .h5), the same standard error and exit code as without mpiexec: uniform
and per-particle h, walls, a periodic box, a crack's visibility, a list of targets (fewer than the
ranks: ranks without a share), a lower-order fallback, a Laplacian, double precision; a particle
left without values (exit 3); bad input ends every rank with one message and exit 2.

    mpi_eval.py MPIEXEC MFVERIFY WORK_DIR

Exit 0 when every expectation holds, 1 otherwise.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpitest import expect, finish, fresh_dir, launch  # noqa: E402

mpiexec, mfverify, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
work = fresh_dir(work)


def run(ranks, args):
    """ranks 0: without mpiexec; standard streams as bytes."""
    return launch(mpiexec, mfverify, ranks, args, work, text=False, timeout=300)


def mfverify_lines(stderr):
    return [l for l in stderr.decode().splitlines() if not l.startswith("-") and "mpiexec" not in l and l.strip() and
            not l.startswith(("  Process name", "  Exit code", "Primary job", "a non-zero", "the job to be"))]


for args in [["lattice", "--dim", "2", "--count", "30", "--dx", "0.05", "--perturb", "0.01", "--field", "x^2*y+3*x", "--out", "p2.csv"],
             ["lattice", "--dim", "2", "--count", "12", "--dx", "0.1", "--perturb", "0.03", "--seed", "5", "--field", "x^2*y+3*x", "--out", "p2s.csv"],
             ["lattice", "--dim", "3", "--count", "12", "--dx", "0.1", "--perturb", "0.02", "--walls", "3", "--h-over-spacing", "1.5",
              "--field", "x*y*z+1", "--out", "p3w.csv"],
             ["lattice", "--dim", "2", "--count", "20", "--dx", "0.05", "--field", "x*y", "--out", "p2p.csv"]]:
    subprocess.run([mfverify, "generate", *args], check=True, cwd=work)
with open(os.path.join(work, "crack.toml"), "w") as f:
    f.write('type = "crack"\npoints = [[0.2, 0.3], [0.9, 0.3]]\n')

CASES = {
    "rsph2": ["--particles", "p2.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.08"],
    "fallback": ["--particles", "p2s.csv", "--scheme", "rsph3", "--kernel", "quintic", "--h", "0.1", "--fallback", "lower-order"],
    "singular": ["--particles", "p2s.csv", "--scheme", "rsph3", "--kernel", "quintic", "--h", "0.1"],
    "double": ["--particles", "p2.csv", "--scheme", "rsph3", "--kernel", "quintic", "--h", "0.06", "--precision", "double"],
    "laplacian-targets": ["--particles", "p2.csv", "--scheme", "morris", "--operator", "laplacian", "--kernel", "cubic", "--h", "0.08",
                          "--targets", "100,5"],
    "walls-per-particle-h": ["--particles", "p3w.csv", "--scheme", "cspm", "--kernel", "wendland-c2", "--h", "per-particle", "--h-mode", "mean"],
    "periodic": ["--particles", "p2p.csv", "--scheme", "rsph1", "--kernel", "cubic", "--h", "0.07", "--periodic", "x=-0.025:0.975,y=-0.025:0.975"],
    "crack": ["--particles", "p2.csv", "--scheme", "rdsph2", "--kernel", "cubic", "--h", "0.08", "--interface", "crack.toml", "--override-sides"],
    "vtu": ["--particles", "p2.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.08", "--out", "OUT.vtu"],
    "h5": ["--particles", "p2.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.08", "--out", "OUT.h5"],
}
EXIT = {"singular": 3}
for name, args in CASES.items():
    got = {}
    for p in (0, 1, 2, 3):
        out = [a.replace("OUT", f"{name}-{p}") for a in args]
        r = run(p, ["eval", *out])
        file = next((a for a in out if a.startswith(f"{name}-{p}.")), None)
        body = open(os.path.join(work, file), "rb").read() if file and os.path.exists(os.path.join(work, file)) else r.stdout
        got[p] = (r.returncode, body, mfverify_lines(r.stderr))
    base = got[0]
    expect(base[0] == EXIT.get(name, 0) and len(base[1]) > 100, f"eval {name} without mpiexec: exit {base[0]}, {len(base[1])} bytes")
    for p in (1, 2, 3):
        expect(got[p][0] == base[0] and got[p][2] == base[2], f"eval {name} on {p} rank(s): exit {got[p][0]} and standard error as without mpiexec")
        expect(got[p][1] == base[1], f"eval {name} on {p} rank(s): the output is byte-identical to the one without mpiexec")

# Bad input: one message, exit 2, on every rank count; a target beyond the set (or a wall) with the
# message of one rank, on every rank before the targets are shared.
for args in (["--targets", "3,999"], ["--targets", "1,2,3,144"]):
    got = [run(p, ["eval", "--particles", "p2s.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.16", *args]) for p in (0, 2, 3)]
    lines = [mfverify_lines(r.stderr) for r in got]
    expect(all(r.returncode == 2 for r in got) and lines[0] == lines[1] == lines[2] and len(lines[0]) == 1 and "does not exist" in lines[0][0],
           f"eval --targets {args[1]} beyond the set: one message, the same on 0, 2 and 3 ranks: {lines}")
for p in (2, 3):
    r = run(p, ["eval", "--particles", "p2.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.08", "--field", "nope"])
    lines = mfverify_lines(r.stderr)
    expect(r.returncode == 2 and len(lines) == 1 and "nope" in lines[0], f"eval with a missing field column on {p} ranks: exit {r.returncode}, {lines}")
    r = run(p, ["eval", "--particles", "no-such.csv", "--scheme", "rsph2", "--kernel", "cubic", "--h", "0.08"])
    lines = mfverify_lines(r.stderr)
    expect(r.returncode == 2 and len(lines) == 1, f"eval of a missing file on {p} ranks: exit {r.returncode}, {lines}")

finish()
