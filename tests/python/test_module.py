"""The Python module: a callable gets the checks and verdicts of the subprocess route; what crosses
the boundary wrongly (an exception, a wrong shape, dtype or key, NaN) is a check error naming
scheme, case and field with the Python error's last line; KeyboardInterrupt stops the run.

    PYTHONPATH=build/python python3 -m pytest tests/python   (CTest: python_module)
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import mfverify

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
from numpy_cspm import cspm  # noqa: E402

CASES = "*/2d-perturbed/cubic/*"
MFVERIFY = os.environ.get("MFVERIFY", os.path.join(ROOT, "build", "verify", "mfverify"))


def errors_of(result):
    return [c["message"] for c in result.checks if c["status"] == "error"]


def test_verdicts_equal_the_subprocess_routes():
    inproc = mfverify.check(cspm, claims=[0, 1], filter=CASES, name="my-cspm", same_as="cspm")
    assert inproc.passed, inproc.failures
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sub.json")
        subprocess.run([MFVERIFY, "run", "--external", "python3 " + os.path.join(ROOT, "examples/external/cspm.py"), "--name",
                        "my-cspm", "--claims", "0,1", "--same-as", "cspm", "--filter", CASES, "--json", out, "--quiet"],
                       check=True, stdout=subprocess.DEVNULL)
        sub = {c["id"]: c["status"] for c in json.load(open(out))["checks"]}
        comparison, text, _ = mfverify.compare(out, inproc)
    mine = {c["id"]: c["status"] for c in inproc.checks}
    def without_moments(verdicts):
        return {k: v for k, v in verdicts.items() if not k.startswith("moments/")}
    assert without_moments(mine) == without_moments(sub)
    # The moment check runs in-process (4 classes x value, d_x, d_y) and is skipped by the
    # subprocess route (one call per neighbour).
    assert [v for k, v in sub.items() if k.startswith("moments/")] == ["skipped"]
    assert [v for k, v in mine.items() if k.startswith("moments/")] == ["pass"] * 12
    assert not comparison.worse, text
    assert "RESULT: PASS" in str(inproc)
    assert inproc.counts["fail"] == 0 and inproc.counts["pass"] == len(inproc.checks) - inproc.counts["skipped"]


def test_longdouble_outputs_are_read_exactly():
    def scheme(p):
        out = cspm(p)
        return {k: np.asarray(v, dtype=np.longdouble) for k, v in out.items()}
    assert mfverify.check(scheme, claims=[0, 1], filter=CASES, same_as="cspm").passed


def test_the_moment_check_probes_a_callable():
    """The probed weights of the numpy CSPM give the built-in cspm's achieved degrees; without its
    correction the gradient's weights miss the first moments."""
    moments = "moments/2d-*/cubic/*"
    got = mfverify.check(cspm, claims=[0, 1], filter=moments, name="numpy-cspm")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "builtin.json")
        subprocess.run([MFVERIFY, "run", "--filter", moments.replace("cubic/*", "cubic/cspm/*"), "--json", out, "--quiet"],
                       check=True, stdout=subprocess.DEVNULL)
        builtin = {c["id"]: (c["status"], c["achieved"]) for c in json.load(open(out))["checks"]}
    assert {c["id"].replace("/numpy-cspm/", "/cspm/"): (c["status"], c["achieved"]) for c in got.checks} == builtin
    broken = mfverify.check(lambda p: cspm(p, correct=False), claims=[0, 1], filter=moments, name="broken")
    failed = {(c["class"], c["derivative"]) for c in broken.checks if c["status"] == "fail"}
    assert ("boundary", "d_x") in failed and ("interior-uniform", "d_y") in failed, failed
    assert not [c for c in broken.checks if c["status"] == "error"]


def raiser(p):
    raise ValueError("boom at " + p.what)


