"""segcrush from Python: run a scene in this process and get an xarray.Dataset.

    import segcrush
    ds = segcrush.run("cases/thesis/parity_bi.yaml", set={"params.P0": 0.2})
    ds.phi.sel(species="large").plot()

run() calls libsegcrush.so (the same library the command line is built from)
and writes nothing unless out= asks for a run directory; load() reads a run
directory into the same Dataset; sweep() and load_sweep() do the same for a
sweep. docs/python.md describes the Dataset.
"""
import contextlib
import ctypes
import json
import os
import re
import signal
import threading

import numpy as np

from . import _capi
from ._capi import SC_ERR_IO, SC_ERR_RUN, SC_ERR_SCENE, SC_INTERRUPTED, SC_OK

__all__ = ["run", "load", "load_sweep", "sweep", "fit", "SceneError", "RunError", "__version__"]

__version__ = _capi.version().decode()

# Runs that write files go one at a time: run.nc and checkpoint.nc go
# through NetCDF and HDF5, which Debian builds without thread safety. Runs
# kept in memory go side by side.
_FILES_LOCK = threading.Lock()


class SceneError(ValueError):
    """A scene (or a set= key, or a sweep file) that cannot be run; nothing was written.

    file, line and column say where (line and column from 1; None when the
    error has no position), message what is wrong and what is allowed."""

    def __init__(self, text, file=None, line=None, column=None, message=None):
        super().__init__(text)
        self.file, self.line, self.column = file, line, column
        self.message = message if message is not None else text


class RunError(RuntimeError):
    """A run that went wrong. time, cell and species say where, when the
    library named them (else None); dataset holds the outputs reached, and
    with out= the run directory keeps what was written."""

    def __init__(self, text, time=None, cell=None, species=None, dataset=None, status=SC_ERR_RUN):
        super().__init__(text)
        self.time, self.cell, self.species = time, cell, species
        self.dataset, self.status = dataset, status


_POSITION = re.compile(r"^(.*?):(\d+):(\d+): (?:error: )?(.*)$", re.S)


def _scene_error(text):
    m = _POSITION.match(text)
    if not m:
        return SceneError(text)
    return SceneError(text, m.group(1), int(m.group(2)), int(m.group(3)), m.group(4))


def _run_error(text, dataset, status):
    def find(pattern, conv):
        m = re.search(pattern, text)
        return conv(m.group(1)) if m else None
    return RunError(text, time=find(r"\bat t = ([-+0-9.eE]+|nan|inf)", float), cell=find(r"\bin cell (\d+)", int),
                    species=find(r"\bspecies ([^\s,;()]+)", str), dataset=dataset, status=status)


