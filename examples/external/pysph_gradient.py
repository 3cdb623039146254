#!/usr/bin/python3
"""PySPH's corrected kernel gradient (GradientCorrection, Bonet & Lok 1999) as an MFVerify external scheme.

The subprocess protocol (docs/external.md): mfverify runs

    /usr/bin/python3 pysph_gradient.py [--tol T] --particles IN.csv --out OUT.csv --kernel cubic --h H \
        --dimension D --outputs value,d_x,d_y[,d_z]

and this evaluates, with PySPH's own equations and neighbour search (its CubicSpline, support 2h,
is MFVerify's cubic; m = V, rho = 1):

    value  sum_j V_j f_j W_ij / sum_j V_j W_ij                  (Shepard: reproduces constants)
    d_b    sum_j V_j (f_j - f_i) (L_i grad W_ij)_b              (PySPH's GradientCorrection)

GradientCorrection replaces a pair's kernel gradient by L_i grad W_ij, L_i the inverse of
sum_j V_j grad W_ij (x_j - x_i)^T (GradientCorrectionPreStep), only where that changes its
1-norm by less than `tol` relative (PySPH's default 0.1): near a free boundary, where the
correction is large, it keeps the uncorrected gradient. With the threshold disabled (--tol 1e30)
the sum is the CSPM gradient and reproduces linear fields at every particle; with the default it
does not. Needs Debian's python3-pysph (its /usr/bin/python3); cubic kernel, one h, 2D and 3D.
Exit status 2 with a message on stderr for anything it cannot do.
"""
import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cspm import protocol_arguments  # noqa: E402  (the protocol's arguments, shared with cspm.py)

try:
    from pysph.base.kernels import CubicSpline
    from pysph.base.utils import get_particle_array
    from pysph.sph.equation import Equation, Group
    from pysph.sph.wc.kernel_correction import GradientCorrection, GradientCorrectionPreStep
    from pysph.tools.sph_evaluator import SPHEvaluator
except ImportError as e:  # the protocol's bad-input exit, with the reason
    print(f"pysph_gradient.py: PySPH is not importable ({e}): install Debian's python3-pysph and run /usr/bin/python3",
          file=sys.stderr)
    sys.exit(2)

# PySPH translates its equations' source into Cython: they live at module level.


class ShepardValue(Equation):
    """sum_j V_j f_j W_ij / sum_j V_j W_ij; the neighbours and those on i's side counted."""

    def initialize(self, d_idx, d_num, d_den, d_nnb, d_nsame):
        d_num[d_idx] = 0.0
        d_den[d_idx] = 0.0
        d_nnb[d_idx] = 0.0
        d_nsame[d_idx] = 0.0

    def loop(self, d_idx, s_idx, s_f, s_m, s_rho, d_num, d_den, d_nnb, d_nsame, d_side, s_side, WIJ):
        V = s_m[s_idx] / s_rho[s_idx]
        d_num[d_idx] += V * s_f[s_idx] * WIJ
        d_den[d_idx] += V * WIJ
        if WIJ > 0.0:
            d_nnb[d_idx] += 1.0
            if d_side[d_idx] == s_side[s_idx]:
                d_nsame[d_idx] += 1.0


class FieldGradient(Equation):
    """sum_j V_j (f_j - f_i) DWIJ, DWIJ as GradientCorrection (before it) left it."""

    def initialize(self, d_idx, d_gx, d_gy, d_gz):
        d_gx[d_idx] = 0.0
        d_gy[d_idx] = 0.0
        d_gz[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_f, s_f, s_m, s_rho, d_gx, d_gy, d_gz, DWIJ):
        V = s_m[s_idx] / s_rho[s_idx]
        df = s_f[s_idx] - d_f[d_idx]
        d_gx[d_idx] += V * df * DWIJ[0]
        d_gy[d_idx] += V * df * DWIJ[1]
        d_gz[d_idx] += V * df * DWIJ[2]


