"""The Python module against the command line and against itself: run()
equals the CLI's column.csv, load() equals run(), errors carry their
position and write nothing, a dict scene is the same scene, threads run
scenes at once with the GIL released, Ctrl-C stops a run like SIGINT,
fit() writes and returns what `segcrush fit` does.
Run by ctest (tests/CMakeLists.txt) with PYTHONPATH=build/python and
SEGCRUSH_CLI, SEGCRUSH_CASES set."""
import csv
import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest
import xarray as xr

import segcrush

CLI = os.environ["SEGCRUSH_CLI"]
CASES = os.environ["SEGCRUSH_CASES"]
BI = os.path.join(CASES, "thesis", "parity_bi.yaml")
QUAD = os.path.join(CASES, "thesis", "quad_breakage.yaml")
SHEARBOX = os.path.join(CASES, "thesis", "shearbox", "b.yaml")


def read_column(path):
    """column.csv with the csv module and float(): an independent reader."""
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def without_timings(ds):
    """attrs that differ between two runs of the same scene (wall clock) dropped"""
    return ds.assign_attrs({k: None for k in ds.attrs if "wall" in k or k.startswith("rhs_time")})


def test_run_equals_cli_column_csv(tmp_path):
    sets = ["time.t_end=0.5", "time.output_dt=0.05"]
    subprocess.run([CLI, "run", BI, "--quiet", "--out", str(tmp_path / "cli")]
                   + [a for s in sets for a in ("--set", s)], check=True)
    header, col = read_column(tmp_path / "cli" / "column.csv")
    ds = segcrush.run(BI, set={"time.t_end": 0.5, "time.output_dt": 0.05})
    assert ds.sizes == {"t": 11, "z": 20, "species": 2}
    assert list(ds.species.values) == header[2:] == ["large", "small"]
    assert list(ds.size.values) == [1.5, 1.0]
    nz = 20
    assert np.array_equal(ds.t.values, col[::nz, 0])
    assert np.abs(ds.z.values - col[:nz, 1]).max() == 0
    phi_cli = col[:, 2:].reshape(11, nz, 2)
    # the same objects in the same order: equal to the last bit (docs/python.md says so)
    assert np.array_equal(ds.phi.values, phi_cli), np.abs(ds.phi.values - phi_cli).max()
    assert ds.phi.attrs["units"] == "1" and ds.t.attrs["units"] == "1"
    with open(tmp_path / "cli" / "summary.json") as f:
        summary = json.load(f)
    assert ds.attrs["steps"] == summary["steps"] == 500
    assert ds.attrs["status"] == "completed" and ds.attrs["params.P0"] == 0.5


