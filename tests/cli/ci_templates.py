#!/usr/bin/python3
"""Runs the commands of examples/ci's templates locally, as their CI systems would, on a fake solver
repository: a scheme on the main branch (examples/external/cspm.py), a branch that breaks it (the
gradient's sum without the difference f_j - f_i), and a second commit on main.

    ci_templates.py MFVERIFY SOURCE_DIR WORK_DIR

Per template the pipelines run in this order: main (nothing stored yet: passes, records run 1),
the branch (compared with main: WORSE, the job fails), main again (SAME: passes, records run 2,
the trend report has both). Each template's own commands run unchanged in bash, steps in order;
the parts of the CI systems around them are emulated and only those:
- GitHub Actions: each `run` step in bash -eo pipefail with the workflow's env, GITHUB_ENV,
  GITHUB_PATH and GITHUB_STEP_SUMMARY carried between steps as the runner does; of the `uses`
  steps, checkout is the fake repository's work tree, cache/restore and cache/save copy
  mfverify-history from and to a local cache (latest entry first), the MFVerify cache is the
  prefix prepared below, upload-artifact copies the paths. An `if:` this script cannot evaluate,
  or an action it does not know, fails the test: the template changed and so must this test.
- GitLab CI: the script lines in one bash -eo pipefail, the job's variables, the artifacts of a
  successful job kept per branch and served by a stand-in `curl` at the API path the template
  downloads from.
The variables a solver sets are the test's: MFVerify's sources are this checkout (git clone
file://), its prefix holds the built mfverify ("cached": no second build), the scheme needs no
build, the suite is tests/cli/data/ci-suite.toml. apt-get is a stand-in that does nothing (the
packages are installed; install-deps.sh itself runs and finds them).
Exit 0 when every expectation holds, 1 otherwise, 77 (skipped) without git or a git checkout.
"""
import os
import re
import shutil
import subprocess
import sys

try:
    import yaml
except ImportError:
    print("skipped: needs python3-yaml")
    sys.exit(77)

MFVERIFY, SOURCE, WORK = (os.path.abspath(a) for a in sys.argv[1:4])
FAILURES = []


def expect(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what)


