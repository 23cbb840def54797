#!/usr/bin/python3
"""The stiff segcrush column as a SciPy user would write it (the baseline of bench/stiff_vs_scipy.py).

An independent NumPy implementation of the semi-discrete problem of
docs/model.md (sections 2, 3 and 5) for a single column in the `total`
pressure form:

    d phi_nu/dt + d/dz (g_nu - K_nu) = 0,   z in [0, 1], no flux at z = 0, 1,
    g_nu = (1/C) phi_nu (B phi)_nu                              (pairwise)
    K_nu = (D/C) dphi_nu/dz + (1/C)(P0 + 1 - z) d f^nu/dz,      f^nu = phi_nu (1 + (B phi)_nu)

discretised by the Kurganov-Tadmor central-upwind scheme of model.md
section 5 (minmod slopes, zero at the end cells; interface states divided by
their sum; local speed `eigen`, `gershgorin` or `field`; diffusive fluxes
from the cell states, the depth at the interface), integrated with
scipy.integrate.solve_ivp(method="BDF") and the block-banded Jacobian
sparsity (cell i depends on cells i-2 .. i+2), so that SciPy approximates the
Jacobian by grouped finite differences and factorises it with SuperLU.

It reads the scene YAML itself (the subset the stiff cases use; anything
else is refused) and applies `--set key.path=value` overrides like segcrush.

    scipy_column.py run SCENE [--set k=v]... [--rtol R] [--atol A] [--out column.csv]
    scipy_column.py check SCENE [--set k=v]... [--dump build/bench/rhs_dump]

`check` compares this right-hand side with segcrush's own (printed by
bench/rhs_dump.c at full precision) at the scene's initial state and at two
perturbed admissible states, for the scene and for each of its terms alone.
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np
import scipy
import scipy.sparse
import yaml
from scipy.integrate import solve_ivp


class SceneError(Exception):
    pass


# ---------------------------------------------------------------- the scene

def _set_path(tree, key, value):
    parts = key.split(".")
    node = tree
    for p in parts[:-1]:
        if not isinstance(node.get(p), dict):
            node[p] = {}
        node = node[p]
    node[parts[-1]] = value


def load_scene(path, sets=()):
    """The scene as a dict of the quantities the column needs (model.md defaults)."""
    with open(path) as f:
        tree = yaml.safe_load(f)
    for s in sets:
        if "=" not in s:
            raise SceneError(f"--set {s}: expected key.path=value")
        key, value = s.split("=", 1)
        _set_path(tree, key.strip(), yaml.safe_load(value))

    def get(section, key, default=None):
        return (tree.get(section) or {}).get(key, default)

    flux = tree.get("flux") or {}
    if flux.get("segregation", "pairwise") != "pairwise":
        raise SceneError(f"{path}: only flux.segregation: pairwise is implemented here")
    pressure = flux.get("pressure", "total")
    if pressure is False:  # YAML 1.1 reads a bare off as false; segcrush's scene reader keeps the word
        pressure = "off"
    if pressure not in ("total", "off"):
        raise SceneError(f"{path}: flux.pressure: {pressure} is not implemented here (total, off)")
    if flux.get("shear_rate_B") is not None:
        raise SceneError(f"{path}: flux.shear_rate_B is not implemented here")
    for section in ("velocity", "breakage", "physical"):
        if tree.get(section) is not None:
            raise SceneError(f"{path}: the '{section}' block is not implemented here")
    grid = tree.get("grid") or {}
    if grid.get("nx", 1) != 1:
        raise SceneError(f"{path}: only a single column (grid.nx = 1) is implemented here")

    sp = tree["species"]
    if "B" in sp:
        B = np.array(sp["B"], dtype=float)
        n = B.shape[0]
    else:
        d = np.array(sp["sizes"], dtype=float)
        law = sp.get("law") or {}
        alpha, s0 = float(law.get("alpha", 0.2)), float(law.get("s0", 4.0))
        # model.md section 2: B_num = sign(d_nu - d_mu) Bf(max/min), Bf(s) = alpha (s - s0)^2 (s - 1)
        ratio = np.maximum.outer(d, d) / np.minimum.outer(d, d)
        B = np.sign(np.subtract.outer(d, d)) * alpha * (ratio - s0) ** 2 * (ratio - 1)
        n = len(d)
    names = sp.get("names") or [f"s{k + 1}" for k in range(n)]

    nz = int(grid.get("nz"))
    init = tree["initial"]
    zc = (np.arange(nz) + 0.5) / nz
    if "phi" in init:
        phi0 = np.tile(np.array(init["phi"], dtype=float), (nz, 1))
    elif "layers" in init:
        phi0 = np.empty((nz, n))
        tops = np.array([L["top"] for L in init["layers"]], dtype=float)
        layer = np.searchsorted(tops, zc, side="right")  # the first layer whose top is above the centre
        for i in range(nz):
            phi0[i] = init["layers"][layer[i]]["phi"]
    else:
        raise SceneError(f"{path}: initial needs phi or layers here")
    if init.get("patches"):
        raise SceneError(f"{path}: initial.patches are not implemented here")

    t_end = float(get("time", "t_end"))
    output_dt = float(get("time", "output_dt"))
    nout = int(np.floor(t_end / output_dt * (1 + 1e-12)))
    times = [k * output_dt for k in range(nout + 1)]
    if t_end - times[-1] > 1e-12 * t_end:
        times.append(t_end)

    params = tree.get("params") or {}
    return {
        "name": tree.get("name", "scene"),
        "names": names,
        "n": n,
        "B": B,
        "C": float(params.get("C", 2.0)),
        "D": float(params.get("D", 0.0)),
        "P0": float(params.get("P0", 0.0)),
        "pressure": pressure,
        "local_speed": get("solver", "local_speed", "eigen"),
        "nz": nz,
        "phi0": phi0,
        "times": np.array(times),
    }


# ---------------------------------------------------------------- the operator

class Column:
    """R(t, y) of model.md section 5 for one column, y = phi.ravel() (cell after
    cell, all n species of a cell together). Works on a single state (N,) or
    on K states at once (N, K), for solve_ivp(vectorized=True)."""

    def __init__(self, sc):
        self.n, self.nz = sc["n"], sc["nz"]
        self.B = sc["B"]
        self.absB = np.abs(self.B)
        self.C, self.D, self.P0 = sc["C"], sc["D"], sc["P0"]
        self.pressure = sc["pressure"]
        self.speed = sc["local_speed"]
        if self.speed not in ("eigen", "gershgorin", "field"):
            raise SceneError(f"solver.local_speed: {self.speed} unknown")
        self.dz = 1.0 / self.nz
        zf = np.arange(1, self.nz) * self.dz  # the interior interfaces z_{i+1/2}
        self.depth = (self.P0 + 1 - zf)[None, :, None]  # overburden at the interfaces
        self.evals = 0  # states evaluated (a vectorised call of K states counts K)

    def _local_speed(self, x, Bx):
        """a(phi) for states x (..., n); Bx = x @ B^T."""
        C = self.C
        if self.speed == "field":
            # J ~ diag(w) + A, w = B phi / C, A = diag(sqrt phi) B diag(sqrt phi) / C:
            # |lambda|^2 <= max w^2 + ||A||_1^2
            sq = np.sqrt(np.maximum(x, 0))
            arow = sq * (sq @ self.absB.T)
            return np.sqrt(np.max(Bx * Bx, axis=-1) + np.max(arow, axis=-1) ** 2) / C
        J = (Bx[..., :, None] * np.eye(self.n) + x[..., :, None] * self.B) / C
        if self.speed == "gershgorin":
            return np.max(np.sum(np.abs(J), axis=-1), axis=-1)
        return np.max(np.abs(np.linalg.eigvals(J)), axis=-1)

    def __call__(self, t, y):
        single = y.ndim == 1
        K = 1 if single else y.shape[1]
        self.evals += K
        n, nz, dz = self.n, self.nz, self.dz
        phi = (y.reshape(nz, n) if single else y.T.reshape(K, nz, n)).reshape(K, nz, n)

        # 1. minmod slopes, zero in the end cells
        d = np.diff(phi, axis=1) / dz  # (K, nz-1, n): (phi_{i+1} - phi_i)/dz
        fwd, bwd = d[:, 1:], d[:, :-1]
        slope = np.zeros_like(phi)
        slope[:, 1:-1] = np.where(fwd * bwd > 0, np.sign(fwd) * np.minimum(np.abs(fwd), np.abs(bwd)), 0.0)
        # 2. interface states, each divided by its sum (total form)
        left = phi[:, :-1] + dz / 2 * slope[:, :-1]
        right = phi[:, 1:] - dz / 2 * slope[:, 1:]
        left = left / left.sum(axis=-1, keepdims=True)
        right = right / right.sum(axis=-1, keepdims=True)
        # 3.-4. local speed and central-upwind flux of g = phi (B phi)/C
        Bl, Br = left @ self.B.T, right @ self.B.T
        a = np.maximum(self._local_speed(left, Bl), self._local_speed(right, Br))[..., None]
        H = ((right * Br + left * Bl) / self.C) / 2 - a / 2 * (right - left)
        # 5. diffusive flux from the cell states, depth at the interface
        P = (self.D / self.C) * d
        if self.pressure == "total":
            f = phi * (1 + phi @ self.B.T)  # stress partition f^nu
            P = P + self.depth / self.C * np.diff(f, axis=1) / dz
        # 6. no flux through the base and the plate; 7. flux differences
        G = np.zeros((K, nz + 1, n))
        G[:, 1:-1] = P - H
        out = np.diff(G, axis=1) / dz
        return out.reshape(nz * n) if single else out.reshape(K, nz * n).T

    def jac_sparsity(self):
        """Block-banded: cell i depends on cells i-2 .. i+2, all species."""
        band = scipy.sparse.diags([np.ones(self.nz - abs(k)) for k in range(-2, 3)], range(-2, 3))
        return scipy.sparse.kron(band, np.ones((self.n, self.n)), format="csc")


# ---------------------------------------------------------------- integration

def integrate(sc, rtol, atol, vectorized=False, count_steps=False):
    """solve_ivp BDF with the sparsity; the outputs (nout, nz, n) at the scene's
    output times (t_eval, SciPy's dense output), and the statistics. wall_s
    is solve_ivp alone (not the imports, the scene or the sparsity pattern).
    vectorized=False is SciPy's default and measured faster here (the grouped
    finite differences then call the RHS once per group). count_steps keeps
    SciPy's dense output (OdeSolution.ts) to count the steps; leave it off
    when timing."""
    col = Column(sc)
    y0 = sc["phi0"].ravel()
    S = col.jac_sparsity()
    t0 = time.perf_counter()
    sol = solve_ivp(col, (0.0, sc["times"][-1]), y0, method="BDF", t_eval=sc["times"], rtol=rtol, atol=atol,
                    jac_sparsity=S, vectorized=vectorized, dense_output=count_steps)
    wall = time.perf_counter() - t0
    if sol.status != 0:
        raise RuntimeError(f"solve_ivp failed at rtol {rtol}: {sol.message}")
    out = sol.y.T.reshape(len(sc["times"]), sc["nz"], sc["n"])
    stats = {"wall_s": wall, "nfev": int(sol.nfev), "njev": int(sol.njev), "nlu": int(sol.nlu),
             "rhs_states": col.evals, "steps": len(sol.sol.ts) - 1 if count_steps else None}
    return out, stats


def write_column(path, sc, out):
    z = (np.arange(sc["nz"]) + 0.5) / sc["nz"]
    with open(path, "w") as f:
        f.write("t,z," + ",".join(sc["names"]) + "\n")
        for k, t in enumerate(sc["times"]):
            for i in range(sc["nz"]):
                f.write(",".join(repr(float(v)) for v in (t, z[i], *out[k, i])) + "\n")


# ---------------------------------------------------------------- the RHS check

def read_dump(text):
    """bench/rhs_dump.c's output: header values, B, and the states."""
    head, B, states, cur = {}, {}, {}, None
    for line in text.splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "state":
            cur = states.setdefault(w[1], {"t": float(w[2]), "y": [], "f": []})
        elif cur is not None:
            cur["y"].append(float(w[2]))
            cur["f"].append(float(w[3]))
        elif w[0] == "B":
            B[(int(w[1]), int(w[2]))] = float(w[3])
        elif w[0] in ("n", "m", "nz", "nx"):
            head[w[0]] = int(w[1])
        elif w[0] in ("C", "D", "P0"):
            head[w[0]] = float(w[1])
    n = head["n"]
    head["B"] = np.array([[B[(a, b)] for b in range(n)] for a in range(n)])
    for s in states.values():
        s["y"], s["f"] = np.array(s["y"]), np.array(s["f"])
    return head, states


