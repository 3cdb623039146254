#!/usr/bin/env python3
"""PySPH's CSPM-type gradient next to MFVerify's cspm (groundwork for issue 8, not yet its benchmark).

Runs PySPH's GradientCorrection (Bonet & Lok 1999) with its `tol` threshold disabled, which makes
the corrected gradient sum_j V_j (f_j - f_i) L_i grad W_ij the CSPM gradient, on an N x N lattice
with h = 1.3 dx and the cubic spline, and prints
  - PySPH's rate (particles per second, neighbour search included, median of 3, one thread);
  - the largest difference from `mfverify eval --scheme cspm` on the same particles (--compare M:
    an M x M lattice, since eval writes every particle as text).
Needs python3-pysph (apt-get install --no-install-recommends python3-pysph: 35 packages).
Usage: bench/pysph_cspm.py [N=1000] [--compare M=40] [--mfverify build/verify/mfverify]
Measured 2026-12-15 (2 cores, under load): N = 200: 0.72 M particles/s; M = 40: agreement 1.6e-15
relative to max |grad f|.
"""
import argparse
import os
import subprocess
import tempfile
import time

import numpy as np
from pysph.base.kernels import CubicSpline
from pysph.base.utils import get_particle_array
from pysph.sph.equation import Equation, Group
from pysph.sph.wc.kernel_correction import GradientCorrection, GradientCorrectionPreStep
from pysph.tools.sph_evaluator import SPHEvaluator


class FieldGradient(Equation):
    """sum_j V_j (f_j - f_i) DWIJ, DWIJ as corrected by GradientCorrection before it."""

    def initialize(self, d_idx, d_gx, d_gy):
        d_gx[d_idx] = 0.0
        d_gy[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_f, s_f, s_m, s_rho, d_gx, d_gy, DWIJ):
        V = s_m[s_idx] / s_rho[s_idx]
        df = s_f[s_idx] - d_f[d_idx]
        d_gx[d_idx] += V * df * DWIJ[0]
        d_gy[d_idx] += V * df * DWIJ[1]


def lattice(n):
    dx = 1.0 / n
    x, y = np.mgrid[0:n, 0:n] * dx
    x, y = x.ravel(), y.ravel()
    f = np.sin(2 * x + 0.3) * np.cos(1.5 * y)
    return x, y, f, dx, 1.3 * dx


def evaluator(x, y, f, dx, h):
    pa = get_particle_array(name="fluid", x=x, y=y, h=np.full_like(x, h), m=np.full_like(x, dx * dx),
                            rho=np.ones_like(x), f=f)
    pa.add_property("gx")
    pa.add_property("gy")
    pa.add_property("m_mat", stride=9)
    eqs = [Group(equations=[GradientCorrectionPreStep("fluid", ["fluid"], dim=2)]),
           Group(equations=[GradientCorrection("fluid", ["fluid"], dim=2, tol=1e300),  # always corrected
                            FieldGradient("fluid", ["fluid"])])]
    return pa, SPHEvaluator([pa], eqs, dim=2, kernel=CubicSpline(dim=2))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=1000)
    ap.add_argument("--compare", type=int, default=40)
    ap.add_argument("--mfverify", default=os.path.join(os.path.dirname(__file__), "..", "build", "verify", "mfverify"))
    a = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")

    x, y, f, dx, h = lattice(a.n)
    pa, ev = evaluator(x, y, f, dx, h)
    ev.evaluate()  # compiles (Cython) on first use
    times = []
    for _ in range(3):
        start = time.perf_counter()
        ev.update()  # the neighbour search
        ev.evaluate()
        times.append(time.perf_counter() - start)
    t = sorted(times)[1]
    print(f"pysph: {len(x)} particles, {t:.3f} s per evaluation with neighbour search, {len(x) / t / 1e6:.3f} M particles/s")

    x, y, f, dx, h = lattice(a.compare)
    pa, ev = evaluator(x, y, f, dx, h)
    ev.evaluate()
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "p.csv")
        with open(path, "w") as fh:
            fh.write("x,y,volume,f\n")
            for xi, yi, fi in zip(x, y, f):
                fh.write(f"{xi!r},{yi!r},{dx * dx!r},{fi!r}\n")
        out = subprocess.run([a.mfverify, "eval", "--particles", path, "--scheme", "cspm", "--kernel", "cubic", "--h", repr(h)],
                             check=True, capture_output=True, text=True).stdout.splitlines()
    header = out[0].split(",")
    rows = [r.split(",") for r in out[1:]]
    gx = np.array([float(r[header.index("d_x")]) for r in rows])
    gy = np.array([float(r[header.index("d_y")]) for r in rows])
    diff = max(np.max(np.abs(pa.gx - gx)), np.max(np.abs(pa.gy - gy))) / np.max(np.abs(np.concatenate([gx, gy])))
    print(f"agreement with mfverify cspm on {len(x)} particles: max |difference| / max |grad f| = {diff:.3g}")


if __name__ == "__main__":
    main()
