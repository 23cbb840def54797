#!/usr/bin/python3
"""Benchmark: segcrush imex and bdf against SciPy BDF at matched error.

For each stiff column (the same semi-discrete problem: bench/scipy_column.py,
checked against segcrush's RHS by `scipy_column.py check`):
  * the RHS check of scipy_column.py against bench/rhs_dump (when built);
  * a reference: segcrush bdf at rtol 1e-9, atol 1e-12 (and its distance from
    one at rtol 1e-10, atol 1e-13, which bounds what the errors below can mean);
  * each solver (SciPy BDF through solve_ivp with the Jacobian sparsity;
    segcrush imex; segcrush bdf) over a tolerance ladder rtol = 1e-2 .. 1e-9,
    once for each atol of --atols (`rel`: atol = 1e-3 rtol; a number: that
    atol at every rung; a setting two ladders share is run once), the same
    for all three; err = max |phi - phi_ref| over every
    output time (every output_dt, t = 0 included), cell and species; wall
    time the min of --repeats runs (SciPy: solve_ivp in this process;
    segcrush: the `segcrush run ... --quiet` process as seen from here, and
    summary.json's wall_seconds, the simulation inside it). A solver's ladder
    stops once two consecutive rungs are below the smallest target (tighter
    rungs cost more), unless --full;
  * for each target error (1e-4, 1e-6) the cheapest run of each solver
    reaching it (by its in-process time, over all its ladders) and the ratios
    SciPy / segcrush; and the same for the cheapest rung from which every
    tighter rung of its ladder reaches the target too (the error need not
    fall monotonically with rtol, so the first can be a lucky rung).

usage: bench/stiff_vs_scipy.py [SEGCRUSH] [--repeats 3] [--full] [--cases bi,ten400,ten200]
                               [--solvers scipy,imex,bdf] [--atols rel,1e-9,1e-6,1e-5]
SEGCRUSH defaults to build/segcrush (e.g. /work/main/build/segcrush for
another build). Run from the repository root; uses /usr/bin/python3 with
Debian's python3-scipy (scripts/install-deps).
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy

sys.dont_write_bytecode = True  # no bench/__pycache__ in the tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scipy_column  # noqa: E402

CASES = {
    "bi": ("cases/stiff/bi_P100_nz100.yaml", []),
    "ten400": ("cases/stiff/ten_P100_nz400.yaml", []),
    "ten200": ("cases/stiff/ten_P100_nz400.yaml", ["grid.nz=200"]),
}
TARGETS = [1e-4, 1e-6]


def ladder(atol_spec):
    """The (rtol, atol) rungs: rtol = 1e-k, k = 2 .. 9, and atol = 1e-(k+3)
    for `rel`, else the number given. Decimal literals, so that the rtol 1e-9
    rung of `rel` is exactly the reference's setting."""
    return [(float(f"1e-{k}"), float(f"1e-{k + 3}") if atol_spec == "rel" else float(atol_spec)) for k in range(2, 10)]


def read_column(path, nz, n):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    t = data[::nz, 0]
    return t, data[:, 2:2 + n].reshape(len(t), nz, n)


class Segcrush:
    def __init__(self, binary, work):
        self.binary, self.work, self.count = binary, work, 0

    def run(self, scene, sets, method, rtol, atol):
        """One CLI run: (outputs, cli wall, summary)."""
        self.count += 1
        out = os.path.join(self.work, f"run{self.count}")
        cmd = [self.binary, "run", scene, "--out", out, "--quiet",
               "--set", f"solver.method={method}", "--set", f"solver.rtol={rtol!r}", "--set", f"solver.atol={atol!r}"]
        for s in sets:
            cmd += ["--set", s]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            shutil.rmtree(out, ignore_errors=True)
            return None, wall, {"reason": (p.stderr.strip() or f"exit {p.returncode}").splitlines()[-1]}
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        t, phi = read_column(os.path.join(out, "column.csv"), summary["grid"]["nz"], len(summary["species"]))
        shutil.rmtree(out)
        return (t, phi), wall, summary