def sh(cmd, cwd=None, env=None, check=True):
    r = subprocess.run(cmd, cwd=cwd, env=env, shell=isinstance(cmd, str), capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"{cmd}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def prepare():
    if shutil.which("git") is None or sh(["git", "-C", SOURCE, "rev-parse", "--git-dir"], check=False).returncode != 0:
        print("skipped: needs git and a git checkout of MFVerify")
        sys.exit(77)
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    branch = sh(["git", "-C", SOURCE, "rev-parse", "--abbrev-ref", "HEAD"]).stdout.strip()
    if branch == "HEAD":
        print("skipped: the checkout of MFVerify is on no branch (git clone --branch needs one)")
        sys.exit(77)
    # The prefix "cached" by an earlier job: the built mfverify.
    prefix = os.path.join(WORK, "prefix")
    os.makedirs(os.path.join(prefix, "bin"))
    os.symlink(MFVERIFY, os.path.join(prefix, "bin", "mfverify"))
    # Stand-ins for what the CI images would fetch from the network.
    fake = os.path.join(WORK, "fakebin")
    os.makedirs(fake)
    with open(os.path.join(fake, "apt-get"), "w") as f:
        f.write("#!/bin/sh\nexit 0\n")
    with open(os.path.join(fake, "curl"), "w") as f:
        f.write(CURL)
    for name in ("apt-get", "curl"):
        os.chmod(os.path.join(fake, name), 0o755)
    # The solver's repository: main, a branch that breaks the scheme, a second commit on main.
    repo = os.path.join(WORK, "solver")
    os.makedirs(os.path.join(repo, "ci"))
    shutil.copy(os.path.join(SOURCE, "examples/external/cspm.py"), os.path.join(repo, "scheme.py"))
    shutil.copy(os.path.join(SOURCE, "tests/cli/data/ci-suite.toml"), os.path.join(repo, "ci/consistency.toml"))
    shutil.copy(os.path.join(SOURCE, "reference/tolerances.toml"), os.path.join(repo, "ci/tolerances.toml"))
    git = ["git", "-C", repo, "-c", "user.name=CI test", "-c", "user.email=ci@example.org"]
    sh(["git", "init", "--quiet", "--initial-branch=main", repo])
    sh(git + ["add", "."])
    sh(git + ["commit", "--quiet", "--date=2026-01-01T10:00:00Z", "-m", "scheme"],
       env=dict(os.environ, GIT_COMMITTER_DATE="2026-01-01T10:00:00Z"))
    sh(git + ["checkout", "--quiet", "-b", "broken"])
    text = open(os.path.join(repo, "scheme.py")).read()
    good = "rhs[bb] += vj * (fj - fi) * dwb"
    if good not in text:
        raise RuntimeError("examples/external/cspm.py changed: the line this test breaks is gone: " + good)
    open(os.path.join(repo, "scheme.py"), "w").write(text.replace(good, "rhs[bb] += vj * fj * dwb"))
    sh(git + ["commit", "--quiet", "-am", "gradient without the difference"],
       env=dict(os.environ, GIT_COMMITTER_DATE="2026-01-02T10:00:00Z"))
    sh(git + ["checkout", "--quiet", "main"])
    open(os.path.join(repo, "NOTES"), "w").write("a change that does not touch the scheme\n")
    sh(git + ["add", "NOTES"])
    sh(git + ["commit", "--quiet", "-m", "notes"], env=dict(os.environ, GIT_COMMITTER_DATE="2026-01-03T10:00:00Z"))
    commits = {"main-1": sh(git + ["rev-parse", "main~1"]).stdout.strip(),
               "broken": sh(git + ["rev-parse", "broken"]).stdout.strip(),
               "main-2": sh(git + ["rev-parse", "main"]).stdout.strip()}
    overrides = {"MFVERIFY_GIT": "file://" + SOURCE, "MFVERIFY_REF": branch, "BUILD_SCHEME": "true",
                 "SUITE": "ci/consistency.toml",
                 "SCHEME_ARGS": "--external 'python3 scheme.py' --name my-cspm --claims 0,1"}
    return repo, prefix, fake, commits, overrides


# A stand-in for curl: serves $FAKE_ARTIFACTS/<ref>/<path> for the GitLab API's
# /jobs/artifacts/<ref>/raw/<path>?job=<name>; exit 22 (curl --fail's) when there is none.
CURL = r"""#!/usr/bin/python3
import os, re, shutil, sys
args = sys.argv[1:]
out = args[args.index("--output") + 1]
url = [a for a in args if a.startswith("http")][0]
m = re.search(r"/jobs/artifacts/([^/]+)/raw/([^?]+)\?job=(.+)$", url)
src = os.path.join(os.environ["FAKE_ARTIFACTS"], m.group(1), m.group(2)) if m else ""
if not m or not os.path.isfile(src):
    sys.exit(22)
shutil.copy(src, out)
"""


def work_tree(repo, commit, name):
    tree = os.path.join(WORK, name)
    sh(["git", "clone", "--quiet", repo, tree])
    sh(["git", "-C", tree, "checkout", "--quiet", commit])
    return tree


def base_env(fake, extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("GITHUB_", "CI_", "RUNNER_"))}
    env["PATH"] = fake + ":" + env["PATH"]
    env.update(extra)
    return env


def run_bash(script, cwd, env, log):
    r = subprocess.run(["bash", "--noprofile", "--norc", "-eo", "pipefail", "-c", script], cwd=cwd, env=env,
                       capture_output=True, text=True)
    with open(log, "a") as f:
        f.write(f"$ {script}\n{r.stdout}{r.stderr}[exit {r.returncode}]\n")
    return r.returncode


# --- GitHub Actions ---------------------------------------------------------------------------

