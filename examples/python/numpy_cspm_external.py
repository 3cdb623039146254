#!/usr/bin/env python3
"""numpy_cspm.cspm through the subprocess protocol (docs/external.md): the same scheme as
mfverify.check gets in-process, for the side-by-side figure of bench/python_in_process.py.

    mfverify run --external 'python3 examples/python/numpy_cspm_external.py' --name numpy-cspm --claims 0,1
"""
import argparse
import os
import sys
import types

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from numpy_cspm import cspm  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    for a in ("--particles", "--out", "--kernel", "--h", "--dimension", "--outputs", "--h-mode"):
        ap.add_argument(a)
    a = ap.parse_args()
    d = int(a.dimension)
    with open(a.particles) as f:
        lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    header = lines[0].strip().split(",")
    cols = {name: k for k, name in enumerate(header)}
    kind = cols.get("kind")
    rows = [line.strip().split(",") for line in lines[1:]]
    num = np.array([[float(c) if k != kind else float(c in ("wall", "1")) for k, c in enumerate(r)] for r in rows])
    per = a.h == "per-particle"
    p = types.SimpleNamespace(x=num[:, [cols[c] for c in "xyz"[:d]]], volume=num[:, cols["volume"]],
                              side=num[:, cols["side"]].astype(np.int64), f=num[:, cols["f"]], dimension=d, kernel=a.kernel,
                              h=num[:, cols["h"]] if per else float(a.h), h_mode=a.h_mode if per else None,
                              outputs=a.outputs.split(","))
    out = cspm(p)
    with open(a.out, "w") as f:
        f.write("index," + a.outputs + ",cond,status\n")
        for i in range(len(p.f)):
            f.write(",".join([str(i)] + [repr(float(out[o][i])) for o in p.outputs] + [repr(float(out["cond"][i])), "ok"]) + "\n")


if __name__ == "__main__":
    try:
        main()
    except (ValueError, KeyError, OSError, np.linalg.LinAlgError) as e:
        print(f"numpy_cspm_external.py: {e}", file=sys.stderr)
        sys.exit(2)