def check(scene, sets, dump, quiet=False):
    """Max relative difference of this RHS from segcrush's, per state and variant.
    Returns the worst (scaled by max |f|) over everything."""
    say = (lambda *a: None) if quiet else print
    variants = [("scene as given", []),
                ("segregation only (pressure off, D 0)", ["flux.pressure=off", "params.D=0"]),
                ("diffusion only (B 0: sizes equal)", ["flux.pressure=off", "species.law.alpha=0"]),
                ("pressure only (D 0)", ["params.D=0"]),
                ("local speed eigen", ["solver.local_speed=eigen"]),
                ("local speed gershgorin", ["solver.local_speed=gershgorin"])]
    worst = 0.0
    say(f"{'variant':<38} {'state':<7} {'max|f|':>10} {'max|df|/max|f|':>15} {'max rel (|f|>1e-8 max)':>23}")
    for label, extra in variants:
        allsets = list(sets) + extra
        cmd = [dump, scene] + [a for s in allsets for a in ("--set", s)]
        text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        head, states = read_dump(text)
        sc = load_scene(scene, allsets)
        col = Column(sc)
        if head["m"] != sc["n"] or head["nz"] != sc["nz"]:
            raise RuntimeError(f"{label}: segcrush has m {head['m']}, nz {head['nz']}; here n {sc['n']}, nz {sc['nz']}")
        for key in ("C", "D", "P0"):
            if head[key] != sc[key]:
                raise RuntimeError(f"{label}: {key} differs: segcrush {head[key]!r}, here {sc[key]!r}")
        bdiff = np.max(np.abs(head["B"] - sc["B"]))
        if bdiff > 1e-15:
            raise RuntimeError(f"{label}: B differs by {bdiff:.3g} from segcrush's")
        if not np.array_equal(states["y0"]["y"], sc["phi0"].ravel()):
            raise RuntimeError(f"{label}: the initial state differs from segcrush's")
        for name, s in states.items():
            f = col(s["t"], s["y"])
            scale = np.max(np.abs(s["f"]))
            diff = np.abs(f - s["f"])
            rel = diff.max() / scale if scale > 0 else diff.max()
            big = np.abs(s["f"]) > 1e-8 * scale
            elem = np.max(diff[big] / np.abs(s["f"][big])) if big.any() else 0.0
            worst = max(worst, rel)
            say(f"{label:<38} {name:<7} {scale:10.3e} {rel:15.3e} {elem:23.3e}")
    return worst