def evaluate(args):
    dim = int(args.dimension)
    if args.kernel != "cubic":
        raise ValueError(f"kernel '{args.kernel}': this wrapper uses PySPH's CubicSpline (MFVerify's cubic) only")
    if args.h == "per-particle":
        raise ValueError("--h per-particle: this wrapper gives PySPH one h")
    if dim not in (2, 3):
        raise ValueError(f"dimension {dim}: PySPH's GradientCorrection is used here in 2D and 3D")
    axes = "xyz"[:dim]
    expected = ["value"] + ["d_" + a for a in axes]
    if args.outputs.split(",") != expected:
        raise ValueError(f"outputs {args.outputs} requested; this scheme computes {','.join(expected)}")
    h = float(args.h)
    with open(args.particles) as fh:  # comment lines (provenance) and blank lines are not data
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    data = np.genfromtxt(lines, delimiter=",", names=True, ndmin=1)
    columns = data.dtype.names
    for needed in (*axes, "volume", "f"):
        if needed not in columns:
            raise ValueError(f"{args.particles}: no column '{needed}'")
    n = len(data)
    coords = {a: np.asarray(data[a], dtype=float) for a in axes}
    side = np.asarray(data["side"], dtype=float) if "side" in columns else np.zeros(n)

    pa = get_particle_array(name="fluid", **coords, h=np.full(n, h), m=np.asarray(data["volume"], dtype=float), rho=np.ones(n),
                            f=np.asarray(data["f"], dtype=float))
    for prop in ("gx", "gy", "gz", "num", "den", "nnb", "nsame"):
        pa.add_property(prop)
    pa.add_property("side")
    pa.side[:] = side
    pa.add_property("m_mat", stride=9)
    equations = [Group(equations=[GradientCorrectionPreStep("fluid", ["fluid"], dim=dim), ShepardValue("fluid", ["fluid"])]),
                 Group(equations=[GradientCorrection("fluid", ["fluid"], dim=dim, tol=args.tol), FieldGradient("fluid", ["fluid"])])]
    # PySPH compiles the equations (Cython) into its cache under the home directory.
    SPHEvaluator([pa], equations, dim=dim, kernel=CubicSpline(dim=dim)).evaluate()
    grads = [pa.gx, pa.gy, pa.gz][:dim]
    rows = [",".join(["index"] + expected + ["n_neighbors", "n_same_side", "cond", "status"])]
    for i in range(n):
        if not pa.den[i] > 0:
            rows.append(",".join([str(i)] + [""] * len(expected) + [str(int(pa.nnb[i])), str(int(pa.nsame[i])), "", "singular"]))
            continue
        # The system L_i solves, m_mat = sum_j V_j grad W_ij (x_j - x_i)^T: its 1-norm condition number.
        b = pa.m_mat[9 * i:9 * i + 9].reshape(3, 3)[:dim, :dim]
        try:
            cond = np.linalg.norm(b, 1) * np.linalg.norm(np.linalg.inv(b), 1)
        except np.linalg.LinAlgError:
            cond = float("inf")
        if not np.isfinite(cond):
            rows.append(",".join([str(i)] + [""] * len(expected) + [str(int(pa.nnb[i])), str(int(pa.nsame[i])), "", "singular"]))
            continue
        values = [pa.num[i] / pa.den[i]] + [g[i] for g in grads]
        rows.append(",".join([str(i)] + [repr(float(v)) for v in values] + [str(int(pa.nnb[i])), str(int(pa.nsame[i])),
                                                                             repr(float(cond)), "ok"]))
    return rows


def main():
    args = protocol_arguments(__doc__.splitlines()[0], lambda ap: ap.add_argument(
        "--tol", type=float, default=0.1, help="GradientCorrection's threshold (PySPH's default 0.1; 1e30: always corrected)"))
    try:
        rows = evaluate(args)
    except ValueError as e:
        print(f"pysph_gradient.py: {e}", file=sys.stderr)
        return 2
    with open(args.out, "w") as fh:
        fh.write("\n".join(rows) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