def _yaml_value(v):
    """A set= value as the YAML text --set takes (floats as their shortest round-trip repr)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple, np.ndarray, dict)):
        return json.dumps(v.tolist() if isinstance(v, np.ndarray) else v)  # flow YAML
    raise SceneError(f"set: a value must be a number, a string, a list or a dict (got {type(v).__name__} {v!r})")


def _sets(set_):
    if set_ is None:
        return []
    if not isinstance(set_, dict):
        raise SceneError(f"set must be a dict of dotted keys (got {type(set_).__name__})")
    return [f"{k}={_yaml_value(v)}" for k, v in set_.items()]


def _scene_source(scene):
    """(path, text, origin) of a scene given as None (the default), a path, YAML text or a dict."""
    if scene is None:
        return None, None, None
    if isinstance(scene, dict):
        # JSON is flow YAML; one key a line so that errors point at a line
        return None, json.dumps(scene, indent=1), "<dict>"
    if isinstance(scene, os.PathLike):
        return os.fspath(scene), None, None
    if isinstance(scene, str):
        if "\n" in scene or (":" in scene and not os.path.exists(scene)):
            return None, scene, "<text>"
        return scene, None, None
    raise SceneError(f"a scene is a path, YAML text or a dict (got {type(scene).__name__})")


class _Scene:
    """A loaded scene (sc_scene), freed with the object."""

    def __init__(self, scene, set_=None):
        self.ptr = ctypes.c_void_p()
        path, text, origin = _scene_source(scene)
        sets = _sets(set_)
        arr = _capi.strings(sets)
        err = ctypes.create_string_buffer(8192)
        if path is not None and not os.path.isfile(path):
            raise SceneError(f"{path}: the scene file cannot be opened: "
                             + ("it is a directory" if os.path.isdir(path) else "no such file"), path, None, None)
        if text is not None:
            b = text.encode()
            st = _capi.scene_load_text(b, len(b), origin.encode(), arr, len(sets), ctypes.byref(self.ptr), err,
                                       len(err))
        else:
            st = _capi.scene_load(path.encode() if path else None, arr, len(sets), ctypes.byref(self.ptr), err,
                                  len(err))
        if st == SC_OK:
            st = _capi.scene_resolve_dt(self.ptr, err, len(err))
        if st != SC_OK:
            self.close()
            raise _scene_error(err.value.decode(errors="replace")) if st == SC_ERR_SCENE else \
                RuntimeError(err.value.decode(errors="replace"))
        p = self.ptr
        self.name = _capi.scene_name(p).decode()
        self.out_dir = _capi.scene_output_dir(p).decode()
        self.n, self.nz, self.nx = _capi.scene_species(p), _capi.scene_cells(p), _capi.scene_columns(p)
        self.names = [_capi.scene_species_name(p, k).decode() for k in range(self.n)]
        self.sizes = [_capi.scene_species_size(p, k) for k in range(self.n)]
        self.lx = _capi.scene_width(p)
        self.observables = [_capi.scene_observable_name(p, k).decode() for k in range(_capi.scene_observables(p))]
        ts, ls = ctypes.c_double(), ctypes.c_double()
        self.physical = bool(_capi.scene_scales(p, ctypes.byref(ts), ctypes.byref(ls)))
        self.time_scale, self.length_scale = ts.value, ls.value

    def close(self):
        if self.ptr:
            _capi.scene_free(ctypes.byref(self.ptr))

    def __del__(self):
        self.close()


def _interruptibly(work, stop):
    """work() in a thread while the main thread waits: Ctrl-C there sets
    *stop to SIGINT, as the command line's handler does, and the run
    finishes its step, checkpoints (when configured) and returns. Returns
    (result, interrupted). Off the main thread work() runs directly."""
    if threading.current_thread() is not threading.main_thread():
        return work(), False
    box = {}
    done = threading.Event()

    def target():
        try:
            box["result"] = work()
        except BaseException as e:  # handed to the caller
            box["error"] = e
        finally:
            done.set()
    th = threading.Thread(target=target, name="segcrush-run", daemon=True)
    th.start()
    interrupted = False
    # done's flag, not th.is_alive(): a KeyboardInterrupt inside Thread.join
    # can leave is_alive() False while the thread still runs. Timed waits:
    # Python runs its signal handlers between two, whichever thread the
    # signal reached.
    while not done.is_set():
        try:
            done.wait(0.05)
        except KeyboardInterrupt:
            stop.value = int(signal.SIGINT)
            interrupted = True
    if "error" in box:
        raise box["error"]
    return box["result"], interrupted


def run(scene=None, set=None, out=None, progress=False):
    """Runs a scene in this process and returns its outputs as an xarray.Dataset.

    scene: a path, YAML text or a dict (None: the built-in default scene).
    set: {dotted key: value} applied like --set (numbers, strings, lists).
    out: a directory to write the usual run directory into as well (else
    nothing is written). progress: the progress line on stderr.
    Raises SceneError (nothing written), RunError (the outputs reached in
    .dataset; with out= the directory keeps them) and, on Ctrl-C,
    KeyboardInterrupt after the run stopped as on SIGINT."""
    sets = dict(set or {})
    if out is not None:
        sets["output.dir"] = os.fspath(out)
    sc = _Scene(scene, sets)
    stop = _capi.sig_atomic_t(0)
    opts = _capi.RunOptions(quiet=0 if progress else 1, stop=ctypes.pointer(stop))
    report = _capi.RunReport()
    res = ctypes.c_void_p()
    err = ctypes.create_string_buffer(8192)

    def work():  # the GIL is released for the whole call (ctypes.CDLL)
        with _FILES_LOCK if out is not None else contextlib.nullcontext():
            return _capi.run_collect(sc.ptr, ctypes.byref(opts), 1 if out is not None else 0, ctypes.byref(res),
                                     ctypes.byref(report), err, len(err))
    try:
        st, interrupted = _interruptibly(work, stop)
        if st == SC_ERR_SCENE:
            raise _scene_error(err.value.decode(errors="replace"))
        ds = _dataset(sc, res) if res else None
    finally:
        if res:
            _capi.results_free(ctypes.byref(res))
        sc.close()
    if interrupted or st == SC_INTERRUPTED:
        raise KeyboardInterrupt
    if st != SC_OK:
        raise _run_error(err.value.decode(errors="replace") or report.reason.decode(errors="replace"), ds, st)
    return ds


# ---- the Dataset ----

def _array(ptr, shape):
    size = int(np.prod(shape))
    if size == 0 or not ptr:
        return np.zeros(shape)
    return np.ctypeslib.as_array(ptr, shape=(size,)).reshape(shape).copy()


def _flatten(d, prefix=""):
    """summary.json as flat attrs: nested keys joined by '.'; the species
    list (the coordinates hold it) and nulls left out."""
    out = {}
    for k, v in d.items():
        key = prefix + k
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        elif v is None or (key == "species" and isinstance(v, list)):
            continue
        else:
            out[key] = v
    return out


def _assemble(*, t, phi, names, sizes, nz, field=None, nx=1, lx=1.0, time_scale=0.0, length_scale=0.0,
              events=None, summary=None, observables=None):
    """The Dataset run() and load() both return."""
    import xarray as xr
    z = (np.arange(nz) + 0.5) * (1.0 / nz)  # as the writers compute it, to the bit
    coords = {
        "t": ("t", np.asarray(t, float), {"long_name": "non-dimensional time", "units": "1"}),
        "z": ("z", z, {"long_name": "height of the cell centre above the base (non-dimensional)", "units": "1"}),
        "species": ("species", np.array(names, dtype=object), {"long_name": "species name"}),
        "size": ("species", np.asarray(sizes, float), {"long_name": "grain diameter of the species (species.sizes)",
                                                       "units": "1"}),
    }
    if time_scale > 0:
        coords["t_s"] = ("t", np.asarray(t, float) * time_scale,
                         {"long_name": "time (physical.T times the non-dimensional time)", "units": "s"})
        coords["z_m"] = ("z", z * length_scale,
                         {"long_name": "height of the cell centre above the base (physical.s times z)", "units": "m"})
    data = {"phi": (("t", "z", "species"), phi, {"long_name": "solids volume fraction", "units": "1"})}
    if field is not None:
        x = (np.arange(nx) + 0.5) * (lx / nx)
        coords["x"] = ("x", x, {"long_name": "horizontal position of the cell centre (non-dimensional, periodic)",
                                "units": "1"})
        if time_scale > 0:
            coords["x_m"] = ("x", x * length_scale,
                             {"long_name": "horizontal position of the cell centre (physical.s times x)", "units": "m"})
        data["phi"][2]["comment"] = "the recorded (central) column; phi_field holds every column"
        data["phi_field"] = (("t", "x", "z", "species"), field,
                             {"long_name": "solids volume fraction, every cell", "units": "1"})
    if events is not None:
        et, kind, sp, cells, vol = events
        data["event_t"] = ("event", np.asarray(et, float), {"long_name": "time of the breakage event", "units": "1"})
        data["event_kind"] = ("event", np.array(kind, dtype=object), {"long_name": "kind of event"})
        data["event_species"] = ("event", np.array(sp, dtype=object), {"long_name": "the parent species"})
        data["event_cells"] = ("event", np.asarray(cells, np.int64), {"long_name": "cells the event acted on"})
        data["event_volume"] = ("event", np.asarray(vol, float),
                                {"long_name": "volume moved (depth-averaged volume fraction)", "units": "1"})
    for name, values in (observables or {}).items():
        # the scene's observe: list, each a variable on t (its reductions are in attrs, observables.NAME.*)
        data[name] = ("t", np.asarray(values, float), {"long_name": "observable of the scene's observe: list",
                                                       "units": "1"})
    return xr.Dataset(data, coords=coords, attrs=_flatten(summary or {}))


def _dataset(sc, res):
    no = _capi.results_outputs(res)
    t = _array(_capi.results_times(res), (no,))
    phi = _array(_capi.results_phi(res), (no, sc.nz, sc.n))
    field = None
    if sc.nx > 1:
        field = _array(_capi.results_field(res), (no, sc.nx, sc.nz, sc.n))  # column after column
    summary_text = _capi.results_summary(res).decode()
    summary = json.loads(summary_text) if summary_text else {}
    events = None
    if "breakage" in summary:
        rec = _capi.EventRecord()
        rows = []
        for i in range(_capi.results_events(res)):
            _capi.results_event(res, i, ctypes.byref(rec))
            rows.append((rec.t, rec.kind.decode(), sc.names[rec.species], rec.cells, rec.volume))
        events = tuple(map(list, zip(*rows))) if rows else ([], [], [], [], [])
    obs = None
    if sc.observables:
        values = _array(_capi.results_observables(res), (no, len(sc.observables)))
        obs = {name: values[:, k] for k, name in enumerate(sc.observables)}
    return _assemble(t=t, phi=phi, names=sc.names, sizes=sc.sizes, nz=sc.nz, field=field, nx=sc.nx, lx=sc.lx,
                     time_scale=sc.time_scale, length_scale=sc.length_scale, events=events, summary=summary,
                     observables=obs)


def _quiet_hdf5():
    """HDF5's automatic error printing off for this thread, as netCDF-C sets
    it in the thread that first used it: when a run in another thread loaded
    libnetcdf first, reading run.nc here would print HDF5's probing of
    optional attributes as errors."""
    try:
        h5 = ctypes.CDLL("libhdf5_serial.so.103", mode=os.RTLD_NOLOAD)
    except OSError:
        return
    h5.H5Eset_auto2.argtypes = [ctypes.c_int64, ctypes.c_void_p, ctypes.c_void_p]
    h5.H5Eset_auto2(0, None, None)  # H5E_DEFAULT


def load(dir):
    """A run directory (run.nc, or the CSVs) as the Dataset run() returns."""
    import pandas as pd
    dir = os.fspath(dir)
    with open(os.path.join(dir, "summary.json")) as f:
        summary = json.load(f)
    names = [s["name"] for s in summary["species"]]
    sizes = [s["size"] for s in summary["species"]]
    grid = summary.get("grid", {})
    nz, nx, lx = int(summary["nz"]), int(grid.get("nx", 1)), float(grid.get("lx", 1.0))
    n = len(names)
    time_scale = length_scale = 0.0
    field = None
    nc = os.path.join(dir, "run.nc")
    # run.nc when written (it holds a 2D grid's every column), else the CSVs
    # (shortest round-trip text: as exact)
    from_nc = os.path.exists(nc)
    if from_nc:
        _quiet_hdf5()
        import xarray as xr
        with xr.open_dataset(nc) as r:
            t = r["time"].values
            phi = r["phi"].transpose("time", "z", "species").values
            if "phi_field" in r:
                field = r["phi_field"].transpose("time", "x", "z", "species").values
            if "time_seconds" in r:
                ts, zm = r["time_seconds"].values, r["z_metres"].values
                time_scale = ts[-1] / t[-1] if len(t) and t[-1] else 0.0
                length_scale = zm[0] / r["z"].values[0]
    else:
        col = pd.read_csv(os.path.join(dir, "column.csv"), float_precision="round_trip")
        t = col["t"].values[::nz]
        phi = col[names].values.reshape(len(t), nz, n)
        if "t_s" in col:
            time_scale = col["t_s"].values[-1] / col["t"].values[-1]
            length_scale = col["z_m"].values[0] / col["z"].values[0]
        fpath = os.path.join(dir, "field.csv")
        if nx > 1 and os.path.exists(fpath):
            fc = pd.read_csv(fpath, float_precision="round_trip")
            field = fc[names].values.reshape(len(t), nx, nz, n)
    events = None
    epath = os.path.join(dir, "events.csv")
    if os.path.exists(epath):
        ev = pd.read_csv(epath, dtype={"kind": str, "species": str}, float_precision="round_trip")
        events = (ev["t"].values, list(ev["kind"]), list(ev["species"]), ev["cells"].values, ev["volume_moved"].values)
    obs = None
    opath = os.path.join(dir, "observables.csv")
    if os.path.exists(opath):
        oc = pd.read_csv(opath, float_precision="round_trip")
        obs = {name: oc[name].values for name in summary.get("observables", {})}
    ds = _assemble(t=t, phi=phi, names=names, sizes=sizes, nz=nz, field=field, nx=nx, lx=lx, time_scale=time_scale,
                   length_scale=length_scale, events=events, summary=summary, observables=obs)
    if time_scale > 0:  # the physical coordinates as written, not recomputed
        if from_nc:
            import xarray as xr
            with xr.open_dataset(nc) as r:
                ds = ds.assign_coords(t_s=("t", r["time_seconds"].values, ds.t_s.attrs),
                                      z_m=("z", r["z_metres"].values, ds.z_m.attrs))
        else:
            ds = ds.assign_coords(t_s=("t", col["t_s"].values[::nz], ds.t_s.attrs),
                                  z_m=("z", col["z_m"].values[:nz], ds.z_m.attrs))
    return ds


def _flow_value(text):
    """A sweep.csv value (flow YAML) as a number when it is one."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return text