# ---------------------------------------------------------------- command line

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="integrate a scene with SciPy BDF")
    r.add_argument("scene")
    r.add_argument("--set", action="append", default=[], dest="sets")
    r.add_argument("--rtol", type=float, default=1e-6)
    r.add_argument("--atol", type=float, default=1e-9)
    r.add_argument("--vectorized", action="store_true",
                   help="solve_ivp(vectorized=True): the finite-difference Jacobian in one call (slower here)")
    r.add_argument("--out", help="write column.csv (segcrush's layout) here")
    c = sub.add_parser("check", help="compare the RHS with segcrush's (bench/rhs_dump.c)")
    c.add_argument("scene")
    c.add_argument("--set", action="append", default=[], dest="sets")
    c.add_argument("--dump", default="build/bench/rhs_dump")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "check":
            print(f"numpy {np.__version__}, scipy {scipy.__version__}; {a.scene} {' '.join(a.sets)}")
            worst = check(a.scene, a.sets, a.dump)
            print(f"worst max|f_numpy - f_segcrush| / max|f_segcrush|: {worst:.3e}")
            return 0 if worst < 1e-12 else 1
        sc = load_scene(a.scene, a.sets)
        out, stats = integrate(sc, a.rtol, a.atol, vectorized=a.vectorized)
        stats["steps"] = integrate(sc, a.rtol, a.atol, vectorized=a.vectorized, count_steps=True)[1]["steps"]
        if a.out:
            write_column(a.out, sc, out)
        print(json.dumps(stats))
        return 0
    except (SceneError, OSError, KeyError) as e:
        print(f"scipy_column.py: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
