#!/usr/bin/env python3
"""Writes the history databases of the bad-input corpus (tests/corpus/cases.txt, "History"):

    make_databases.py MFVERIFY        (run in this directory; the files are committed)

good.db      runs recorded by mfverify: commits 1111aaaa (label main) and 1111bbbb of suite
             'default', 2222cccc of suite 'geometry' (the corpus's results files)
empty.db     no bytes
text.db      a CSV file, not SQLite
truncated.db good.db's first 100 bytes (its header only)
torn.db      good.db with every page but the first overwritten (its schema intact, its tables not)
foreign.db   an SQLite database of another application
newer.db     good.db with a newer schema version (user_version 99)
and the seeds of the fuzz target fuzz_history_db (tests/fuzz/seeds/history), in pages of 512
bytes (SQLite's smallest) so that they fit the fuzzer's inputs:
good-512.db     good.db
schema-1.db     good.db as the first schema stored it (runs without its last four columns)
"""
import os
import sqlite3
import subprocess
import sys

mfverify = sys.argv[1]
results = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "results")
for name in ("good.db", "empty.db", "text.db", "truncated.db", "torn.db", "foreign.db", "newer.db"):
    if os.path.exists(name):
        os.remove(name)


def record(commit, date, path, *label):
    subprocess.run([mfverify, "history", "record", "--db", "good.db", "--commit", commit, "--date", date, *label,
                    os.path.join(results, path)], check=True, stdout=subprocess.DEVNULL)


record("1111aaaa", "2026-01-01", "small.json", "--label", "main")
record("1111bbbb", "2026-01-02", "small.json")
record("2222cccc", "2026-01-03", "other_suite.json")
good = open("good.db", "rb").read()
open("empty.db", "wb").close()
open("text.db", "w").write("x,y,volume\n0,0,1\n")
open("truncated.db", "wb").write(good[:100])
page = int.from_bytes(good[16:18], "big")
open("torn.db", "wb").write(good[:page] + b"\xa5" * (len(good) - page))
db = sqlite3.connect("foreign.db")
db.executescript("CREATE TABLE particles(x REAL, y REAL); CREATE TABLE meta(key TEXT); INSERT INTO particles VALUES(1, 2);")
db.close()
open("newer.db", "wb").write(good)
db = sqlite3.connect("newer.db")
db.execute("PRAGMA user_version = 99")
db.close()

seeds = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fuzz", "seeds", "history")
os.makedirs(seeds, exist_ok=True)
for name, script in (("good-512.db", ""),
                     ("schema-1.db", "ALTER TABLE runs DROP COLUMN mfverify_version; ALTER TABLE runs DROP COLUMN tolerances_sha256;"
                                     "ALTER TABLE runs DROP COLUMN compiler; ALTER TABLE runs DROP COLUMN machine; PRAGMA user_version = 1;")):
    path = os.path.join(seeds, name)
    if os.path.exists(path):
        os.remove(path)
    open(path, "wb").write(good)
    db = sqlite3.connect(path)
    db.executescript("PRAGMA journal_mode = DELETE; PRAGMA page_size = 512; VACUUM;" + script + "VACUUM;")
    db.close()
