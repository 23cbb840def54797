"""Benchmark (not a test): what segcrush.run() costs beyond the same run in
C in the same library (docs/performance.md, "The Python module").

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [rounds] [--set key=value]...

Each round runs the scene (default: the built-in default scene) once with
build/bench/bench_api (sc_run_to in memory, the scene loaded beforehand)
and once with segcrush.run() (the scene loaded, run, outputs copied into
numpy, the Dataset built), alternately, so that both see the same load on a
shared machine. Prints wall and CPU time (best and median of the rounds)
and the ratios run() / C."""
import os
import statistics
import subprocess
import sys
import time

import segcrush  # noqa: E402  (PYTHONPATH=build/python)
import xarray  # noqa: F401  imported before timing, as a notebook has it

here = os.path.dirname(os.path.abspath(__file__))
bench_api = os.path.join(os.path.dirname(segcrush._capi.library_path), "bench", "bench_api")


def main(argv):
    rounds = int(argv[0]) if argv and argv[0].isdigit() else 7
    rest = argv[1:] if argv and argv[0].isdigit() else argv
    sets = {}
    for i in range(0, len(rest) - 1, 2):
        if rest[i] == "--set":
            k, v = rest[i + 1].split("=", 1)
            sets[k] = v
    setargs = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    segcrush.run(set=sets)  # warm: the library's pages, the modules imported
    c_wall, c_cpu, py_wall, py_cpu = [], [], [], []
    for _ in range(rounds):
        out = subprocess.run([bench_api, "-", "1"] + setargs, check=True, capture_output=True, text=True).stdout
        w, c = map(float, out.split())
        c_wall.append(w)
        c_cpu.append(c)
        w0, c0 = time.perf_counter(), time.process_time()
        ds = segcrush.run(set=sets)
        py_wall.append(time.perf_counter() - w0)
        py_cpu.append(time.process_time() - c0)
    print(f"scene {ds.attrs['scene']}: {ds.sizes['t']} outputs of {ds.sizes['z']} x {ds.sizes['species']}, "
          f"{ds.attrs['steps']} steps; {rounds} rounds; load {os.getloadavg()[0]:.2f}")
    for name, c, p in (("wall", c_wall, py_wall), ("cpu", c_cpu, py_cpu)):
        print(f"{name}: C best {min(c):.4f} s median {statistics.median(c):.4f} s; "
              f"run() best {min(p):.4f} s median {statistics.median(p):.4f} s; "
              f"ratio best {min(p) / min(c):.3f} median {statistics.median(p) / statistics.median(c):.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
