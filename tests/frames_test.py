#!/usr/bin/python3
"""plot --frames: every K-th output of a 2D run as a PNG and all of them as
one animated GIF; the maps' x axis spans the box [0, lx]; each heading says
the plate velocity u_s(t).

Usage: frames_test.py SEGCRUSH

Checked, against numbers computed here and not by segcrush:
  * --every K gives ceil(nt / K) frames, the outputs 0, K, 2K, ... (their
    headings' times);
  * animation.gif, parsed block by block here (and read again by PIL), has
    one image per frame, each the PNG's size, and a logical screen of that size;
  * the x axis: a patch over x in [0, 1] of a box of lx = 2 ends half way
    across the map (were the axis the first to the last cell centre, or the
    last cell dropped, it would end elsewhere: 2/3 of the way with nx = 4);
  * each heading's u_s is U sin(pi t / T) at its time (a cyclic profile);
  * --every 0, -1 and x, and --every without --frames, exit 2 and write nothing.
Exit 77 (skipped) without PIL.
"""
import math
import os
import subprocess
import sys
import tempfile

try:
    from PIL import Image
except ImportError as e:
    print("skipped: %s (Debian's python3-pil; scripts/install-deps)" % e)
    sys.exit(77)

segcrush = os.path.abspath(sys.argv[1])
failures = []

SCENE = """name: frames
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 10, nx: 4, lx: 2}
initial: {phi: [0.5, 0.5], patches: [{x: [0, 1], z: [0, 1], phi: [0.8, 0.2]}]}
time: {t_end: 0.05, output_dt: 0.01}
solver: {method: heun, dt: 0.0002}
velocity: {profile: cyclic, U: 0.5, T: 0.08}
output: {field: true}
"""
U, T, NT = 0.5, 0.08, 6


def gif_blocks(path):
    """(logical screen width, height, [(left, top, w, h) per image]) read from the GIF's blocks"""
    b = open(path, "rb").read()
    if b[:6] not in (b"GIF87a", b"GIF89a"):
        raise ValueError("not a GIF")
    w, h, flags = b[6] | b[7] << 8, b[8] | b[9] << 8, b[10]
    p = 13 + (3 << ((flags & 7) + 1) if flags & 0x80 else 0)
    images = []
    while True:
        tag = b[p]
        if tag == 0x3B:  # trailer
            return w, h, images
        if tag == 0x21:  # extension: label, then data sub-blocks
            p += 2
        elif tag == 0x2C:  # image descriptor, local colour table, LZW code size, data sub-blocks
            left, top = b[p + 1] | b[p + 2] << 8, b[p + 3] | b[p + 4] << 8
            iw, ih, f = b[p + 5] | b[p + 6] << 8, b[p + 7] | b[p + 8] << 8, b[p + 9]
            images.append((left, top, iw, ih))
            p += 10 + (3 << ((f & 7) + 1) if f & 0x80 else 0) + 1
        else:
            raise ValueError("unknown block 0x%02x at byte %d" % (tag, p))
        while b[p]:
            p += b[p] + 1
        p += 1


def run(args, cwd, log=None):
    env = dict(os.environ)
    if log:
        env["SEGCRUSH_PLOT_TEXT_LOG"] = log
    return subprocess.run([segcrush] + args, cwd=cwd, env=env, capture_output=True, text=True)


def patch_edge_fraction(png):
    """where across the first map, left edge 0 and right edge 1, the patch's colour ends (a row mid-height)"""
    im = Image.open(png).convert("RGB")
    W, H = im.size
    px = im.load()
    y = H // 2
    # the image: the longest run of coloured pixels (not grey: neither the white page nor the black frame,
    # whose antialiased edge is grey) in the left half
    best, start = (0, 0), None
    for x in range(W // 2 + 1):
        c = px[x, y] if x < W // 2 else (255, 255, 255)
        coloured = max(c) - min(c) > 30
        if coloured and start is None:
            start = x
        if not coloured and start is not None:
            best = max(best, (x - start, start))
            start = None
    n, x0 = best
    x1 = x0 + n  # one past the last coloured pixel
    if n < 50:
        raise ValueError("no map found on row %d" % y)
    inside = px[x0 + 3, y]
    edge = next(x for x in range(x0 + 3, x1) if sum(abs(a - b) for a, b in zip(px[x, y], inside)) > 60)
    return (edge - x0) / (x1 - x0)


with tempfile.TemporaryDirectory() as work:
    open(os.path.join(work, "frames.yaml"), "w").write(SCENE)
    r = run(["run", "frames.yaml", "--out", "run", "--quiet"], work)
    if r.returncode:
        print(r.stderr)
        sys.exit(1)
    for every in (1, 2, 4):
        out = "f%d" % every
        log = os.path.join(work, out + ".log")
        r = run(["plot", "run", "--frames", "--every", str(every), "--out", out], work, log)
        if r.returncode:
            failures.append("--every %d: exit %d: %s" % (every, r.returncode, r.stderr))
            continue
        d = os.path.join(work, out, "frames")
        pngs = sorted(f for f in os.listdir(d) if f.endswith(".png"))
        want = -(-NT // every)
        if pngs != ["frame_%04d.png" % k for k in range(want)]:
            failures.append("--every %d: frames %s, want %d" % (every, pngs, want))
        size = Image.open(os.path.join(d, pngs[0])).size
        w, h, images = gif_blocks(os.path.join(d, "animation.gif"))
        if len(images) != want or (w, h) != size or any(im != (0, 0) + size for im in images):
            failures.append("--every %d: GIF %dx%d with images %s; PNG frames %s, %d of them" % (every, w, h, images, size, want))
        g = Image.open(os.path.join(d, "animation.gif"))
        if g.n_frames != want or g.size != size:
            failures.append("--every %d: PIL reads %d GIF frames of %s" % (every, g.n_frames, g.size))
        headings = [line.rstrip("\n").split("\t")[3] for line in open(log) if line.split("\t")[2] == "heading"]
        times = [every * j * 0.01 for j in range(want)]
        if len(headings) != want:
            failures.append("--every %d: %d headings for %d frames" % (every, len(headings), want))
        for text, t in zip(headings, times):
            us = U * math.sin(math.pi * t / T)
            tail = "t = %g, plate velocity u#ds#u = %.3g" % (t, us)
            if not text.endswith(tail):
                failures.append("--every %d: heading '%s' does not end with '%s'" % (every, text, tail))
    try:
        frac = patch_edge_fraction(os.path.join(work, "f1", "frames", "frame_0000.png"))
        if abs(frac - 0.5) > 0.01:
            failures.append("x axis: the patch x in [0, 1] of [0, 2] ends at %.3f of the map's width, not 0.5" % frac)
    except (ValueError, StopIteration) as e:
        failures.append("x axis: %s" % e)
    for args in (["--frames", "--every", "0"], ["--frames", "--every", "-1"], ["--frames", "--every", "x"],
                 ["--every", "2"], ["--frames", "--every"]):
        r = run(["plot", "run"] + args + ["--out", "bad"], work)
        if r.returncode != 2 or os.path.exists(os.path.join(work, "bad")) or "--every" not in r.stderr:
            failures.append("%s: exit %d, %s" % (" ".join(args), r.returncode, r.stderr.strip()))

for f in failures:
    print("FAIL:", f)
print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