def err_max(a, ref):
    return float(np.max(np.abs(a - ref))) if a.shape == ref.shape else float("inf")


def reuse(done, key, atol_spec, rows):
    """A rung another ladder already ran (the same solver, rtol and atol) is
    taken from it, not run again: the picks over all ladders then choose
    among distinct settings, each measured once."""
    if key not in done:
        return False
    rows.append(dict(done[key], atols=atol_spec))
    return True


def ladder_segcrush(sx, scene, sets, method, ref_t, ref, repeats, full, atol_spec, done):
    rows = []
    for rtol, atol in ladder(atol_spec):
        if reuse(done, (method, rtol, atol), atol_spec, rows):
            if not full and settled(rows):
                break
            continue
        walls, inproc, res, summ = [], [], None, None
        for _ in range(repeats):
            r, w, s = sx.run(scene, sets, method, rtol, atol)
            if r is None:
                summ = s
                break
            res, summ = r, s
            walls.append(w)
            inproc.append(s.get("wall_seconds", float("nan")))
        if res is None:
            rows.append({"solver": method, "atols": atol_spec, "rtol": rtol, "atol": atol, "failed": summ["reason"]})
            continue
        t, phi = res
        if not np.allclose(t, ref_t, rtol=0, atol=1e-12):
            raise RuntimeError(f"{method} rtol {rtol}: output times differ from the reference's")
        it = summ["integrator"]
        rows.append({"solver": method, "atols": atol_spec, "rtol": rtol, "atol": atol, "err": err_max(phi, ref),
                     "wall": min(inproc),
                     "cli": min(walls), "steps": summ["steps"], "rhs": summ["rhs_evals"], "newton": it["newton_iters"],
                     "setups": it["linear_solver_setups"], "jac": it["jacobian_evals"],
                     "lu": it["klu_factorizations"]})
        done[(method, rtol, atol)] = rows[-1]
        if not full and settled(rows):
            break
    return rows


def settled(rows):
    """The early stop: the last two rungs both below the smallest target."""
    ok = [("failed" not in r) and r["err"] <= min(TARGETS) for r in rows[-2:]]
    return len(ok) == 2 and all(ok)


def ladder_scipy(sc, ref_t, ref, repeats, full, atol_spec, done):
    rows = []
    if not np.allclose(sc["times"], ref_t, rtol=0, atol=1e-12):
        raise RuntimeError("scipy: the output times differ from the reference's")
    for rtol, atol in ladder(atol_spec):
        if reuse(done, ("scipy", rtol, atol), atol_spec, rows):
            if not full and settled(rows):
                break
            continue
        walls, out, st = [], None, None
        try:
            steps = scipy_column.integrate(sc, rtol, atol, count_steps=True)[1]["steps"]  # untimed
            for _ in range(repeats):
                out, st = scipy_column.integrate(sc, rtol, atol)
                walls.append(st["wall_s"])
        except RuntimeError as e:
            rows.append({"solver": "scipy", "atols": atol_spec, "rtol": rtol, "atol": atol, "failed": str(e)})
            continue
        rows.append({"solver": "scipy", "atols": atol_spec, "rtol": rtol, "atol": atol, "err": err_max(out, ref),
                     "wall": min(walls),
                     "cli": None, "steps": steps, "rhs": st["rhs_states"], "newton": None, "setups": st["nlu"],
                     "jac": st["njev"], "lu": st["nlu"], "nfev": st["nfev"]})
        done[("scipy", rtol, atol)] = rows[-1]
        if not full and settled(rows):
            break
    return rows


def fmt(v, spec):
    return format("-", ">" + spec.split(".")[0].rstrip("df")) if v is None else format(v, spec)