@pytest.mark.parametrize("scheme, says", [
    (raiser, r"ValueError: boom at .* \(at .*test_module.py:\d+, in raiser\)"),
    (lambda p: {**cspm(p), "d_x": cspm(p)["d_x"][:-1]}, r"'d_x': shape \(\d+,\), expected \(\d+,\)"),
    (lambda p: {**cspm(p), "d_x": cspm(p)["d_x"].astype(np.float32)}, r"'d_x': dtype float32 \(expected float64 or longdouble\)"),
    (lambda p: {k: v for k, v in cspm(p).items() if k != "d_y"}, r"no output 'd_y' in what it returned \(keys: value, cond, d_x\)"),
    (lambda p: {**cspm(p), "d_x": np.full(len(p.f), np.nan)}, r"output 'd_x' at particle 0: nan is not a finite number \(status ok\)"),
    (lambda p: [1, 2, 3], r"returned <class 'list'>, expected a dict of output name -> array"),
    (lambda p: {**cspm(p), "status": ["fine"] * len(p.f)}, r"'status' at particle 0: 'fine' is not ok, singular or ill-conditioned"),
])
def test_what_crosses_the_boundary_wrongly_is_a_check_error(scheme, says):
    import re
    result = mfverify.check(scheme, claims=[0, 1], filter=CASES, name="bad")
    assert not result.passed
    errors = errors_of(result)
    assert errors, result
    assert all(re.search(r"scheme 'bad' \(.*2d-perturbed.*\): " + says, m) for m in errors), errors[:3]


def test_keyboard_interrupt_stops_the_run():
    calls = []

    def scheme(p):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return cspm(p)
    with pytest.raises(KeyboardInterrupt):
        mfverify.check(scheme, claims=[0, 1], filter="*/2d-*/cubic/*")
    assert len(calls) == 3  # no call after the interrupt
    # ... and the name is free again: the next check runs.
    assert mfverify.check(cspm, claims=[0, 1], filter=CASES, same_as="cspm").passed


def test_bad_arguments_are_input_errors():
    with pytest.raises(mfverify.InputError, match="same_as: 'nosuch' is not a built-in scheme"):
        mfverify.check(cspm, claims=[0, 1], same_as="nosuch")
    with pytest.raises(mfverify.InputError, match="claims: degrees must be -1..3, got 7"):
        mfverify.check(cspm, claims=[0, 7])
    with pytest.raises(mfverify.InputError, match="no check of suite 'default' matches the filter"):
        mfverify.check(cspm, claims=[0, 1], filter="nothing/*")
    with pytest.raises(mfverify.InputError, match="expected a callable"):
        mfverify.check(42, claims=[0, 1])


def read_csv(path):
    import csv
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


@pytest.mark.parametrize("scheme, precision", [("rdsph2", "long-double"), ("cspm", "long-double"), ("rsph2", "double")])
def test_eval_equals_the_command_to_the_last_digit(tmp_path, scheme, precision):
    p, out = tmp_path / "p.csv", tmp_path / "e.csv"
    subprocess.run([MFVERIFY, "generate", "lattice", "--dim", "2", "--count", "8", "--dx", "0.1", "--perturb", "0.02", "--seed", "3",
                    "--split-x", "0.35", "--field", "1 + x*y - 3*y^2", "--out", str(p)], check=True)
    subprocess.run([MFVERIFY, "eval", "--particles", str(p), "--scheme", scheme, "--kernel", "cubic", "--h", "0.13",
                    "--precision", precision, "--out", str(out)], check=True)
    rows = read_csv(out)
    ev = mfverify.eval(str(p), scheme, "cubic", "0.13", precision=precision)
    columns = [c for c in rows[0] if c not in ("index", "n_neighbors", "n_same_side", "cond", "status")]
    assert set(columns) <= set(ev) and len(columns) >= 3
    assert ev["value"].dtype == (np.longdouble if precision == "long-double" else np.float64)
    assert list(ev["index"]) == [int(r["index"]) for r in rows]
    for k, r in enumerate(rows):
        for c in columns:
            # The command prints the shortest text that reads back to the same scalar.
            assert (np.isnan(ev[c][k]) if r[c] == "" else ev[c][k] == ev[c].dtype.type(r[c])), (k, c, r[c], ev[c][k])
        assert ev["status"][k] == r["status"] and ev["n_neighbors"][k] == int(r["n_neighbors"])
    # The same particles as a dict of arrays give the same values.
    table = read_csv(p)
    arrays = {"x": np.array([[np.longdouble(t["x"]), np.longdouble(t["y"])] for t in table]),
              "volume": np.array([np.longdouble(t["volume"]) for t in table]),
              "side": np.array([int(t["side"]) for t in table]),
              "f": np.array([np.longdouble(t["f"]) for t in table])}
    again = mfverify.eval(arrays, scheme, "cubic", "0.13", precision=precision)
    for c in columns:
        assert np.array_equal(again[c], ev[c], equal_nan=True), c