def github_pipeline(workflow, repo, prefix, fake, commit, event, ref_name, overrides, n):
    tree = work_tree(repo, commit, f"gh-{n}")
    runner_temp = os.path.join(WORK, f"gh-{n}-temp")
    os.makedirs(runner_temp)
    files = {k: os.path.join(runner_temp, k.lower()) for k in ("GITHUB_ENV", "GITHUB_PATH", "GITHUB_STEP_SUMMARY")}
    for f in files.values():
        open(f, "w").close()
    wf_env = {k: str(v) for k, v in workflow["env"].items()}
    wf_env.update(overrides, MFVERIFY_PREFIX=prefix)
    context = {"github.event_name": event, "github.ref_name": ref_name, "env.MAIN_BRANCH": wf_env["MAIN_BRANCH"]}
    env = base_env(fake, dict(wf_env, GITHUB_SHA=commit, GITHUB_EVENT_NAME=event, GITHUB_REF_NAME=ref_name,
                              RUNNER_TEMP=runner_temp, **files))
    cache = os.path.join(WORK, "gh-cache")
    log = os.path.join(WORK, f"gh-{n}.log")
    failed = False
    (job,) = workflow["jobs"].values()
    for step in job["steps"]:
        cond = step.get("if", "success()")
        if not github_condition(cond, failed, context):
            continue
        uses = step.get("uses", "")
        if "run" in step:
            rc = run_bash(step["run"], tree, env, log)
            failed = failed or rc != 0
            for line in open(files["GITHUB_ENV"]).read().splitlines():
                k, _, v = line.partition("=")
                env[k] = v
            open(files["GITHUB_ENV"], "w").close()
            for line in open(files["GITHUB_PATH"]).read().splitlines():
                env["PATH"] = line + ":" + env["PATH"]
            open(files["GITHUB_PATH"], "w").close()
        elif uses.startswith("actions/checkout@"):
            pass  # the work tree is the commit's
        elif uses.startswith("actions/cache@"):
            expect(step["with"]["path"] == "${{ env.MFVERIFY_PREFIX }}", "the cache step caches the MFVerify prefix")
        elif uses.startswith("actions/cache/restore@"):
            path = step["with"]["path"]
            entries = sorted(os.listdir(cache)) if os.path.isdir(cache) else []
            if entries:
                shutil.copytree(os.path.join(cache, entries[-1]), os.path.join(tree, path), dirs_exist_ok=True)
        elif uses.startswith("actions/cache/save@"):
            path = step["with"]["path"]
            shutil.copytree(os.path.join(tree, path), os.path.join(cache, f"{n:03d}"))
        elif uses.startswith("actions/upload-artifact@"):
            dest = os.path.join(WORK, f"gh-{n}-artifact")
            for p in step["with"]["path"].split():
                if os.path.exists(os.path.join(tree, p)):
                    shutil.copytree(os.path.join(tree, p), os.path.join(dest, p))
        else:
            expect(False, f"github-actions.yml: a step this test does not emulate: {step}")
    return (not failed), open(files["GITHUB_STEP_SUMMARY"]).read(), tree, log


def github_condition(cond, failed, context):
    """The `if:` expressions the template uses: always(), success() and == of context values."""
    text = cond.strip()
    if text.startswith("${{"):
        text = text[3:-2].strip()
    result = None
    for term in (t.strip() for t in text.split("&&")):
        if term == "always()":
            value = True
        elif term == "success()":
            value = not failed
        else:
            m = re.fullmatch(r"([\w.]+) == ('([^']*)'|[\w.]+)", term)
            if not m or m.group(1) not in context or (m.group(3) is None and m.group(2) not in context):
                expect(False, f"github-actions.yml: an `if:` this test cannot evaluate: {cond}")
                return False
            right = m.group(3) if m.group(3) is not None else context[m.group(2)]
            value = context[m.group(1)] == right
        result = value if result is None else (result and value)
    if "always()" not in text and "success()" not in text:
        result = result and not failed
    return result


# --- GitLab CI --------------------------------------------------------------------------------