def test_run_writes_nothing_without_out(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    segcrush.run(BI, set={"time.t_end": 0.05, "output.dir": "would_be_here"})
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("fmt", ["csv", "netcdf", "both"])
def test_load_equals_run_with_events(tmp_path, fmt):
    ds = segcrush.run(QUAD, set={"time.t_end": 0.3, "output.format": fmt}, out=tmp_path / "q")
    assert (tmp_path / "q" / "summary.json").exists()
    assert (tmp_path / "q" / "run.nc").exists() == (fmt != "csv")
    xr.testing.assert_identical(without_timings(segcrush.load(tmp_path / "q")), without_timings(ds))
    # the events table against events.csv read independently
    with open(tmp_path / "q" / "events.csv") as f:
        rows = list(csv.DictReader(f))
    assert ds.sizes["event"] == len(rows) == 9
    assert [float(r["t"]) for r in rows] == list(ds.event_t.values)
    assert [r["species"] for r in rows] == list(ds.event_species.values)
    assert [float(r["volume_moved"]) for r in rows] == list(ds.event_volume.values)
    # breakage moves volume between species and keeps the total (model.md section 8)
    assert np.abs(ds.phi.sum("species") - 1).max() < 1e-12


def test_two_dimensional_grid(tmp_path):
    ds = segcrush.run(SHEARBOX, set={"time.t_end": 0.2, "output.format": "both"}, out=tmp_path / "b")
    assert ds.phi_field.dims == ("t", "x", "z", "species") and ds.sizes["x"] == 10
    assert np.allclose(ds.x.values, (np.arange(10) + 0.5) * 0.5)
    # the recorded column of an even nx is the mean of columns nx/2 - 1 and nx/2
    mean = (ds.phi_field.isel(x=4) + ds.phi_field.isel(x=5)) / 2
    assert np.abs(mean - ds.phi).max() < 1e-15
    xr.testing.assert_identical(without_timings(segcrush.load(tmp_path / "b")), without_timings(ds))


def test_physical_scene_has_dimensional_coordinates(tmp_path):
    scene = {"name": "phys", "species": {"sizes": [1.5, 1.0]}, "physical": {"s": 0.1, "T": 2, "c": 100, "rho": 1600},
             "grid": {"nz": 10}, "initial": {"phi": [0.5, 0.5]}, "time": {"t_end": 0.2, "output_dt": 0.1},
             "solver": {"method": "heun", "dt": 0.001}}
    ds = segcrush.run(scene, out=tmp_path / "p")
    assert ds.t_s.attrs["units"] == "s" and ds.z_m.attrs["units"] == "m"
    assert np.allclose(ds.t_s.values, ds.t.values * 2) and np.allclose(ds.z_m.values, ds.z.values * 0.1)
    assert abs(ds.attrs["params.C"] - 0.1 * 100 / (2 * 9.81)) < 1e-15  # eq. 2.25
    header, col = read_column(tmp_path / "p" / "column.csv")
    assert header[-2:] == ["t_s", "z_m"] and np.array_equal(ds.t_s.values, col[::10, -2])
    xr.testing.assert_identical(without_timings(segcrush.load(tmp_path / "p")), without_timings(ds))


def test_dict_and_text_scenes_equal_the_file(tmp_path):
    text = open(BI).read()
    scene = {"name": "thesis_parity_bi", "species": {"sizes": [1.5, 1.0], "names": ["large", "small"]},
             "flux": {"segregation": "pairwise", "pressure": "thesis"}, "params": {"C": 2, "D": 0.2, "P0": 0.5},
             "grid": {"nz": 20}, "initial": {"phi": [0.5, 0.5]}, "time": {"t_end": 5, "output_dt": 0.01},
             "solver": {"method": "heun", "dt": 0.001, "local_speed": "eigen"}}
    short = {"time.t_end": 0.2}
    a = segcrush.run(BI, set=short)
    b = segcrush.run(scene, set=short)
    c = segcrush.run(text, set=short)
    assert np.array_equal(a.phi.values, b.phi.values) and np.array_equal(a.phi.values, c.phi.values)
    assert a.attrs["scene"] == b.attrs["scene"] == "thesis_parity_bi"


def test_scene_errors_carry_position_and_write_nothing(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.run(BI, set={"params.nope": 1}, out=out)
    assert e.value.file == "--set params.nope" and (e.value.line, e.value.column) == (1, 1)
    assert "unknown key 'nope'" in e.value.message
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.run(BI, set={"params.C": "fast"}, out=out)
    assert "params.C must be a finite number (got 'fast')" in e.value.message
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.run("- a\n- b\n", out=out)
    assert (e.value.file, e.value.line, e.value.column) == ("<text>", 1, 1)
    assert "a scene is a mapping" in e.value.message
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.run({"name": "x", "species": {"sizes": [1, 2]}, "grid": {"nzz": 3}}, out=out)
    assert e.value.file == "<dict>" and e.value.line > 1 and "unknown key 'nzz'" in e.value.message
    with pytest.raises(segcrush.SceneError):
        segcrush.run(42)
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.run(str(tmp_path / "missing.yaml"))
    assert e.value.file == str(tmp_path / "missing.yaml")
    assert not out.exists()


def test_run_error_names_time_cell_species_and_keeps_output(tmp_path):
    # a first step of 0.01, beyond the stability limit that erk's later steps
    # are kept within (they average 1.7e-3 here), overshoots phi at the base
    bad = {"solver.method": "erk", "solver.rtol": 0.5, "solver.atol": 0.5, "solver.phi_tol": 0, "time.t_end": 2,
           "solver.dt": 0.01}
    with pytest.raises(segcrush.RunError) as e:
        segcrush.run(BI, set=bad, out=tmp_path / "f")
    err = e.value
    assert err.time == pytest.approx(0.01) and err.cell == 0 and err.species == "large"
    assert "out-of-range volume fraction" in str(err)
    # the output before the failure (t = 0): in the error's Dataset and in the directory
    assert err.dataset is not None and err.dataset.sizes["t"] == 1 and err.dataset.attrs["status"] == "failed"
    _, col = read_column(tmp_path / "f" / "column.csv")
    assert np.array_equal(np.unique(col[:, 0]), err.dataset.t.values)


def test_threads_run_at_once_with_the_gil_released():
    sets = [{"time.t_end": 40, "time.output_dt": 0.5, "params.P0": p} for p in (0.1, 0.2, 0.5)]
    alone = [segcrush.run(BI, set=s).phi.values for s in sets]
    results = [None] * 3
    ticks = []

    def work(k):
        results[k] = segcrush.run(BI, set=sets[k]).phi.values
    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for th in threads:
        th.start()
    while any(th.is_alive() for th in threads):  # Python keeps running meanwhile
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    for th in threads:
        th.join()
    for k in range(3):
        assert np.array_equal(results[k], alone[k])
    assert len(ticks) > 20, f"the main thread ran {len(ticks)} times during the runs: the GIL was held"


def test_keyboard_interrupt_stops_like_sigint_and_checkpoints(tmp_path):
    long = {"time.t_end": 1000, "output.checkpoint_every": 1, "output.format": "csv"}
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        segcrush.run(BI, set=long, out=tmp_path / "k")
    took = time.perf_counter() - t0
    timer.cancel()
    assert took < 30, f"the run went on for {took:.1f} s after Ctrl-C"
    with open(tmp_path / "k" / "summary.json") as f:
        summary = json.load(f)
    assert summary["status"] == "interrupted" and summary["signal"] == signal.SIGINT
    assert (tmp_path / "k" / "checkpoint.nc").exists()
    assert 0 < summary["final_time"] < 1000


def test_sweep_and_load_sweep(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text(open(BI).read())
    sw = tmp_path / "p0.yaml"
    sw.write_text("name: p0\nscene: base.yaml\nvary:\n  params.P0: [0.1, 0.5]\n")
    table, ds = segcrush.sweep(sw, set={"time.t_end": 0.2}, out=tmp_path / "s")
    assert list(table["status"]) == ["completed", "completed"]
    assert ds.sizes["member"] == 2 and list(ds["params.P0"].values) == [0.1, 0.5]
    for k, d in enumerate(table["dir"]):
        _, col = read_column(tmp_path / "s" / d / "column.csv")
        assert np.array_equal(ds.phi.isel(member=k).values, col[:, 2:].reshape(-1, 20, 2))
    again, ds2 = segcrush.load_sweep(tmp_path / "s")
    assert again.equals(table) and ds2.identical(ds)
    with pytest.raises(segcrush.SceneError) as e:
        bad = tmp_path / "bad.yaml"
        bad.write_text("name: bad\nscene: base.yaml\nvary:\n  params.Px: [1]\n")
        segcrush.sweep(bad, out=tmp_path / "b")
    assert e.value.file == str(bad) and e.value.line == 4
    assert not (tmp_path / "b").exists()


def test_fit_equals_the_cli(tmp_path):
    example = os.path.join(CASES, "fit", "fit.yaml")
    subprocess.run([CLI, "fit", example, "--quiet", "--out", str(tmp_path / "cli")], check=True)
    got = segcrush.fit(example, out=tmp_path / "py", jobs=2)
    assert got.pop("dir") == str(tmp_path / "py")
    with open(tmp_path / "cli" / "fit.json") as f:
        assert got == json.load(f)  # the same numbers to the last bit, with 1 and 2 workers
    assert (tmp_path / "py" / "fit.csv").read_bytes() == (tmp_path / "cli" / "fit.csv").read_bytes()
    assert got["status"] == "converged" and got["dof"] == 22
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(example).read().replace("bidisperse.yaml", os.path.join(CASES, "fit", "bidisperse.yaml"))
                   .replace("profiles.csv", os.path.join(CASES, "fit", "profiles.csv")).replace("method: lm", "method: nm"))
    with pytest.raises(segcrush.SceneError) as e:
        segcrush.fit(bad, out=tmp_path / "b")
    assert e.value.file == str(bad) and e.value.line == 9
    assert not (tmp_path / "b").exists()


def test_version_matches_the_cli():
    out = subprocess.run([CLI, "--version"], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "segcrush " + segcrush.__version__


def test_ctypes_layout_of_the_report_and_options():
    """The ctypes mirror of sc_run_options and sc_run_report against the C
    structs: a run's report read through it says what summary.json says."""
    import ctypes
    from segcrush import _capi
    sc = segcrush._Scene(BI, {"time.t_end": 0.1})
    stop = _capi.sig_atomic_t(0)
    opts = _capi.RunOptions(quiet=1, stop=ctypes.pointer(stop))
    rep, res, err = _capi.RunReport(), ctypes.c_void_p(), ctypes.create_string_buffer(4096)
    st = _capi.run_collect(sc.ptr, ctypes.byref(opts), 0, ctypes.byref(res), ctypes.byref(rep), err, len(err))
    summary = json.loads(_capi.results_summary(res).decode())
    _capi.results_free(ctypes.byref(res))
    sc.close()
    assert st == segcrush.SC_OK and rep.status == 0
    assert rep.steps == summary["steps"] == 100 and rep.t_final == summary["final_time"]
    assert rep.rhs_evals == summary["rhs_evals"] and rep.checkpoints == summary["checkpoints"] == 0
    assert rep.reason == b"completed" and rep.nterms == len(summary["rhs_time"]["share"])
    assert rep.term_names[0].value.decode() in summary["rhs_time"]["share"]


def test_observables_on_t_equal_the_cli_table(tmp_path):
    """the scene's observe: list as variables on t, to the bit of the CLI's
    observables.csv, its reductions in attrs as summary.json has them, and
    load() of the written directory identical to run()"""
    with open(os.path.join(CASES, "crushing", "load_triggered.yaml")) as f:
        text = f.read()
    text += ("observe:\n  - {name: dust_base, kind: phi, species: dust, z: 0.01}\n"
             "  - {name: coarse_height, kind: centroid, species: coarse}\n"
             "  - {name: coarse_load, kind: trigger, event: 0, species: coarse}\n")
    (tmp_path / "obs.yaml").write_text(text)
    subprocess.run([CLI, "run", str(tmp_path / "obs.yaml"), "--quiet", "--out", str(tmp_path / "cli"),
                    "--set", "time.t_end=0.4"], check=True)
    with open(tmp_path / "cli" / "observables.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "dust_base", "coarse_height", "coarse_load"]
    ds = segcrush.run(text, set={"time.t_end": 0.4})
    for k, name in enumerate(rows[0][1:]):
        assert ds[name].dims == ("t",)
        assert list(ds[name].values) == [float(r[1 + k]) for r in rows[1:]], name
    with open(tmp_path / "cli" / "summary.json") as f:
        summary = json.load(f)
    for name, red in summary["observables"].items():
        for key, value in red.items():
            assert ds.attrs["observables.%s.%s" % (name, key)] == value, (name, key)
    # the coarse trigger crosses 1 at t = 0.1975 (cases/crushing/load_triggered.yaml)
    assert ds.coarse_load.values[0] < 1 < ds.coarse_load.values[-1]
    written = segcrush.run(text, set={"time.t_end": 0.4}, out=tmp_path / "py")
    xr.testing.assert_identical(without_timings(segcrush.load(tmp_path / "py")), without_timings(written))
