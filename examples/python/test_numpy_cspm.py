"""pytest: a numpy CSPM passes MFVerify's checks of its claims, its broken variant does not.

    PYTHONPATH=build/python python3 -m pytest examples/python
"""
import os
import sys

import pytest

import mfverify
import mfverify.testing

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from numpy_cspm import cspm  # noqa: E402

CASES = "*/2d-perturbed/cubic/*"  # a perturbed lattice with an interface: interior, boundary, corner


def test_cspm_reproduces_its_claims():
    result = mfverify.testing.assert_consistent(cspm, claims=[0, 1], filter=CASES, same_as="cspm", name="numpy-cspm")
    assert result.counts["pass"] > 0


def test_without_the_correction_the_gradient_fails():
    with pytest.raises(AssertionError, match=r"numpy-sph-grad 2D 2d-perturbed cubic boundary d_x"):
        mfverify.testing.assert_consistent(lambda p: cspm(p, correct=False), claims=[0, 1], filter=CASES, name="numpy-sph-grad")
