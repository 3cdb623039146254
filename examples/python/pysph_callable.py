"""PySPH's corrected kernel gradient (GradientCorrection) as an in-process scheme for
mfverify.check: the equations of examples/external/pysph_gradient.py (Shepard value, the field's
gradient with PySPH's corrected DWIJ) on the call's particles, with PySPH's own neighbour search
and CubicSpline (MFVerify's cubic; m = V, rho = 1). Needs Debian's python3-pysph; cubic kernel,
one h, 2D and 3D.

    scheme = gradient_correction(tol=1e30)     # always corrected: CSPM, reproduces linears
    scheme = gradient_correction(tol=0.1)      # PySPH's default: uncorrected near a free boundary
    mfverify.check(scheme, claims=[0, 1], dimensions=[2, 3], filter=...)
"""
import os
import sys

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "external"))
from pysph_gradient import FieldGradient, ShepardValue  # noqa: E402  (exits with a message without PySPH)
from pysph.base.kernels import CubicSpline  # noqa: E402
from pysph.base.utils import get_particle_array  # noqa: E402
from pysph.sph.equation import Group  # noqa: E402
from pysph.sph.wc.kernel_correction import GradientCorrection, GradientCorrectionPreStep  # noqa: E402
from pysph.tools.sph_evaluator import SPHEvaluator  # noqa: E402


def gradient_correction(tol=0.1):
    def scheme(p):
        d, n = p.dimension, len(p.f)
        if p.kernel != "cubic" or p.h_mode is not None or d not in (2, 3):
            raise ValueError("PySPH's CubicSpline with one h, in 2D and 3D only")
        pa = get_particle_array(name="fluid", **{a: p.x[:, k].copy() for k, a in enumerate("xyz"[:d])}, h=np.full(n, p.h),
                                m=p.volume.copy(), rho=np.ones(n), f=p.f.copy())
        for prop in ("gx", "gy", "gz", "num", "den", "nnb", "nsame", "side"):
            pa.add_property(prop)
        pa.side[:] = p.side
        pa.add_property("m_mat", stride=9)
        equations = [Group(equations=[GradientCorrectionPreStep("fluid", ["fluid"], dim=d), ShepardValue("fluid", ["fluid"])]),
                     Group(equations=[GradientCorrection("fluid", ["fluid"], dim=d, tol=tol), FieldGradient("fluid", ["fluid"])])]
        SPHEvaluator([pa], equations, dim=d, kernel=CubicSpline(dim=d)).evaluate()
        b = pa.m_mat.reshape(n, 3, 3)[:, :d, :d]
        det = np.linalg.det(b)
        ok = (pa.den > 0) & (np.abs(det) > 0)
        cond = np.full(n, np.inf)
        cond[ok] = np.linalg.norm(b[ok], 1, axis=(1, 2)) * np.linalg.norm(np.linalg.inv(b[ok]), 1, axis=(1, 2))
        ok &= np.isfinite(cond)
        out = {"value": np.where(ok, pa.num / np.where(ok, pa.den, 1), 0.0), "cond": cond,
               "status": ["ok" if k else "singular" for k in ok]}
        for a, g in zip("xyz"[:d], (pa.gx, pa.gy, pa.gz)):
            out["d_" + a] = np.array(g, dtype=float)
        return out
    return scheme
