#!/usr/bin/env python3
"""docs/cli.md from mfverify's own help: `mfverify --help` and `mfverify COMMAND --help` for
every command, in the order the program lists them. With --check, compares the page with what
the program prints (exit 1 on a difference, with the diff); with --write, rewrites the page.

usage: cli_reference.py --build BUILD --source SOURCE (--check | --write)
"""
import argparse
import difflib
import os
import re
import subprocess
import sys

HEAD = """# The command line

Every command of `mfverify` with its options, as `mfverify --help` and `mfverify COMMAND --help`
print them (defaults that are paths in the source tree shown relative to it). This page is
generated from the program: `python3 tests/docs/cli_reference.py --build build --source . --write`
rewrites it, and the test `docs_cli_reference` fails when it differs from what the program prints.
"""


def help_text(exe, source, args):
    out = subprocess.run([exe, *args, "--help"], capture_output=True, text=True, check=True).stdout
    return out.replace(source.rstrip("/") + "/", "")


def subcommands(text):
    m = re.search(r"^Subcommands:\n((?:  \S.*\n?)+)", text, re.M)
    return [line.split()[0] for line in m.group(1).splitlines()] if m else []


def page(exe, source):
    top = help_text(exe, source, [])
    commands = subcommands(top)
    if not commands:
        raise SystemExit("mfverify --help lists no subcommands")
    parts = [HEAD, "## mfverify\n\n```text\n" + top.rstrip() + "\n```\n"]
    for c in commands:
        text = help_text(exe, source, [c])
        parts.append(f"## mfverify {c}\n\n```text\n" + text.rstrip() + "\n```\n")
        for sub in subcommands(text):  # a command of commands (mfverify history record ...)
            parts.append(f"### mfverify {c} {sub}\n\n```text\n" + help_text(exe, source, [c, sub]).rstrip() + "\n```\n")
    return "\n".join(parts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true")
    mode.add_argument("--write", action="store_true")
    a = ap.parse_args()
    source = os.path.realpath(a.source)
    text = page(os.path.join(a.build, "verify", "mfverify"), source)
    target = os.path.join(source, "docs", "cli.md")
    if a.write:
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)
        return 0
    old = open(target, encoding="utf-8").read() if os.path.exists(target) else ""
    if old == text:
        print("docs/cli.md is what mfverify prints")
        return 0
    sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True), "docs/cli.md", "mfverify --help"))
    print("\ndocs/cli.md differs from the program's help: regenerate it with --write")
    return 1


if __name__ == "__main__":
    sys.exit(main())
