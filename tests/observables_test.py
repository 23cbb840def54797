#!/usr/bin/python3
"""Observables (scene key observe:) against hand computations.

Usage: observables_test.py SEGCRUSH

Every kind is computed again here from what the run wrote (column.csv,
field.csv, triggers.csv, segregation.csv) by the definitions of
docs/scenes.md and docs/verification.md, and compared with observables.csv
to 1e-12; every reduction in summary.json is computed again from the
series. A 2D box checks phi at a given x and the box means; a resumed run
gives the uninterrupted one's table and reductions; bad observe: lists are
refused with their position, exit 2 and nothing written.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

segcrush = os.path.abspath(sys.argv[1])
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def table(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    def value(v):
        try:
            return float(v)
        except ValueError:
            return v  # a name (triggers.csv's kind and species) or an empty field
    return rows[0], [[value(v) for v in r] for r in rows[1:]]


def run(scene, out, *extra):
    with open(out + ".yaml", "w") as f:
        f.write(scene)
    return subprocess.run([segcrush, "run", out + ".yaml", "--out", out, "--quiet", *extra],
                          capture_output=True, text=True)


COLUMN = """name: obs
species: {sizes: [2.0, 1.6, 1.3, 1.0], names: [coarse, medium, fine, dust]}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 40}
initial: {phi: [0.4, 0.3, 0.2, 0.1]}
time: {t_end: 1, output_dt: 0.05}
solver: {method: imex, rtol: 1e-6, atol: 1e-9}
breakage:
  fragments: {to: dust}
  events:
    - {when: load, species: [coarse, medium], strength: {sigma_ref: 5.36}, fraction: 0.05}
observe:
  - {name: dust_base, kind: phi, species: dust, z: 0.02}
  - {name: dust_face, kind: phi, species: 4, z: 0.5}
  - {name: coarse_top, kind: mean, species: coarse, z: [0.81, 1.0]}
  - {name: dust_height, kind: centroid, species: dust}
  - {name: seg, kind: segregation_distance}
  - {name: coarse_mass, kind: mass, species: coarse}
  - {name: medium_load, kind: trigger, event: 0, species: medium}
"""


def by_hand_column(col, nz, names, t):
    """every observable of COLUMN at time t from column.csv's rows (t, z, phi...)"""
    rows = [r for r in col if r[0] == t]
    assert len(rows) == nz, (t, len(rows))
    phi = {s: [r[2 + k] for r in rows] for k, s in enumerate(names)}
    dz = 1 / nz
    # the band [0.81, 1]: cell 32 (0.8 .. 0.825) counts 0.015 of its 0.025
    w = [max(0.0, min((i + 1) * dz, 1.0) - max(i * dz, 0.81)) for i in range(nz)]
    return {
        "dust_base": phi["dust"][int(0.02 * nz)],
        "dust_face": phi["dust"][20],  # z = 0.5 is the bottom face of cell 20: the cell holding it
        "coarse_top": sum(p * wi for p, wi in zip(phi["coarse"], w)) / 0.19,
        "dust_height": sum(p * (i + 0.5) * dz for i, p in enumerate(phi["dust"])) / sum(phi["dust"]),
        "coarse_mass": sum(phi["coarse"]) * dz,
    }


def reductions(t, v):
    """final, min, max, t_min, t_max (first time reached), t90 by the definition in docs/verification.md"""
    final = v[-1]
    imin = min(range(len(v)), key=lambda k: (v[k], k))
    imax = min(range(len(v)), key=lambda k: (-v[k], k))
    band = 0.1 * abs(final - v[0])
    k90 = next(k for k in range(len(v)) if all(abs(x - final) <= band for x in v[k:]))
    return {"final": final, "min": v[imin], "max": v[imax], "t_min": t[imin], "t_max": t[imax], "t90": t[k90]}


