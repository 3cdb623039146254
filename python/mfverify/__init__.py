"""MFVerify for Python schemes: check a scheme written in Python in-process, with the same claims,
checks and verdicts as MFVerify's other kinds of scheme (docs/python.md).

    import mfverify

    def cspm(p):                 # p.x (N x d), p.volume, p.side, p.h, p.kernel, p.f, p.outputs, ...
        ...
        return {"value": v, "d_x": gx, "d_y": gy}

    result = mfverify.check(cspm, claims=[0, 1], filter="*/2d-*/cubic/*")
    print(result)                # the console summary of `mfverify run`
    assert result.passed, result.failures

mfverify.testing.assert_consistent(...) is the same for pytest; mfverify.converge(...) a refinement
study (`mfverify converge`), mfverify.eval(...) `mfverify eval`, mfverify.compare(...) `mfverify compare`.
"""
import os as _os

from ._mfverify import Comparison, InputError, Result, Study, UnsupportedError, version
from . import _mfverify

__all__ = ["check", "compare", "converge", "eval", "data_path", "Result", "Comparison", "Study", "InputError", "UnsupportedError",
           "version"]


def data_path(relative):
    """A file of MFVerify's data (suites, reference/): the source tree's for the build tree's
    package, the installed one's otherwise."""
    here = _os.path.dirname(_os.path.abspath(__file__))
    marker = _os.path.join(here, "_build_tree")
    if _os.path.exists(marker):
        return _os.path.join(open(marker).read().strip(), relative)
    # Installed: PREFIX/lib/python3[.X]/dist-packages/mfverify beside PREFIX/share/mfverify.
    beside = _os.path.normpath(_os.path.join(here, "..", "..", "..", "..", "share", "mfverify"))
    return _os.path.join(beside if _os.path.isdir(beside) else _mfverify.installed_datadir, relative)


def check(scheme, claims, dimensions=None, suite=None, filter=None, name="python", same_as=None, concurrent=False):
    """Runs the checks of a suite on a Python callable, in this process, and returns a Result.

    scheme(p) gets the particles of one evaluation as p.x (N x d float64), p.volume, p.side,
    p.kind (1 for a wall particle, 0 fluid; None without walls), p.h (a number, or an array with p.h_mode), p.kernel, p.dimension, p.outputs (the names it
    must return), p.f (the field), p.prior (the prior gradient, None unless asked for) and p.what
    (case, kernel and field, for messages). It returns a dict: an array of N float64 or longdouble
    per output name, optionally "status" (ok, singular, ill-conditioned per particle) and "cond".
    claims: the polynomial degree it reproduces per derivative order, e.g. [0, 1] (value exact for
    constants, gradient for linears). dimensions: those it supports (default 1, 2, 3). suite: a
    suite file (default MFVerify's default suite, with the checks its claims imply). filter: glob
    patterns on check ids (e.g. "*/2d-*/cubic/*"). name: its name in ids and reports. same_as: a
    built-in scheme whose values it claims to equal (compared to double's round-off). concurrent:
    the callable may be entered by MFVerify's threads at once (numpy code that keeps no state: its
    calls then overlap where numpy releases the GIL); by default every call is made one at a time
    on the calling thread (some extensions, PySPH's among them, crash on other threads).
    What the callable raises, returns in the wrong shape or dtype, or leaves out is a check error
    naming scheme, case and field with the Python error's last line; KeyboardInterrupt stops the run.
    """
    return _mfverify._check(scheme, [int(c) for c in claims], dimensions,
                            suite if suite is not None else data_path("verify/suites/default.toml"),
                            filter, name, same_as or "", bool(concurrent))


