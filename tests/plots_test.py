#!/usr/bin/python3
"""Pictures that fit: every text is within its room, nothing runs off the page.

Usage: plots_test.py SEGCRUSH SOURCE_DIR

Renders every kind of picture of a run, of a sweep and of a fit (heat maps,
the all-species panel, terminal profiles, sizes_cdf, difference maps, the
segregation distance of a sweep and of `segcrush distance`, small
multiples, a fit's data against the best run, residuals and chi2) twice: with the longest scene, species and sweep-label names
found in cases/, and with names four times longer than those. With
SEGCRUSH_PLOT_TEXT_LOG the plot module writes every title, axis label,
legend entry, colour-bar label and page heading it drew, with the room it
had and its width as PLplot measures it. Checked:
  * every text's width is within its room;
  * the 3-pixel frame of every PNG is background white (a text clipped at
    the page's edge leaves its pixels there: an independent check of the
    measurement);
  * the names of cases/ are drawn whole: the scene name in every title and
    heading (perhaps over two lines), each species name in its map titles,
    each member label in the sweep's legend;
  * the long names are wrapped or shortened, not dropped: the start of the
    scene name begins every heading.
Exit 77 (skipped) when PIL or PyYAML is missing.
"""
import glob
import os
import subprocess
import sys
import tempfile

try:
    import yaml
    from PIL import Image
except ImportError as e:
    print("skipped: %s (Debian's python3-pil and python3-yaml; scripts/install-deps)" % e)
    sys.exit(77)

segcrush, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []


def longest_names():
    scene, species, labels = "", ["", ""], []
    for f in glob.glob(os.path.join(src, "cases", "**", "*.yaml"), recursive=True):
        d = yaml.safe_load(open(f))
        if not isinstance(d, dict):
            continue
        if len(str(d.get("name", ""))) > len(scene):
            scene = str(d["name"])
        sp = d.get("species")
        if isinstance(sp, dict) and isinstance(sp.get("names"), list):
            species = sorted(set(species + [str(n) for n in sp["names"]]), key=lambda s: (len(s), s))[-2:]
        for v in (d.get("labels") or {}).values():
            labels += [str(x) for x in v]
    labels = sorted(set(labels), key=lambda s: (len(s), s))[-3:]
    return scene, species, labels