def test_eval_refuses_bad_input_with_the_commands_messages(tmp_path):
    arrays = {"x": np.zeros((3, 2)), "f": np.zeros(3)}
    with pytest.raises(mfverify.InputError, match=r"particles: no 'volume'"):
        mfverify.eval(arrays, "cspm", "cubic", 0.1)
    arrays["volume"] = np.array([1.0, -1.0, 1.0])
    with pytest.raises(mfverify.InputError, match=r"particles: 'volume': particle 1: -1 is not positive"):
        mfverify.eval(arrays, "cspm", "cubic", 0.1)
    arrays["volume"] = np.ones(3)
    with pytest.raises(mfverify.InputError, match=r"option --h-mode: applies to --h per-particle only"):
        mfverify.eval(arrays, "cspm", "cubic", 0.1, h_mode="scatter")
    with pytest.raises(mfverify.InputError, match=r"cannot read"):
        mfverify.eval(str(tmp_path / "absent.csv"), "cspm", "cubic", 0.1)


def test_converge_studies_a_callable_as_the_command_studies_a_builtin():
    """mfverify.converge on the numpy CSPM gives the built-in cspm's observed orders (double against
    long double: to 1e-9); without its correction the interior gradient does not converge."""
    study = dict(dim=2, kernel="cubic", field="sin(2*x + 0.3)*cos(1.5*y)", count=9, levels=4)
    mine = mfverify.converge(cspm, claims=[0, 1], **study)
    builtin = mfverify.converge("cspm", **study)
    assert mine.outputs == builtin.outputs == ["value", "d_x", "d_y"]
    assert len(mine.levels) == 4 and mine.levels[3]["particles"] == builtin.levels[3]["particles"] == 65 * 65
    for cls, fits in builtin.orders.items():
        for output, fit in fits.items():
            assert mine.orders[cls][output]["observed"] == pytest.approx(fit["observed"], rel=1e-9), (cls, output)
            assert mine.orders[cls][output]["within_band"] == fit["within_band"]
    assert [c["status"] for c in mine.checks] == [c["status"] for c in builtin.checks]
    assert "PASS python 2D boundary d_x: order" in str(mine)
    broken = mfverify.converge(lambda p: cspm(p, correct=False), claims=[0, 1], **study)
    assert not broken.passed
    assert not broken.orders["interior-perturbed"]["d_x"]["within_band"]
    assert broken.orders["interior-perturbed"]["d_x"]["observed"] < 0.5
    with pytest.raises(mfverify.InputError, match="--levels: expected 2..12"):
        mfverify.converge(cspm, claims=[0, 1], **{**study, "levels": 1})
    with pytest.raises(mfverify.InputError, match="claims"):
        mfverify.converge(cspm, **study)


def test_eval_reads_vtk_and_hdf5_files():
    """mfverify.eval on the VTU and HDF5 fixtures gives the CSV's values bit for bit."""
    data = os.path.join(ROOT, "tests", "particle_files", "data")
    args = dict(scheme="rsph2", kernel="quintic", h=0.3)
    csv_ = mfverify.eval(os.path.join(data, "particles.csv"), **args)
    for name, group in [("vtk-2d-appended-raw-zlib.vtu", "/"), ("meshio-2d-zlib.vtu", "/"), ("h5py-pysph.h5", "/particles/fluid/arrays")]:
        got = mfverify.eval(os.path.join(data, name), h5_group=group, **args)
        assert all(np.array_equal(got[k], csv_[k]) for k in ("index", "value", "d_x", "d_yy")), name
    with pytest.raises(mfverify.InputError, match="no group '/nothing'"):
        mfverify.eval(os.path.join(data, "h5py-pysph.h5"), h5_group="/nothing", **args)
