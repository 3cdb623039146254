#!/usr/bin/env python3
"""Writes an edited copy of a results file (mfverify run --json) for the compare tests:
   edit_results.py IN OUT grow FACTOR   the first passing reproduction check with a worst error /
                                        tolerance above 1e-3 gets it times FACTOR
   edit_results.py IN OUT regress       the first passing reproduction check with achieved >= 1
                                        fails with an achieved degree one lower
Prints the id of the check it edited."""
import json
import sys


def main():
    src, dst, what = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(src) as f:
        results = json.load(f)
    for check in results["checks"]:
        if check["type"] != "reproduction" or check["status"] != "pass":
            continue
        if what == "grow" and check["worst_error_over_tolerance"] > 1e-3:
            check["worst_error_over_tolerance"] *= float(sys.argv[4])
            break
        if what == "regress" and check["achieved"] >= 1:
            check["status"] = "fail"
            check["achieved"] -= 1
            break
    else:
        sys.exit("edit_results.py: no check to edit in " + src)
    with open(dst, "w") as f:
        json.dump(results, f, indent=1)
    print(check["id"])


main()
