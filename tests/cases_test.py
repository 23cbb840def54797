#!/usr/bin/python3
"""The facts case headers state: runs every case of cases/ whose header has a
"Facts" block and checks each fact against what the run wrote.

Usage: cases_test.py SEGCRUSH CASES_DIR

A header states facts in this form (one a line, indented under the line
that starts "# Facts"; "on a run to t = T" in that line shortens the run):

  # Facts (tests/cases_test.py runs this case and checks each):
  #   steps: 718                                  summary.json's steps, exactly
  #   events.csv rows: 1                          exactly
  #   event 1: t 0.1975, coarse, 1 cell, volume 4.6e-4     row 1 of events.csv
  #   coarse, depth mean at t = 1: 0.365          column.csv, mean over the cells
  #   dust at the base at t = 4: 0.30             the bottom cell (top: the top one)

A number matches when it rounds to the digits shown (within half a unit of
its last digit). A fact line that fits none of these forms is an error, so
a header cannot state a fact no test checks.
"""
import csv
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

segcrush, cases = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
NUM = r"([-+]?[0-9.]+(?:e[-+]?[0-9]+)?)"
failures, checked, ran = [], 0, 0


def close(value, shown):
    """value rounds to the digits of the text `shown`"""
    mant = shown.lower().split("e")[0].lstrip("+-")
    exp = int(shown.lower().split("e")[1]) if "e" in shown.lower() else 0
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return abs(value - float(shown)) <= 0.5 * 10 ** (exp - decimals) * (1 + 1e-9)


def facts_of(path):
    lines = open(path).read().split("\n")
    facts, t_end, inside = [], None, False
    for k, line in enumerate(lines):
        if not line.startswith("#"):
            break
        if line.startswith("# Facts"):
            inside = True
            m = re.search(r"on a run to t = " + NUM, line)
            t_end = m.group(1) if m else None
            continue
        if inside and line.startswith("#   "):
            facts.append((k + 1, line[4:].strip()))
        elif inside and not line.startswith("#   "):
            inside = line.startswith("# ") and not facts  # the Facts line's own continuation
    return facts, t_end


def column_at(rows, names, t):
    at = [r for r in rows if abs(float(r["t"]) - t) <= 1e-9 * max(1, abs(t))]
    return at


for path in sorted(glob.glob(os.path.join(cases, "**", "*.yaml"), recursive=True)):
    facts, t_end = facts_of(path)
    if not facts:
        continue
    rel = os.path.relpath(path, os.path.dirname(cases))
    out = tempfile.mkdtemp(prefix="cases_test.")
    cmd = [segcrush, "run", path, "--out", out, "--quiet"] + (["--set", "time.t_end=" + t_end] if t_end else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    ran += 1
    if p.returncode != 0:
        failures.append("%s: the run exited %d: %s" % (rel, p.returncode, p.stderr.strip()))
        continue
    summary = json.load(open(os.path.join(out, "summary.json")))
    events = list(csv.DictReader(open(os.path.join(out, "events.csv")))) if os.path.exists(os.path.join(out, "events.csv")) else []
    column = list(csv.DictReader(open(os.path.join(out, "column.csv"))))
    for line, fact in facts:
        where = "%s:%d: %s" % (rel, line, fact)
        checked += 1
        m = re.fullmatch(r"steps: (\d+)", fact)
        if m:
            if summary["steps"] != int(m.group(1)):
                failures.append("%s: the run took %d steps" % (where, summary["steps"]))
            continue
        m = re.fullmatch(r"events\.csv rows: (\d+)", fact)
        if m:
            if len(events) != int(m.group(1)):
                failures.append("%s: events.csv has %d rows" % (where, len(events)))
            continue
        m = re.fullmatch(r"event (\d+): t " + NUM + r", (\S+), (\d+) cells?, volume " + NUM, fact)
        if m:
            k = int(m.group(1))
            if k > len(events):
                failures.append("%s: events.csv has only %d rows" % (where, len(events)))
                continue
            e = events[k - 1]
            if not (close(float(e["t"]), m.group(2)) and e["species"] == m.group(3) and int(e["cells"]) == int(m.group(4))
                    and close(float(e["volume_moved"]), m.group(5))):
                failures.append("%s: row %d is %s" % (where, k, dict(e)))
            continue
        m = re.fullmatch(r"(\S+?),? (depth mean|at the base|at the top) at t = " + NUM + ": " + NUM, fact)
        if m:
            name, what, t, shown = m.group(1), m.group(2), float(m.group(3)), m.group(4)
            at = column_at(column, None, t)
            if not at or name not in at[0]:
                failures.append("%s: no output at t = %g, or no species '%s'" % (where, t, name))
                continue
            at.sort(key=lambda r: float(r["z"]))
            vals = [float(r[name]) for r in at]
            v = sum(vals) / len(vals) if what == "depth mean" else vals[0] if what == "at the base" else vals[-1]
            if not close(v, shown):
                failures.append("%s: the run gives %.6g" % (where, v))
            continue
        failures.append("%s: not a fact this test knows how to check (see tests/cases_test.py)" % where)
    subprocess.run(["rm", "-rf", out])

print("cases_test: %d cases run, %d facts checked" % (ran, checked))
for f in failures:
    print("FAIL " + f)
if ran == 0:
    print("FAIL no case states facts (is CASES_DIR cases/?)")
sys.exit(1 if failures or ran == 0 else 0)