def converge(scheme, dim, kernel, field=None, claims=None, operator="derivatives", components=None, count=17, levels=5,
             dx=None, perturb=0.2, seed=17, support_over_dx=3.2, fixed_h=False, grading=1, h_mode=None, periodic=None,
             split_x=None, side_fields=None, band=0.3, name="python", same_as=None, concurrent=False):
    """`mfverify converge` in Python: a refinement study of a scheme on perturbed lattices, returned as
    a Study (passed, checks, levels with their norms per class and output, orders; str() is the
    command's tables and verdicts).

    scheme: a Python callable (as for check, with its claims, e.g. [0, 1]) or the name of a
    built-in scheme. The other arguments are the command's options: field an expression in x, y, z
    ("sin(2*x)*y"), components one per axis for operator divergence or curl, count particles per
    axis at level 0, levels refinements, dx the spacing at level 0 (default 1 / (count - 1)),
    perturb a fraction of dx, seed, support_over_dx, fixed_h, grading, h_mode (per-particle h:
    gather, scatter, mean, average), periodic ("x,y"), split_x with side_fields {0: EXPR, 1: EXPR},
    band the allowed |observed - expected order|. Bad arguments raise mfverify.InputError with the
    command's message.
    """
    spec = _mfverify._ConvergeSpec()
    spec.dim, spec.kernel, spec.op = int(dim), kernel, operator
    spec.field = field or ""
    spec.component = [str(c) for c in components] if components is not None else []
    spec.count, spec.levels, spec.perturb, spec.seed = int(count), int(levels), float(perturb), int(seed)
    spec.dx = "" if dx is None else repr(float(dx))
    spec.support_over_dx, spec.fixed_h, spec.grading, spec.band = float(support_over_dx), bool(fixed_h), float(grading), float(band)
    spec.h_mode = h_mode or ""
    spec.periodic = periodic or ""
    spec.split_x = "" if split_x is None else repr(float(split_x))
    spec.side_field = [f"{k}={v}" for k, v in (side_fields or {}).items()]
    return _mfverify._converge(scheme, [int(c) for c in claims] if claims is not None else [], spec, name, same_as or "",
                               bool(concurrent))


def eval(particles, scheme, kernel, h, operator="derivatives", field="f", h_mode=None, targets=None, interface=None,
         override_sides=False, periodic=None, fallback=None, cond_max=None, precision="long-double", h5_group="/"):
    """`mfverify eval` in Python: the scheme's values and diagnostics at the targets, as a dict of
    arrays: index, the value columns (numpy.longdouble, float64 with precision "double"; NaN where
    the CSV has an empty cell),
    n_neighbors, n_same_side, cond, status (and fallback with a fallback chain); the same numbers
    as the command's output to the last digit.

    particles: a particle file (CSV, VTK XML .vtu / .vtp, or HDF5 .h5 with its group h5_group;
    docs/formats.md) or a dict of arrays: "x" (N x d, or N in 1D), "volume", optionally "side",
    "h", "kind" (0 fluid, 1 wall), and the field columns. The
    other arguments are the command's options: h a number or "per-particle", h_mode, operator
    (derivatives, gradient, laplacian, divergence, curl), field (a name, or a list of the
    components), targets (indices), interface (a file), periodic ("x=0:1,y=0:1"), fallback
    ("lower-order"), cond_max, precision ("long-double" or "double", for the built-ins).
    Bad input raises mfverify.InputError with the command's message.
    """
    spec = _mfverify._EvalSpec()
    spec.source = str(particles) if not isinstance(particles, dict) else "particles"
    spec.scheme, spec.kernel, spec.h = scheme, kernel, h if isinstance(h, str) else repr(float(h))
    spec.h_mode = h_mode or ""
    spec.op = operator
    spec.field = field if isinstance(field, str) else ",".join(field)
    spec.targets = "all" if targets is None else ",".join(str(int(t)) for t in targets)
    spec.interface = interface or ""
    spec.override_sides = bool(override_sides)
    spec.periodic = periodic or ""
    spec.fallback = fallback or "none"
    spec.cond_max = "" if cond_max is None else repr(float(cond_max))
    return _mfverify._eval(particles, spec, precision, h5_group)


def compare(base, head, drift=None, policy=None):
    """mfverify compare of two runs (Results or results files): returns (Comparison, text, markdown)."""
    return _mfverify._compare(base, head, policy if policy is not None else data_path("reference/compare.toml"),
                              float(drift) if drift is not None else 0.0)