def gitlab_pipeline(config, repo, prefix, fake, commit, branch, overrides, n):
    tree = work_tree(repo, commit, f"gl-{n}")
    job = config["consistency"]
    variables = {k: str(v) for k, v in config["variables"].items()}
    variables.update(overrides, MFVERIFY_PREFIX=prefix)
    artifacts = os.path.join(WORK, "gl-artifacts")
    timestamp = sh(["git", "-C", tree, "log", "-1", "--format=%cI"]).stdout.strip()
    env = base_env(fake, dict(variables, CI_COMMIT_SHA=commit, CI_COMMIT_BRANCH=branch, CI_COMMIT_TIMESTAMP=timestamp,
                              CI_JOB_NAME="consistency", CI_JOB_TOKEN="test-token", CI_PROJECT_ID="7",
                              CI_API_V4_URL="https://gitlab.example.org/api/v4", CI_PROJECT_DIR=tree,
                              FAKE_ARTIFACTS=artifacts))
    log = os.path.join(WORK, f"gl-{n}.log")
    ok = run_bash("\n".join(job["script"]), tree, env, log) == 0
    expect(job["artifacts"]["when"] == "always", "gitlab-ci.yml keeps the artifacts of failed jobs too")
    if ok:  # the artifacts API serves the last successful job's
        dest = os.path.join(artifacts, branch)
        shutil.rmtree(dest, ignore_errors=True)
        for p in job["artifacts"]["paths"]:
            if os.path.exists(os.path.join(tree, p)):
                shutil.copytree(os.path.join(tree, p), os.path.join(dest, p))
    compare = os.path.join(tree, "mfverify-out/compare.md")
    return ok, open(compare).read() if os.path.exists(compare) else "", tree, log


def history_runs(db):
    r = sh([MFVERIFY, "history", "show", "--db", db], check=False)
    return len(r.stdout.splitlines()) - 1 if r.returncode == 0 else -1


def check_scenario(name, results):
    (ok1, said1, tree1, log1), (ok2, said2, tree2, log2), (ok3, said3, tree3, log3) = results
    expect(ok1, f"{name}: the first job on main passes (log {log1})")
    expect("No results of main are stored yet" in said1, f"{name}: the first job has nothing to compare with: {said1!r}")
    expect(not ok2, f"{name}: the job on the broken branch fails (log {log2})")
    expect("## MFVerify: WORSE" in said2 and "newly failing" in said2,
           f"{name}: the broken branch's comparison says WORSE and lists the newly failing checks: {said2[:300]!r}")
    expect(ok3, f"{name}: the second job on main passes (log {log3})")
    expect("## MFVerify: SAME" in said3, f"{name}: main against main is the same: {said3[:300]!r}")
    db = os.path.join(tree3, "mfverify-history/history.db")
    expect(history_runs(db) == 2, f"{name}: the history holds main's two runs, not the branch's ({db})")
    index = os.path.join(tree3, "mfverify-history/report/index.html")
    html = open(index).read() if os.path.exists(index) else ""
    expect(html.count("<svg") >= 3 and "2 runs of suite" in html, f"{name}: the trend report draws both runs ({index})")


def main():
    repo, prefix, fake, commits, overrides = prepare()
    workflow = yaml.safe_load(open(os.path.join(SOURCE, "examples/ci/github-actions.yml")))
    gh = [github_pipeline(workflow, repo, prefix, fake, commits["main-1"], "push", "main", overrides, 1),
          github_pipeline(workflow, repo, prefix, fake, commits["broken"], "pull_request", "broken", overrides, 2),
          github_pipeline(workflow, repo, prefix, fake, commits["main-2"], "push", "main", overrides, 3)]
    check_scenario("github-actions.yml", gh)
    gitlab = yaml.safe_load(open(os.path.join(SOURCE, "examples/ci/gitlab-ci.yml")))
    gl = [gitlab_pipeline(gitlab, repo, prefix, fake, commits["main-1"], "main", overrides, 1),
          gitlab_pipeline(gitlab, repo, prefix, fake, commits["broken"], "broken", overrides, 2),
          gitlab_pipeline(gitlab, repo, prefix, fake, commits["main-2"], "main", overrides, 3)]
    check_scenario("gitlab-ci.yml", gl)
    if FAILURES:
        print(f"{len(FAILURES)} expectation(s) failed; logs in {WORK}")
        return 1
    print("both templates: main passes and records, the broken branch fails as WORSE, main again is SAME; history of 2 runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