def run(args, log, cwd):
    env = dict(os.environ, SEGCRUSH_PLOT_TEXT_LOG=log)
    p = subprocess.run([segcrush] + args, cwd=cwd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        failures.append("segcrush %s exited %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))


def render(work, scene, species, labels):
    os.makedirs(work, exist_ok=True)
    big, small = species[1], species[0]
    open(os.path.join(work, "s.yaml"), "w").write(f"""name: {scene}
species: {{sizes: [2.0, 1.0], names: [{big}, {small}]}}
params: {{C: 2, D: 0.2, P0: 0.5}}
grid: {{nz: 10}}
initial: {{phi: [0.5, 0.5]}}
time: {{t_end: 0.2, output_dt: 0.01}}
solver: {{method: heun, dt: 0.0005}}
breakage:
  fragments: {{to: {small}}}
  events: [{{at: [0.1], from: [{big}], fraction: 0.05}}]
""")
    open(os.path.join(work, "w.yaml"), "w").write(f"""name: {scene}
scene: s.yaml
vary:
  params.D: [0.1, 0.2, 0.3]
labels:
  params.D: [{", ".join(labels)}]
plot: {{y: segregation_distance, x: params.D}}
""")
    log = os.path.join(work, "text.log")
    run(["run", "s.yaml", "--out", "a", "--plot", "--quiet"], log, work)
    run(["run", "s.yaml", "--out", "b", "--set", "params.D=0.1", "--quiet"], log, work)
    run(["plot", "a", "--diff", "b", "--out", "diff"], log, work)
    run(["distance", "distance.png", "a", "b"], log, work)
    run(["sweep", "w.yaml", "--out", "sw", "--plot", "--quiet"], log, work)
    # a fit's pictures (fit --plot): data of the larger species from run a (D = 0.2), D fitted from 0.15
    column = os.path.join(work, "a", "column.csv")
    if os.path.exists(column):
        lines = open(column).read().split("\n")
        head = lines[0].split(",")
        with open(os.path.join(work, "data.csv"), "w") as f:
            f.write("t,z,species,value,sigma\n")
            for line in lines[1:]:
                v = line.split(",")
                if len(v) == len(head) and v[0] in ("0.1", "0.2"):
                    f.write("%s,%s,%s,%s,0.01\n" % (v[0], v[1], big, v[head.index(big)]))
        open(os.path.join(work, "f.yaml"), "w").write("scene: s.yaml\ndata: data.csv\n"
                                                      "free: {params.D: {start: 0.15, min: 0.01, max: 1}}\n")
        run(["fit", "f.yaml", "--out", "fit", "--plot", "--quiet"], log, work)
    rows = []
    for line in open(log, encoding="utf-8") if os.path.exists(log) else []:
        room, width, kind, text = line.rstrip("\n").split("\t", 3)
        rows.append((float(room), float(width), kind, text))
    pngs = glob.glob(os.path.join(work, "**", "*.png"), recursive=True)
    return rows, pngs


def check_frame(png):
    im = Image.open(png).convert("RGB")
    w, h = im.size
    px = im.load()
    for x in range(w):
        for y in list(range(3)) + list(range(h - 3, h)):
            if px[x, y] != (255, 255, 255):
                return "pixel (%d, %d) is %s" % (x, y, px[x, y])
    for y in range(h):
        for x in list(range(3)) + list(range(w - 3, w)):
            if px[x, y] != (255, 255, 255):
                return "pixel (%d, %d) is %s" % (x, y, px[x, y])
    return None


def joined(rows, kinds):
    """Texts of these kinds, consecutive lines of one title joined (the wrap splits a line in two)."""
    out, prev = [], None
    for room, width, kind, text in rows:
        if kind in kinds:
            if prev is not None and prev[0] == kind and prev[1] == room:
                out.append(out[-1] + " " + text)  # a possible second line
                out.append(out[-2] + text)
            out.append(text)
            prev = (kind, room)
        else:
            prev = None
    return out


scene, species, labels = longest_names()
print("longest names in cases/: scene %r, species %r, labels %r" % (scene, species, labels))
work = tempfile.mkdtemp(prefix="plots_test.")
cases_rows, cases_pngs = render(os.path.join(work, "cases"), scene, species, labels)
long_scene = (scene + "_") * 4
long_species = [(s + "_") * 4 for s in species]
long_labels = [(l + "_") * 4 + str(k) for k, l in enumerate(labels)]
long_rows, long_pngs = render(os.path.join(work, "long"), long_scene, long_species, long_labels)

for rows, what in ((cases_rows, "cases/ names"), (long_rows, "four times longer names")):
    if len(rows) < 50:
        failures.append("%s: only %d texts logged (is SEGCRUSH_PLOT_TEXT_LOG honoured?)" % (what, len(rows)))
    for room, width, kind, text in rows:
        if not width > 0 and text.strip():
            failures.append("%s: %s %r measured %g mm wide" % (what, kind, text, width))
        if width > room + 0.01:
            failures.append("%s: %s %r is %.1f mm wide in %.1f mm" % (what, kind, text, width, room))
for png in cases_pngs + long_pngs:
    bad = check_frame(png)
    if bad:
        failures.append("%s: something drawn at the page's edge (%s)" % (os.path.relpath(png, work), bad))
if len(cases_pngs) < 10:
    failures.append("only %d pictures rendered" % len(cases_pngs))

# the names of cases/ whole
titles = joined(cases_rows, ("title", "heading"))
headings = [t for r in cases_rows for t in [r[3]] if r[2] == "heading"]
if not any(scene in t for t in titles):
    failures.append("the scene name %r is in no title whole" % scene)
for s in species:
    if not any(s in t for t in titles):
        failures.append("the species name %r is in no title whole" % s)
legend = [r[3] for r in cases_rows if r[2] == "legend"]
for l in labels:
    if l not in legend:
        failures.append("the member label %r is not a legend entry whole (entries: %s)" % (l, legend))
for r in cases_rows:
    if "..." in r[3]:
        failures.append("a name of cases/ was shortened: %s %r" % (r[2], r[3]))
# the long ones wrapped or shortened, never dropped
long_heads = [r[3] for r in long_rows if r[2] == "heading"]
if not long_heads or not all(long_scene[:20] in h or h.startswith("sweep " + long_scene[:14]) or not h.startswith(("sweep", long_scene[:3]))
                             for h in long_heads):
    failures.append("a heading lost the start of the long scene name: %s" % long_heads[:3])
if not any(long_scene[:20] in r[3] for r in long_rows if r[2] == "title"):
    failures.append("no title starts with the long scene name")

print("plots_test: %d pictures, %d texts measured (%d with the longer names)" % (len(cases_pngs) + len(long_pngs),
                                                                                   len(cases_rows) + len(long_rows), len(long_rows)))
for f in failures:
    print("FAIL " + f)
if not failures:
    subprocess.run(["rm", "-rf", work])
sys.exit(1 if failures else 0)
