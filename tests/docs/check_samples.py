#!/usr/bin/env python3
"""Runs the console samples of Markdown pages and compares what they print with the page.

A sample is a fenced ```console block: lines starting with "$ " are commands (a line ending in
a backslash continues on the next), the lines after a command up to the next one are its output
(standard output and standard error, in order). In the expected output a line "..." stands for
any number of lines. Before comparing, times ("1.90 s") are masked on both sides, and the
absolute paths of the source tree and of the working directory are removed from the output.

A block preceded by the line "<!-- sample: full -->" is slow: it runs only with --full (the full
test tier). The samples of one page run in order, in one fresh working directory that holds links to the
source tree's folders (so that examples/, verify/suites/ and the like are found) and `build`,
a link to the build directory; files they write stay there. `echo $?` gives the exit code of
the command before it.

usage: check_samples.py --build BUILD --source SOURCE [--full] PAGE.md...   (exit 1 on a mismatch)
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

TIME = re.compile(r"\b\d+(\.\d+)? (s|sec)\b")


def samples(text, full):
    """The console blocks of a page: lists of (command, expected lines, line number)."""
    blocks, block, in_block, cmd, slow = [], None, False, None, False
    lines = text.split("\n")
    k = 0
    while k < len(lines):
        line = lines[k]
        if not in_block and line.strip() == "```console":
            in_block, block, cmd = True, [], None
            slow = k > 0 and lines[k - 1].strip() == "<!-- sample: full -->"
        elif in_block and line.strip() == "```":
            in_block = False
            if full or not slow:
                blocks.append(block)
        elif in_block and line.startswith("$ "):
            command, start = line[2:], k + 1
            while command.endswith("\\") and k + 1 < len(lines):
                k += 1
                command = command[:-1] + " " + lines[k].strip()
            cmd = [command, [], start]
            block.append(cmd)
        elif in_block:
            if cmd is None:
                raise SystemExit(f"line {k + 1}: output before any command in a console block")
            cmd[1].append(line)
        k += 1
    if in_block:
        raise SystemExit("a console block is not closed")
    return blocks


def matches(expected, actual):
    """Whether the actual lines match the expected ones, "..." matching any number of lines."""
    memo = {}

    def go(i, j):
        if (i, j) in memo:
            return memo[(i, j)]
        if i == len(expected):
            r = j == len(actual)
        elif expected[i] == "...":
            r = go(i + 1, j) or (j < len(actual) and go(i, j + 1))
        else:
            r = j < len(actual) and expected[i] == actual[j] and go(i + 1, j + 1)
        memo[(i, j)] = r
        return r

    return go(0, 0)


def normalise(lines):
    return [TIME.sub("<t> s", l.rstrip()) for l in lines]


def workdir(source, build):
    d = tempfile.mkdtemp(prefix="mfv-samples-")
    for entry in os.listdir(source):
        if entry in (".git", "reports") or entry.startswith("build"):
            continue
        os.symlink(os.path.join(source, entry), os.path.join(d, entry))
    os.symlink(build, os.path.join(d, "build"))
    os.mkdir(os.path.join(d, "reports"))
    return d


def run_block(block, cwd, source):
    """Runs the commands of a block in one shell; returns the output of each."""
    marker = "@@mfverify-sample@@"
    script = ["__rc=0"]
    for command, _, _ in block:
        script.append(f"printf '%s\\n' '{marker}'; (exit $__rc); {{ {command} ; }} 2>&1; __rc=$?")
    out = subprocess.run(["bash", "-c", "\n".join(script)], cwd=cwd, capture_output=True, text=True, timeout=900).stdout
    for prefix in (os.path.realpath(cwd) + "/", cwd + "/", source.rstrip("/") + "/"):
        out = out.replace(prefix, "")
    parts = out.split(marker + "\n")[1:]
    return [(p[:-1] if p.endswith("\n") else p).split("\n") if p else [] for p in parts]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--full", action="store_true", help="also the blocks marked slow")
    ap.add_argument("pages", nargs="+")
    a = ap.parse_args()
    source, build = os.path.realpath(a.source), os.path.realpath(a.build)
    failures, n = 0, 0
    for page in a.pages:
        path = os.path.join(source, page)
        cwd = workdir(source, build)
        before = failures
        for block in samples(open(path, encoding="utf-8").read(), a.full):
            outputs = run_block(block, cwd, source)
            for (command, expected, line), actual in zip(block, outputs):
                n += 1
                if matches(normalise(expected), normalise(actual)):
                    continue
                failures += 1
                print(f"{page}:{line}: $ {command}\n--- expected\n" + "\n".join(expected) + "\n--- printed\n" + "\n".join(actual) + "\n")
        if failures == before:
            shutil.rmtree(cwd)
        else:
            print(f"{page}: its working directory is kept: {cwd}")
    print(f"{n} sample commands, {failures} mismatched")
    return 1 if failures or n == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