def print_rows(rows):
    print(f"  {'solver':<6} {'ladder':>6} {'rtol':>7} {'atol':>7} {'err_max':>10} {'wall_s':>8} {'cli_s':>7} "
          f"{'steps':>6} {'rhs':>6} {'newton':>6} {'setups':>6} {'jac':>4} {'lu':>5}")
    for r in rows:
        if "failed" in r:
            print(f"  {r['solver']:<6} {r['atols']:>6} {r['rtol']:7.0e} {r['atol']:7.0e} failed: {r['failed']}")
            continue
        print(f"  {r['solver']:<6} {r['atols']:>6} {r['rtol']:7.0e} {r['atol']:7.0e} {r['err']:10.3e} {r['wall']:8.4f} "
              f"{fmt(r['cli'], '7.3f')} {fmt(r['steps'], '6d')} {r['rhs']:6d} {fmt(r['newton'], '6d')} "
              f"{r['setups']:6d} {r['jac']:4d} {r['lu']:5d}")


def cheapest(rows, target):
    ok = [r for r in rows if "failed" not in r and r["err"] <= target]
    return min(ok, key=lambda r: r["wall"]) if ok else None


def robust(rows, target):
    """The cheapest rung from which every tighter rung of its ladder reaches
    the target too (errors need not fall monotonically with rtol); the
    cheapest such rung over the ladders."""
    ok = []
    for spec in dict.fromkeys(r["atols"] for r in rows):
        for r in reversed([r for r in rows if r["atols"] == spec]):  # tightest first
            if "failed" in r or r["err"] > target:
                break
            ok.append(r)
    return min(ok, key=lambda r: r["wall"]) if ok else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("segcrush", nargs="?", default="build/segcrush")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--full", action="store_true", help="run every rung of every ladder")
    ap.add_argument("--cases", default="bi,ten400,ten200")
    ap.add_argument("--solvers", default="scipy,imex,bdf")
    ap.add_argument("--atols", default="rel,1e-9,1e-6,1e-5",
                    help="one rtol ladder per entry: rel (atol = 1e-3 rtol) or an atol for every rung")
    ap.add_argument("--dump", default=None, help="rhs_dump for the RHS check (default: beside SEGCRUSH, bench/rhs_dump)")
    a = ap.parse_args()
    atol_specs = a.atols.split(",")
    for spec in atol_specs:
        if spec != "rel":
            try:
                if not (math.isfinite(float(spec)) and float(spec) > 0):
                    raise ValueError
            except ValueError:
                print(f"stiff_vs_scipy: --atols: {spec!r} is neither rel nor a positive number", file=sys.stderr)
                return 2
    if len(set(atol_specs)) != len(atol_specs):
        print(f"stiff_vs_scipy: --atols: {a.atols!r} names a ladder twice", file=sys.stderr)
        return 2
    if not os.access(a.segcrush, os.X_OK):
        print(f"stiff_vs_scipy: {a.segcrush} is not an executable segcrush", file=sys.stderr)
        return 2
    version = subprocess.run([a.segcrush, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"segcrush {a.segcrush} ({version}); numpy {np.__version__}, scipy {scipy.__version__}; "
          f"python {sys.version.split()[0]}")
    print(f"atol ladders {', '.join('1e-3 rtol' if s == 'rel' else s for s in atol_specs)} for every solver; "
          f"wall: min of {a.repeats}; load: {os.getloadavg()}")
    work = tempfile.mkdtemp(prefix="stiff_vs_scipy.")
    sx = Segcrush(a.segcrush, work)
    summary, solvers = [], a.solvers.split(",")
    t_start = time.perf_counter()
    try:
        for key in a.cases.split(","):
            scene, sets = CASES[key]
            sc = scipy_column.load_scene(scene, sets)
            print(f"\n{key}: {scene} {' '.join('--set ' + s for s in sets)} (n {sc['n']}, nz {sc['nz']}, "
                  f"P0 {sc['P0']:g}, D {sc['D']:g}, C {sc['C']:g}, {len(sc['times'])} outputs to t = "
                  f"{sc['times'][-1]:g}); load {os.getloadavg()[0]:.2f}")
            dump = a.dump or os.path.join(os.path.dirname(a.segcrush), "bench", "rhs_dump")
            if os.access(dump, os.X_OK):
                worst = scipy_column.check(scene, sets, dump, quiet=True)
                print(f"  RHS check against {dump} (3 states x 6 variants, scipy_column.py check): "
                      f"max |f_numpy - f_segcrush| / max |f_segcrush| = {worst:.2e}")
                if worst > 1e-12:
                    raise RuntimeError(f"{key}: the NumPy RHS is not segcrush's ({worst:.3g})")
            else:
                print(f"  RHS check skipped: no {dump}")
            r, w, s = sx.run(scene, sets, "bdf", 1e-9, 1e-12)
            r2, _, s2 = sx.run(scene, sets, "bdf", 1e-10, 1e-13)
            if r is None or r2 is None:
                raise RuntimeError(f"{key}: reference run failed: {(s if r is None else s2)['reason']}")
            ref_t, ref = r
            if not np.array_equal(ref[0], sc["phi0"]):
                raise RuntimeError(f"{key}: segcrush's initial state differs from scipy_column's")
            print(f"  reference bdf rtol 1e-9 atol 1e-12: {s['steps']} steps, {s['wall_seconds']:.3f} s; "
                  f"max difference from rtol 1e-10: {err_max(r2[1], ref):.2e}")
            rows, done = [], {}
            for spec in atol_specs:
                if "scipy" in solvers:
                    rows += ladder_scipy(sc, ref_t, ref, a.repeats, a.full, spec, done)
                for method in ("imex", "bdf"):
                    if method in solvers:
                        rows += ladder_segcrush(sx, scene, sets, method, ref_t, ref, a.repeats, a.full, spec, done)
            print_rows(rows)
            for target in TARGETS:
                for pick, how in ((cheapest, "cheapest"), (robust, "robust")):
                    best = {k: pick([r for r in rows if r["solver"] == k], target) for k in ("scipy", "imex", "bdf")}
                    summary.append((how, key, target, best))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for how, title in (("cheapest", "the cheapest run reaching each target"),
                       ("robust", "the cheapest run from which every tighter rung reaches the target too")):
        print(f"\n{title} (in-process time; segcrush CLI in brackets) and SciPy / segcrush")
        print_summary([s[1:] for s in summary if s[0] == how], solvers)
    print(f"\ntotal {time.perf_counter() - t_start:.0f} s; load {os.getloadavg()}")
    return 0


def print_summary(summary, solvers):
    print(f"{'case':<7} {'target':>6}  {'scipy':>23}  {'imex':>32}  {'bdf':>32}  {'scipy/imex':>16}  {'scipy/bdf':>16}")
    for key, target, best in summary:
        cells = []
        for k in ("scipy", "imex", "bdf"):
            b = best[k]
            if k not in solvers:
                cells.append("not run")
            elif b is None:
                cells.append("not reached")
            elif k == "scipy":
                cells.append(f"{b['wall']:.3f} s @{b['rtol']:.0e},{b['atol']:.0e}")
            else:
                cells.append(f"{b['wall']:.3f} ({b['cli']:.3f}) s @{b['rtol']:.0e},{b['atol']:.0e}")
        ratios = []
        for k in ("imex", "bdf"):
            if best["scipy"] and best[k]:
                ratios.append(f"{best['scipy']['wall'] / best[k]['wall']:.1f}x ({best['scipy']['wall'] / best[k]['cli']:.1f}x)")
            else:
                ratios.append("-")
        print(f"{key:<7} {target:6.0e}  {cells[0]:>23}  {cells[1]:>32}  {cells[2]:>32}  {ratios[0]:>16}  {ratios[1]:>16}")


if __name__ == "__main__":
    sys.exit(main())
