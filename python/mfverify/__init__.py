"""MFVerify for Python schemes: check a scheme written in Python in-process, with the same claims,
checks and verdicts as MFVerify's other kinds of scheme (docs/python.md).

    import mfverify

    def cspm(p):                 # p.x (N x d), p.volume, p.side, p.h, p.kernel, p.f, p.outputs, ...
        ...
        return {"value": v, "d_x": gx, "d_y": gy}

    result = mfverify.check(cspm, claims=[0, 1], filter="*/2d-*/cubic/*")
    print(result)                # the console summary of `mfverify run`
    assert result.passed, result.failures

mfverify.testing.assert_consistent(...) is the same for pytest.
"""
import os as _os

from ._mfverify import Comparison, InputError, Result, UnsupportedError, version
from . import _mfverify

__all__ = ["check", "compare", "data_path", "Result", "Comparison", "InputError", "UnsupportedError", "version"]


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


def check(scheme, claims, dimensions=None, suite=None, filter=None, name="python", same_as=None):
    """Runs the checks of a suite on a Python callable, in this process, and returns a Result.

    scheme(p) gets the particles of one evaluation as p.x (N x d float64), p.volume, p.side,
    p.h (a number, or an array with p.h_mode), p.kernel, p.dimension, p.outputs (the names it
    must return), p.f (the field), p.prior (the prior gradient, None unless asked for) and p.what
    (case, kernel and field, for messages). It returns a dict: an array of N float64 or longdouble
    per output name, optionally "status" (ok, singular, ill-conditioned per particle) and "cond".
    claims: the polynomial degree it reproduces per derivative order, e.g. [0, 1] (value exact for
    constants, gradient for linears). dimensions: those it supports (default 1, 2, 3). suite: a
    suite file (default MFVerify's default suite, with the checks its claims imply). filter: glob
    patterns on check ids (e.g. "*/2d-*/cubic/*"). name: its name in ids and reports. same_as: a
    built-in scheme whose values it claims to equal (compared to double's round-off).
    What the callable raises, returns in the wrong shape or dtype, or leaves out is a check error
    naming scheme, case and field with the Python error's last line; KeyboardInterrupt stops the run.
    """
    return _mfverify._check(scheme, [int(c) for c in claims], dimensions,
                            suite if suite is not None else data_path("verify/suites/default.toml"),
                            filter, name, same_as or "")


def compare(base, head, drift=None, policy=None):
    """mfverify compare of two runs (Results or results files): returns (Comparison, text, markdown)."""
    return _mfverify._compare(base, head, policy if policy is not None else data_path("reference/compare.toml"),
                              float(drift) if drift is not None else 0.0)