with tempfile.TemporaryDirectory() as work:
    os.chdir(work)
    # ---- a column: every kind, every reduction ----
    r = run(COLUMN, "col")
    check(r.returncode == 0, "column run: %s" % r.stderr)
    head, obs = table("col/observables.csv")
    check(head == ["t", "dust_base", "dust_face", "coarse_top", "dust_height", "seg", "coarse_mass", "medium_load"],
          "observables.csv header %s" % head)
    chead, col = table("col/column.csv")
    names = chead[2:]
    _, seg = table("col/segregation.csv")
    _, trig = table("col/triggers.csv")
    worst = 0
    for row in obs:
        t = row[0]
        want = by_hand_column(col, 40, names, t)
        want["seg"] = next(s[1] for s in seg if s[0] == t)
        # medium's criterion: the largest load over strength, as triggers.csv has it (its row 1 of 2 per output)
        want["medium_load"] = [x for x in trig if x[0] == t][1][4]
        for k, name in enumerate(head[1:]):
            worst = max(worst, abs(row[1 + k] - want[name]))
            check(abs(row[1 + k] - want[name]) <= 1e-12, "%s at t = %s: %r, by hand %r" % (name, t, row[1 + k], want[name]))
    print("column: %d outputs x %d observables, largest difference from the hand computation %.2g" % (len(obs), len(head) - 1, worst))
    summary = json.load(open("col/summary.json"))["observables"]
    check(list(summary) == head[1:], "summary.json observables in the observe: order: %s" % list(summary))
    ts = [r[0] for r in obs]
    for k, name in enumerate(head[1:]):
        want = reductions(ts, [r[1 + k] for r in obs])
        for key, value in want.items():
            check(summary[name][key] == value, "%s.%s: %r, from the series %r" % (name, key, summary[name][key], value))
    # the series moves: t90 is neither the first nor always the last time for the dust at the base
    check(0 < summary["dust_base"]["t90"] < 1, "dust_base.t90 %r" % summary["dust_base"]["t90"])

    # ---- run.nc: every observable a variable on the time dimension, the same doubles ----
    r = run(COLUMN + "output: {format: both}\n", "colnc")
    check(r.returncode == 0, "run with run.nc: %s" % r.stderr)
    import xarray
    with xarray.open_dataset("colnc/run.nc") as ds:
        for k, name in enumerate(head[1:]):
            check(ds[name].dims == ("time",) and list(ds[name].values) == [row[1 + k] for row in obs],
                  "run.nc's %s is not observables.csv's column" % name)

    # ---- resumed: the same table and reductions as the uninterrupted run ----
    r1 = run(COLUMN.replace("t_end: 1,", "t_end: 0.5,") + "output: {format: both}\n", "half", "--checkpoint-every", "0.5")
    r2 = subprocess.run([segcrush, "resume", "half", "--set", "time.t_end=1", "--quiet"], capture_output=True, text=True)
    check(r1.returncode == 0 and r2.returncode == 0, "run to 0.5 and resume: %s %s" % (r1.stderr, r2.stderr))
    _, resumed = table("half/observables.csv")
    check(len(resumed) == len(obs), "resumed observables.csv has %d rows, the run %d" % (len(resumed), len(obs)))
    with xarray.open_dataset("half/run.nc") as ds:
        for k, name in enumerate(head[1:]):
            check(list(ds[name].values) == [row[1 + k] for row in resumed], "resumed run.nc's %s" % name)
    rsum = json.load(open("half/summary.json"))["observables"]
    rts = [r[0] for r in resumed]
    for k, name in enumerate(head[1:]):
        want = reductions(rts, [r[1 + k] for r in resumed])
        check(rsum[name] == want, "resumed %s: summary %r, from its table %r" % (name, rsum[name], want))

    # ---- a 2D box: phi at x from field.csv, box means ----
    BOX = """name: box
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.1, P0: 0.2}
grid: {nz: 10, nx: 4, lx: 2}
initial:
  phi: [0.5, 0.5]
  patches: [{x: [0, 0.5], z: [0, 0.5], phi: [0.9, 0.1]}]
velocity: {profile: plug, U: 0.5}
time: {t_end: 0.2, output_dt: 0.05}
solver: {method: erk, rtol: 1e-8, atol: 1e-11}
output: {field: true}
observe:
  - {name: large_patch, kind: phi, species: large, z: 0.25, x: 0.3}
  - {name: large_mid, kind: phi, species: large, z: 0.25}
  - {name: large_low, kind: mean, species: large, z: [0, 0.5]}
  - {name: large_mass, kind: mass, species: large}
  - {name: large_height, kind: centroid, species: large}
"""
    r = run(BOX, "box")
    check(r.returncode == 0, "box run: %s" % r.stderr)
    head, obs = table("box/observables.csv")
    _, field = table("box/field.csv")  # t, column, cell, x, z, phi...
    _, col = table("box/column.csv")
    for row in obs:
        t = row[0]
        cells = [f for f in field if f[0] == t]
        L = {(int(f[1]), int(f[2])): f[5] for f in cells}
        want = {
            "large_patch": L[(0, 2)],  # x = 0.3 in column 0 of 4 over lx = 2; z = 0.25 in cell 2
            "large_mid": [c for c in col if c[0] == t][2][2],  # the recorded (central) column's cell 2
            "large_low": sum(L[(j, i)] for j in range(4) for i in range(5)) / 20,
            "large_mass": sum(L.values()) * 0.1 / 4,
            "large_height": sum(L[(j, i)] * (i + 0.5) * 0.1 for j in range(4) for i in range(10)) / sum(L.values()),
        }
        for k, name in enumerate(head[1:]):
            check(abs(row[1 + k] - want[name]) <= 1e-12, "box %s at t = %s: %r, by hand %r" % (name, t, row[1 + k], want[name]))
    print("box: %d outputs x %d observables checked against field.csv" % (len(obs), len(head) - 1))

    # ---- bad observe: lists: the position, exit 2, nothing written ----
    bad = [
        ("{name: a, kind: phi, species: gravel, z: 0.5}", "no species 'gravel'"),
        ("{name: a, kind: phi, species: dust, z: 1.5}", "z must be >= 0 and <= 1 (got 1.5)"),
        ("{name: a, kind: mean, species: dust, z: [0.5, 0.5]}", "empty band"),
        ("{name: a, kind: mass, species: dust}, {name: b, kind: seg}", "'seg' is not allowed (allowed: phi|mean|"),
        ("{name: a, kind: mass, species: dust}, {name: a, kind: segregation_distance}", "names must differ"),
        ("{name: dust, kind: segregation_distance}", "is a species name"),
        ("{name: t, kind: segregation_distance}", "the time column"),
        ("{name: phi, kind: segregation_distance}", "is a variable of run.nc"),
        ("{name: a, kind: trigger, event: 0, species: dust}", "does not watch dust"),
        ("{name: a, kind: centroid, species: dust, z: 0.5}", "takes no z"),
    ]
    for item, message in bad:
        scene = COLUMN[: COLUMN.index("observe:")] + "observe: [" + item + "]\n"
        r = run(scene, "bad")
        check(r.returncode == 2 and message in r.stderr and "bad.yaml:" in r.stderr and not os.path.exists("bad"),
              "bad observe %s: rc %d, %s" % (item, r.returncode, r.stderr.strip()))

print("observables_test: %d failed" % len(failures))
sys.exit(1 if failures else 0)
