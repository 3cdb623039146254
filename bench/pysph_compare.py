#!/usr/bin/python3
"""PySPH's CSPM-type gradient and MFVerify's cspm side by side, in one run.

On an N x N lattice (unit square, dx = 1/N, h = 1.3 dx, cubic spline, f = sin(2x + 0.3) cos(1.5y)):
  1. PySPH's GradientCorrection (Bonet & Lok 1999) with its `tol` threshold disabled (tol = 1e300),
     which makes sum_j V_j (f_j - f_i) L_i grad W_ij the CSPM gradient: the rate with the neighbour
     search (update + evaluate) and with cached neighbours (evaluate), one thread, median of 3;
  2. `mfverify bench --particles` on the same particles (PySPH is timed before and after it) (written as CSV with 17 digits): the batch
     cspm in double and in long double, one thread, median of 3, with the search and cached;
  3. the agreement: max |PySPH - mfverify (double)| / max |grad f| over every particle;
  4. the speed ratios with the performance goals (double >= 20x, long double >= 5x, search
     included; docs/performance.md);
  5. the bound: the ratio mfverify's packed cspm (its arithmetic on each particle's neighbours
     only, no candidate selection; `mfverify bench --bound`) would reach with the same search;
  6. the numbering: mfverify's double rate on the same particles numbered x fastest (PySPH's
     lattice is y fastest), and whether the gradient has the same bits (it must).
Needs Debian's python3-pysph (apt-get install --no-install-recommends python3-pysph) and runs with
Debian's /usr/bin/python3 (where that package lives). Usage:
  bench/pysph_compare.py [N=1000] [--mfverify build/verify/mfverify]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before PySPH (and OpenMP) load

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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=1000)
    ap.add_argument("--mfverify", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "verify", "mfverify"))
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()

    n = a.n
    dx = 1.0 / n
    h = 1.3 * dx
    x, y = np.mgrid[0:n, 0:n] * dx
    x, y = x.ravel(), y.ravel()
    f = np.sin(2 * x + 0.3) * np.cos(1.5 * y)
    print(f"particles: {len(x)} ({n} x {n} lattice), h = 1.3 dx, cubic spline, one thread")

    pa = get_particle_array(name="fluid", x=x, y=y, h=np.full_like(x, h), m=np.full_like(x, dx * dx),
                            rho=np.ones_like(x), f=f)
    pa.add_property("gx")
    pa.add_property("gy")
    pa.add_property("m_mat", stride=9)
    eqs = [Group(equations=[GradientCorrectionPreStep("fluid", ["fluid"], dim=2)]),
           Group(equations=[GradientCorrection("fluid", ["fluid"], dim=2, tol=1e300),  # always corrected
                            FieldGradient("fluid", ["fluid"])])]
    ev = SPHEvaluator([pa], eqs, dim=2, kernel=CubicSpline(dim=2))
    ev.evaluate()  # compiles (Cython) on first use
    with_search, cached = [], []

    def time_pysph():
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            ev.update()  # the neighbour search
            t1 = time.perf_counter()
            ev.evaluate()
            t2 = time.perf_counter()
            with_search.append(t2 - t0)
            cached.append(t2 - t1)

    time_pysph()  # PySPH is timed before and after mfverify (the machine drifts); medians of both

    def mfverify(d, name, order, precision, extra=()):
        """`mfverify bench --particles` on the particles in `order`: its result lines parsed
        ({scalar: (with search, cached)} and {scalar: (with search, cached, agreement)} of the
        packed bound) and its double gradient (rows in `order`)."""
        path, values = os.path.join(d, name + ".csv"), os.path.join(d, name + "-grad.csv")
        np.savetxt(path, np.column_stack([x[order], y[order], np.full_like(x, dx * dx), f[order]]), delimiter=",",
                   fmt="%.17g", header="x,y,volume,f", comments="")
        out = subprocess.run([a.mfverify, "bench", "--particles", path, "--h", repr(h), "--precision", precision,
                              "--repeats", str(a.repeats), "--values", values, *extra], check=True, capture_output=True,
                             text=True).stdout
        rates, bounds = {}, {}
        for line in out.splitlines():
            if line.startswith("result: cspm "):
                _, _, scalar, _, search, _, cache = line.split()
                rates[scalar] = (float(search), float(cache))
            elif line.startswith("result: packed "):
                _, _, scalar, _, search, _, cache, _, agree = line.split()
                bounds[scalar] = (float(search), float(cache), float(agree))
        return out, rates, bounds, np.loadtxt(values, delimiter=",", skiprows=1, usecols=(0, 1))

    with tempfile.TemporaryDirectory() as d:
        out, m, bound, g = mfverify(d, "p", np.arange(len(x)), "double,long-double", ("--bound",))
        print(out, end="")
        # The same particles numbered x fastest (PySPH's lattice is numbered y fastest): what the
        # numbering alone costs. MFVerify's results do not depend on the numbering (the same bits,
        # checked here); its grid sorts the particles, but the outputs are written in the caller's
        # order, which for a y-fastest numbering scatters them.
        perm = np.lexsort((x, y))  # y slow, x fast
        _, m2, _, g2 = mfverify(d, "p2", perm, "double")
        renumbered = m2["double"]
        same_bits = np.array_equal(g2, g[perm])
    time_pysph()
    p_search = len(x) / statistics.median(with_search)
    p_cached = len(x) / statistics.median(cached)
    print(f"pysph: {p_search / 1e6:.3f} M particles/s with neighbour search, {p_cached / 1e6:.3f} M cached "
          f"(median of {len(with_search)}, before and after mfverify)")
    diff = max(np.max(np.abs(pa.gx - g[:, 0])), np.max(np.abs(pa.gy - g[:, 1]))) / np.max(np.abs(g))
    print(f"agreement: max |pysph - mfverify double| / max |grad f| = {diff:.3g} over {len(x)} particles")
    for scalar, goal in (("double", 20), ("long-double", 5)):
        s, c = m[scalar]
        ok = "meets" if s / p_search >= goal else "MISSES"
        print(f"ratio {scalar}: {s / p_search:.1f}x pysph with search ({ok} the goal {goal}x), {c / p_cached:.1f}x cached")
    print(f"numbering: the same particles numbered x fastest: {renumbered[0] / p_search:.1f}x pysph with search, "
          f"{renumbered[1] / p_cached:.1f}x cached; gradient {'bit-identical' if same_bits else 'DIFFERENT'} "
          f"to the y-fastest run's (the goal is judged on PySPH's own numbering, above)")
    # The packed cspm: the same arithmetic on neighbours only (no candidate selection), the grid
    # build added; a ratio no candidate selection in the batch loop can exceed on this machine.
    for scalar, goal in (("double", 20), ("long-double", 5)):
        s, c, agree = bound[scalar]
        print(f"bound {scalar}: the packed cspm (neighbours only) + the search would be {s / p_search:.1f}x pysph "
              f"(goal {goal}x), {c / p_cached:.1f}x cached; packed vs batch values: {agree:.2g} of max |grad f|")
    agree_ok = all(b[2] < 1e-12 for b in bound.values())
    return 0 if diff < 1e-12 and agree_ok and same_bits else 1


if __name__ == "__main__":
    sys.exit(main())
