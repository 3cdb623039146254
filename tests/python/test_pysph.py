"""A real peer in-process: PySPH's GradientCorrection wrapped as a Python callable passes the
reproduction and moment checks of claims 0 and 1 with its correction always on (tol = 1e30) and fails
them with PySPH's default tol = 0.1 (the correction skipped near a free boundary). Skipped without python3-pysph.

    PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_pysph.py   (CTest: python_pysph, full tier)
"""
import os
import sys

import pytest

pytest.importorskip("pysph")

import mfverify  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "examples", "python"))
from pysph_callable import gradient_correction  # noqa: E402

CASES = ["*/2d-*/cubic/*", "*/3d-*/cubic/*"]


def test_always_corrected_passes():
    r = mfverify.check(gradient_correction(tol=1e30), claims=[0, 1], dimensions=[2, 3], filter=CASES, name="pysph")
    assert r.passed, [f["message"] for f in r.failures][:5]
    assert r.counts["pass"] > 50
    assert len([c for c in r.checks if c["type"] == "moments" and c["status"] == "pass"]) > 20  # its probed weights


def test_pysph_default_threshold_fails_at_the_boundary():
    r = mfverify.check(gradient_correction(tol=0.1), claims=[0, 1], dimensions=[2, 3], filter=CASES, name="pysph")
    assert not r.passed
    failing = {(f["class"], f["derivative"]) for f in r.failures if f["type"] == "reproduction"}
    assert ("boundary", "d_x") in failing and ("corner", "d_y") in failing, sorted(failing)
    assert all(f["status"] == "fail" for f in r.failures)  # failures of the claims, not errors of the call
    assert any(f["type"] == "moments" for f in r.failures)  # the weights it uses there miss the first moments
