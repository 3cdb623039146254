#!/usr/bin/python3
"""The compare command on a real peer: PySPH's GradientCorrection (examples/external/pysph_gradient.py)
run through the subprocess protocol with its correction forced on (tol = 1e30) as the base and with
PySPH's default tol = 0.1 as the head, on the default suite's 2D and 3D cubic cases.
  - the base passes every check it runs;
  - compare BASE HEAD exits 1 and lists as newly failing exactly the checks that fail in HEAD;
  - compare BASE BASE exits 0 with no changes.
Exit 77 (skipped) where Debian's python3-pysph is not importable.
  tests/cli/pysph_compare.py MFVERIFY WORKDIR"""
import json
import os
import re
import subprocess
import sys

try:
    import pysph  # noqa: F401
except ImportError:
    print("skipped: python3-pysph is not installed (apt-get install --no-install-recommends python3-pysph)")
    sys.exit(77)

mfverify, work = sys.argv[1], sys.argv[2]
example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "external", "pysph_gradient.py")
os.makedirs(work, exist_ok=True)


def run(tol):
    out = os.path.join(work, f"pysph-{tol}.json")
    subprocess.run([mfverify, "run", "--external", f"/usr/bin/python3 {example} --tol {tol}", "--name", "pysph-gc",
                    "--claims", "0,1", "--dimensions", "2,3", "--filter", "*/2d-*/cubic/*", "--filter", "*/3d-*/cubic/*",
                    "--json", out, "--quiet"], stdout=subprocess.DEVNULL)
    with open(out) as fh:
        return out, json.load(fh)


base, base_results = run("1e30")
head, head_results = run("0.1")
failures = []
if base_results["counts"]["fail"] or base_results["counts"]["error"] or not base_results["counts"]["pass"]:
    failures.append(f"the base (always corrected) should pass every check: {base_results['counts']}")
failing = sorted(c["id"] for c in head_results["checks"] if c["status"] in ("fail", "error"))
if not failing:
    failures.append("the head (tol = 0.1) should fail checks")
cmp = subprocess.run([mfverify, "compare", base, head], capture_output=True, text=True)
if cmp.returncode != 1:
    failures.append(f"compare BASE HEAD exited {cmp.returncode}, not 1")
section = re.search(r"^newly failing \((\d+)\):\n((?:  .*\n)*)", cmp.stdout, re.M)
named = sorted(line.strip().split(":")[0] for line in section.group(2).splitlines()) if section else []
if named != failing:
    failures.append(f"compare named {len(named)} newly failing checks, the head fails {len(failing)}")
same = subprocess.run([mfverify, "compare", base, base], capture_output=True, text=True)
if same.returncode != 0 or "COMPARE: SAME (no changes)" not in same.stdout:
    failures.append(f"compare BASE BASE exited {same.returncode}: {same.stdout[-200:]}")
print(f"base: {base_results['counts']}; head: {head_results['counts']}; compare named {len(named)} newly failing, "
      f"exit {cmp.returncode}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