def load_sweep(dir):
    """A sweep directory: (sweep.csv as a pandas DataFrame, the completed
    members as one Dataset with a member dimension, the varied keys as
    coordinates on it)."""
    import pandas as pd
    import xarray as xr
    dir = os.fspath(dir)
    table = pd.read_csv(os.path.join(dir, "sweep.csv"), dtype=str, keep_default_na=False)  # numbers below
    cols = list(table.columns)
    keys = cols[cols.index("member") + 1:cols.index("status")]
    # every outcome column is a number (the observables' NAME, NAME.min, ... included); an empty cell is NaN
    for c in cols[cols.index("status") + 1:]:
        if c not in ("reason", "dir"):
            table[c] = pd.to_numeric(table[c], errors="coerce")
    done = table[table["status"] == "completed"]
    members = [load(os.path.join(dir, d)) for d in done["dir"]]
    if not members:
        return table, None
    ds = xr.concat(members, dim="member", join="outer", coords="different", compat="equals",
                   combine_attrs="drop_conflicts")
    ds = ds.assign_coords(member=("member", list(done["member"])))
    for k in keys:
        ds = ds.assign_coords({k: ("member", [_flow_value(v) for v in done[k]])})
    return table, ds


def _run_file(entry, what, file, set, out, jobs, progress):
    """Calls sc_sweep_run or sc_fit (entry) on file as the command line
    does; returns the directory written. A refused file raises SceneError,
    Ctrl-C (SIGINT's stop flag) KeyboardInterrupt, an unwritable output
    OSError."""
    path = os.fspath(file)
    sets = _sets(set)
    arr = _capi.strings(sets)
    stop = _capi.sig_atomic_t(0)
    err = ctypes.create_string_buffer(8192)
    dirbuf = ctypes.create_string_buffer(4096)
    if not os.path.isfile(path):
        raise SceneError(f"{path}: the {what} file cannot be opened", path)

    def work():
        with _FILES_LOCK:
            return entry(path.encode(), arr, len(sets), os.fspath(out).encode() if out is not None else None,
                         int(jobs), 0 if progress else 1, ctypes.pointer(stop), dirbuf, len(dirbuf), err, len(err))
    rc, interrupted = _interruptibly(work, stop)
    if rc == 2:
        raise _scene_error(err.value.decode(errors="replace"))
    if interrupted or rc >= 128:
        raise KeyboardInterrupt
    if rc == 3:
        raise OSError(err.value.decode(errors="replace"))
    return dirbuf.value.decode()


def sweep(sweep_file, set=None, out=None, jobs=1, progress=False):
    """Runs a sweep file (docs/sweeps.md) like `segcrush sweep` and returns
    load_sweep() of what it wrote. A bad sweep raises SceneError (nothing
    written); failed members are in the table's status column; Ctrl-C stops
    the running members as SIGINT does and raises KeyboardInterrupt."""
    return load_sweep(_run_file(_capi.sweep_run, "sweep", sweep_file, set, out, jobs, progress))


def fit(fit_file, set=None, out=None, jobs=1, progress=False):
    """Runs a fit file (docs/fit.md) like `segcrush fit` and returns its
    fit.json as a dict, with "dir" the directory written (fit.json, fit.csv,
    residuals.csv, best/). A bad fit file, data file or scene raises
    SceneError (nothing written); a fit that failed or reached max_evals is
    returned (its "status" says which); Ctrl-C stops after the current
    evaluation as SIGINT does (the best so far written) and raises
    KeyboardInterrupt."""
    d = _run_file(_capi.fit_run, "fit", fit_file, set, out, jobs, progress)
    with open(os.path.join(d, "fit.json")) as f:
        result = json.load(f)
    result["dir"] = d
    return result
