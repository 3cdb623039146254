#!/usr/bin/env python3
"""mfverify history from the command line: two runs recorded give a database with both, in the
order of their dates; history compare says what compare says of the same two results files;
the report draws their trends; records by concurrent processes into one new file all land.

    history_cli.py MFVERIFY WORK_DIR BASE.json GROWN.json REGRESSED.json

(the results of tests/cli's compare fixtures: a run, the same with one passing check's worst
error / tolerance grown 50x, one with a check failing a degree lower). Leaves WORK_DIR/report,
the trend report of the three runs, for the browser test. Exit 0 when every expectation holds.
"""
import os
import shutil
import subprocess
import sys

MFVERIFY, WORK = sys.argv[1], os.path.abspath(sys.argv[2])
BASE, GROWN, REGRESSED = (os.path.abspath(p) for p in sys.argv[3:6])
FAILURES = []


def expect(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what)


def mfverify(*args):
    r = subprocess.run([MFVERIFY, *args], cwd=WORK, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    db = os.path.join(WORK, "history.db")
    # Recorded out of the order of their dates: the history orders them by date.
    code, out, err = mfverify("history", "record", "--db", db, "--commit", "2222bbbb", "--date", "2026-01-02T09:00:00+01:00",
                              "--label", "branch", GROWN)
    expect(code == 0 and "recorded run #1 of suite 'default' (commit 2222bbbb" in out, f"record the head: {code} {out} {err}")
    code, out, err = mfverify("history", "record", "--db", db, "--commit", "1111aaaa", "--date", "2026-01-01", "--label", "main", BASE)
    expect(code == 0 and "recorded run #2" in out, f"record the base: {code} {out} {err}")
    code, out, err = mfverify("history", "record", "--db", db, "--commit", "3333cccc", "--date", "2026-01-03", REGRESSED)
    expect(code == 0, f"record the regressed: {code} {out} {err}")
    umask = os.umask(0)
    os.umask(umask)
    expect(os.stat(db).st_mode & 0o777 == 0o666 & ~umask, "a new database has a new file's usual permissions")

    code, out, err = mfverify("history", "show", "--db", db)
    lines = out.splitlines()
    expect(code == 0 and len(lines) == 4, f"show lists three runs: {out}")
    if len(lines) == 4:
        expect([l.split()[2] for l in lines[1:]] == ["1111aaaa", "2222bbbb", "3333cccc"], f"in the order of their dates: {out}")
        expect("2026-01-02T08:00:00Z" in lines[2], f"the head's date in UTC: {lines[2]}")
    code, out, _ = mfverify("history", "show", "--db", db, "--last", "1")
    expect(len(out.splitlines()) == 2 and "3333cccc" in out, f"--last 1: {out}")

    # history compare is compare on the same two results (but for the line naming the inputs).
    for base_ref, head_ref, files, want in (("main", "branch", (BASE, GROWN), 0), ("1111", "#3", (BASE, REGRESSED), 1)):
        code_db, out_db, err_db = mfverify("history", "compare", "--db", db, "--base", base_ref, "--head", head_ref)
        code_f, out_f, _ = mfverify("compare", *files)
        expect(code_db == want and code_f == want, f"history compare {base_ref} {head_ref}: exit {code_db}, compare {code_f}, want {want}: {err_db}")
        expect(out_db.splitlines()[1:] == out_f.splitlines()[1:], f"history compare {base_ref} {head_ref} reports as compare does:\n{out_db}\n---\n{out_f}")
    code, out, _ = mfverify("history", "compare", "--db", db, "--base", "main", "--head", "branch", "--fail-on-drift",
                            "--markdown", os.path.join(WORK, "compare.md"))
    expect(code == 1 and "drift (1)" in out, f"--fail-on-drift: {code} {out}")
    expect(open(os.path.join(WORK, "compare.md")).read().startswith("## MFVerify: NOT WORSE (drift listed)"), "the Markdown is written")

    code, out, err = mfverify("history", "report", "--db", db, "--out", os.path.join(WORK, "report"))
    expect(code == 0 and "3 runs, 3 plots" in out, f"report: {code} {out} {err}")
    html = open(os.path.join(WORK, "report/index.html")).read() if code == 0 else ""
    expect(html.count("<svg") == 3 and "WORSE (1 newly failing, 1 achieved degree lowered)" in html,
           "the report has its plots and the change of the last run")

    # Concurrent records into one new file: every one lands, none is refused. The results are
    # large enough (30,000 checks) that the writers overlap and wait for each other's transactions.
    import json
    big = os.path.join(WORK, "big.json")
    with open(big, "w") as f:
        json.dump({"format": "mfverify-results-3", "suite": "big", "checks": [
            {"id": f"reproduction/case-{k // 100}/cubic/s{k % 7}/interior/d_{k % 100}", "type": "reproduction", "status": "pass",
             "scheme": f"s{k % 7}", "claimed": 1, "achieved": 1, "worst_error_over_tolerance": 1e-3 * (k % 13)} for k in range(30000)]}, f)
    for round_ in range(3):
        shared = os.path.join(WORK, f"shared-{round_}.db")
        procs = [subprocess.Popen([MFVERIFY, "history", "record", "--db", shared, "--commit", f"c{round_}{k}", big],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for k in range(4)]
        results = [(p.wait(), p.stderr.read()) for p in procs]
        expect(all(c == 0 for c, _ in results), f"round {round_}: every concurrent record succeeds: {results}")
        code, out, _ = mfverify("history", "show", "--db", shared)
        expect(len(out.splitlines()) == 5, f"round {round_}: the four runs are in the database: {out}")
        leftovers = [f for f in os.listdir(WORK) if f.startswith(".shared")]
        expect(not leftovers, f"no temporary file is left: {leftovers}")

    if FAILURES:
        print(f"{len(FAILURES)} expectation(s) failed")
        return 1
    print("history: record, show, compare (as compare), report, concurrent records: as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
