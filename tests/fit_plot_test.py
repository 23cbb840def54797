#!/usr/bin/python3
"""segcrush fit --plot: the numbers the pictures are drawn from, and the pictures.

Usage: fit_plot_test.py SEGCRUSH SOURCE_DIR

The pictures are drawn from residuals.csv, fit.csv and best/ alone, so their
numbers are checked there, independently of the fit's own code:
  * every row of residuals.csv recomputed from the data file and
    best/column.csv (the cell holding z at the output at t): the model value,
    the residual (model - value) / sigma, and sum residual^2 = fit.json's chi2;
  * the chi2 picture's points: fit.csv has one row per evaluation, and its
    smallest chi2 is fit.json's;
  * one fit_t<T>.png per observed time, residuals.png and chi2.png, and the
    terminal names each of them;
  * each picture is drawn (its frame white; a good share of it non-white;
    the data's colour, the first Okabe-Ito one, on the data pictures) and
    every text the plot module logged (SEGCRUSH_PLOT_TEXT_LOG) within its
    room.
For observables data the same with best/observables.csv and
fit_observables.png. Exit 77 (skipped) when PIL is missing.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

try:
    from PIL import Image
except ImportError as e:
    print("skipped: %s (Debian's python3-pil; scripts/install-deps)" % e)
    sys.exit(77)

segcrush, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []
work = tempfile.mkdtemp(prefix="fit_plot_test.")


def fail(msg):
    failures.append(msg)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#") and line.strip()))


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def fit(args, out):
    log = os.path.join(work, out + ".log")
    env = dict(os.environ, SEGCRUSH_PLOT_TEXT_LOG=log)
    p = subprocess.run([segcrush, "fit"] + args + ["--out", os.path.join(work, out), "--plot"], env=env,
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail("segcrush fit %s exited %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    texts = []
    if os.path.exists(log):
        for line in open(log, encoding="utf-8"):
            room, width, kind, text = line.rstrip("\n").split("\t", 3)
            texts.append((float(room), float(width), kind, text))
    return os.path.join(work, out), p.stderr, texts


def check_picture(png, data_colour):
    if not os.path.exists(png):
        fail("%s not drawn" % png)
        return
    im = Image.open(png).convert("RGB")
    w, h = im.size
    px = im.load()
    frame = [(x, y) for x in range(w) for y in (0, 1, 2, h - 3, h - 2, h - 1)]
    frame += [(x, y) for y in range(h) for x in (0, 1, 2, w - 3, w - 2, w - 1)]
    if any(px[p] != (255, 255, 255) for p in frame):
        fail("%s: something drawn at the page's edge" % png)
    colours = im.getcolors(maxcolors=1 << 20)
    inked = sum(n for n, c in colours if c != (255, 255, 255))
    if inked < 0.01 * w * h:
        fail("%s: only %d of %d pixels drawn" % (png, inked, w * h))
    # the first species' (or observable's) colour, Okabe-Ito orange (230, 159, 0), on its data pictures
    orange = sum(n for n, (r, g, b) in colours if r > 200 and 120 < g < 190 and b < 90)
    if data_colour and orange < 100:
        fail("%s: %d pixels in the first series' colour" % (png, orange))


def check_texts(texts, what):
    if len(texts) < 10:
        fail("%s: only %d texts logged" % (what, len(texts)))
    for room, width, kind, text in texts:
        if width > room + 0.01:
            fail("%s: %s %r is %.1f mm wide in %.1f mm" % (what, kind, text, width, room))


# ---- profiles: the worked example ----
d, stderr, texts = fit([os.path.join(src, "cases", "fit", "fit.yaml"), "-j", "2"], "profiles")
res = rows(os.path.join(d, "residuals.csv"))
data = rows(os.path.join(src, "cases", "fit", "profiles.csv"))
column = rows(os.path.join(d, "best", "column.csv"))
fj = json.load(open(os.path.join(d, "fit.json")))
nz = sum(1 for r in column if float(r["t"]) == 0)
if len(res) != len(data) or len(res) != 24:
    fail("residuals.csv has %d rows for %d data" % (len(res), len(data)))
chi2 = 0.0
for r, dat in zip(res, data):
    t, z = float(dat["t"]), float(dat["z"])
    cell = min(int(z * nz), nz - 1)
    at = [c for c in column if close(float(c["t"]), t, 1e-9)]
    if len(at) != nz:
        fail("best/column.csv has %d rows at t = %g, not %d" % (len(at), t, nz))
        continue
    model = float(at[cell][dat["species"]])
    resid = (model - float(dat["value"])) / float(dat["sigma"])
    chi2 += resid * resid
    if int(r["cell"]) != cell or not close(float(r["model"]), model) or not close(float(r["residual"]), resid, 1e-9):
        fail("residuals.csv row %s: cell %s model %s residual %s; recomputed %d %r %r" % (dict(r), r["cell"], r["model"],
                                                                                           r["residual"], cell, model, resid))
if not close(chi2, fj["chi2"], 1e-9):
    fail("sum of the recomputed residuals^2 %r, fit.json chi2 %r" % (chi2, fj["chi2"]))
runs = rows(os.path.join(d, "fit.csv"))
c2 = [float(r["chi2"]) for r in runs if r["chi2"]]
if len(runs) != fj["evaluations"] or min(c2) != fj["chi2"]:
    fail("fit.csv: %d rows for %d evaluations; smallest chi2 %r, fit.json %r" % (len(runs), fj["evaluations"], min(c2), fj["chi2"]))
times = sorted({float(r["t"]) for r in data})
pngs = ["fit_t%.10g.png" % t for t in times] + ["residuals.png", "chi2.png"]
if sorted(os.listdir(os.path.join(d, "plots"))) != sorted(pngs):
    fail("plots/ holds %s, expected %s" % (sorted(os.listdir(os.path.join(d, "plots"))), sorted(pngs)))
for p in pngs:
    check_picture(os.path.join(d, "plots", p), p != "chi2.png")
    if p not in stderr:
        fail("the terminal does not name %s: %s" % (p, stderr))
check_texts(texts, "profiles")

# ---- observables data ----
obs_dir = os.path.join(work, "obs_case")
os.makedirs(obs_dir)
shutil.copy(os.path.join(src, "cases", "fit", "bidisperse.yaml"), obs_dir)
with open(os.path.join(obs_dir, "bidisperse.yaml"), "a") as f:
    f.write("observe: [{name: rise_of_the_large_grains, kind: centroid, species: large}]\n")
truth = subprocess.run([segcrush, "run", os.path.join(obs_dir, "bidisperse.yaml"), "--out", os.path.join(obs_dir, "truth"),
                        "--quiet"], capture_output=True, text=True)
if truth.returncode:
    fail("the truth run: %s" % truth.stderr)
else:
    with open(os.path.join(obs_dir, "obs.csv"), "w") as f:
        f.write("t,observable,value\n")
        for r in rows(os.path.join(obs_dir, "truth", "observables.csv")):
            if float(r["t"]) > 0:
                f.write("%s,rise_of_the_large_grains,%s\n" % (r["t"], r["rise_of_the_large_grains"]))
    with open(os.path.join(obs_dir, "fit.yaml"), "w") as f:
        f.write("scene: bidisperse.yaml\nobservables: obs.csv\nfree:\n  params.D: {start: 0.05, min: 0.001, max: 1.0}\n")
    d, stderr, texts = fit([os.path.join(obs_dir, "fit.yaml")], "observables")
    res = rows(os.path.join(d, "residuals.csv"))
    model = {r["t"]: float(r["rise_of_the_large_grains"]) for r in rows(os.path.join(d, "best", "observables.csv"))}
    for r in res:
        m = model.get(r["t"])
        if m is None or not close(float(r["model"]), m) or not close(float(r["residual"]), m - float(r["value"]), 1e-9):
            fail("observables residuals.csv row %s against best/observables.csv %r" % (dict(r), m))
    pngs = ["fit_observables.png", "residuals.png", "chi2.png"]
    if sorted(os.listdir(os.path.join(d, "plots"))) != sorted(pngs):
        fail("observables: plots/ holds %s" % sorted(os.listdir(os.path.join(d, "plots"))))
    for p in pngs:
        check_picture(os.path.join(d, "plots", p), p != "chi2.png")
    check_texts(texts, "observables")

for f in failures:
    print("FAIL " + f)
if not failures:
    print("fit_plot_test: residuals.csv recomputed, %d pictures checked" % 9)
    shutil.rmtree(work)
sys.exit(1 if failures else 0)
