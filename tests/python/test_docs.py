"""docs/python.md's worked example, run as a reader would from the top
directory (here a scratch directory holding a link to cases/): it must run,
draw its picture, and print the large grains' mean heights that each
member's column.csv gives when read independently, falling with P0 as the
page says."""
import csv
import os
import re
import subprocess
import sys

SOURCE = os.environ["SEGCRUSH_SOURCE"]


def example():
    with open(os.path.join(SOURCE, "docs", "python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    return blocks[-1]  # the worked example is the page's last Python block


def mean_height(column_csv, species, nz):
    with open(column_csv) as f:
        rows = list(csv.DictReader(f))
    last = rows[-nz:]
    w = [float(r[species]) for r in last]
    return sum(wi * float(r["z"]) for wi, r in zip(w, last)) / sum(w)


def test_worked_example(tmp_path):
    os.symlink(os.path.join(SOURCE, "cases"), tmp_path / "cases")
    (tmp_path / "example.py").write_text(example())
    out = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "p0_heights.png").stat().st_size > 10000
    printed = [float(h) for h in re.findall(r"mean height at t = 2 is ([0-9.]+)", out.stdout)]
    assert len(printed) == 3, out.stdout
    want = [mean_height(tmp_path / "out" / "p0" / "members" / m / "column.csv", "large", 20)
            for m in ("P0=0", "P0=0.25", "P0=0.5")]
    assert [round(w, 4) for w in want] == printed
    assert printed[0] > printed[1] > printed[2] > 0.5
    # the page quotes them to three digits
    quoted = "({:.3f}, {:.3f} and {:.3f} for P0".format(*printed)
    assert quoted in " ".join(open(os.path.join(SOURCE, "docs", "python.md")).read().split())
