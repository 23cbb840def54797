#!/usr/bin/env bash
# A full disk (a 64 KiB tmpfs): the run stops with exit 3 and says which
# file and that the disk is full; every table is cut back to whole rows of
# its last complete output time (the same number of times in each);
# run.nc keeps its temporary name; summary.json is written (room for it is
# reserved at the start) and says why. Needs root to mount the tmpfs.
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
py=/usr/bin/python3
mnt=$(mktemp -d)
if ! mount -t tmpfs -o size=64k tmpfs "$mnt" 2>/dev/null; then
  echo "diskfull_test: cannot mount a tmpfs here (not root?): skipped"
  rmdir "$mnt"
  exit 77
fi
trap 'umount "$mnt"; rmdir "$mnt"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); printf 'FAIL: %s\n' "$*"; }
for fmt in csv both netcdf; do
  rm -rf "${mnt:?}"/*
  # Under the sanitizers: once HDF5 has refused to write on the full disk,
  # libnetcdf keeps its records of the file it could not close, and
  # LeakSanitizer reports them at exit. They are libnetcdf's; leaks stay
  # checked for the csv run.
  leak=()
  [ "$fmt" != csv ] && leak=(env "ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0")
  out=$("${leak[@]}" "$bin" run --out "$mnt/run" --quiet --set output.format=$fmt 2>&1)
  rc=$?
  [ "$rc" = 3 ] && ok || bad "$fmt: exit $rc, not 3: $out"
  case "$out" in *"$mnt/run/"*"No space left on device"*"the disk is full"*) ok ;; *) bad "$fmt: message: $out" ;; esac
  [ ! -e "$mnt/run/run.nc" ] && ok || bad "$fmt: an incomplete run.nc under its final name"
  if [ "$fmt" != csv ]; then [ -e "$mnt/run/run.nc.tmp" ] && ok || bad "$fmt: no run.nc.tmp kept"; fi
  $py - "$mnt/run" "$fmt" <<'PY' && ok || bad "$fmt: tables or summary.json wrong"
import csv, json, os, sys
d, fmt = sys.argv[1], sys.argv[2]
def whole(name):
    text = open(os.path.join(d, name)).read()
    assert text.endswith("\n"), name + " ends inside a row"
    rows = list(csv.reader(text.splitlines()))
    assert all(len(r) == len(rows[0]) for r in rows), name + " has a broken row"
    return rows[1:]
seg = whole("segregation.csv")
if fmt != "netcdf":
    col = whole("column.csv")
    assert len(col) == 20 * len(seg), "column.csv holds %d rows for %d output times" % (len(col), len(seg))
    assert col[-1][0] == seg[-1][0], "column.csv and segregation.csv end at different times"
def strict(x): raise ValueError(x)
s = json.load(open(os.path.join(d, "summary.json")), parse_constant=strict)
assert s["status"] == "failed" and s["exit_status"] == 3, s["status"]
assert "No space left on device" in s["reason"], s["reason"]
PY
done
# a checkpoint that does not fit: the system's cause, said once (not
# NetCDF's "HDF error" alone, nor "NetCDF: NetCDF:")
rm -rf "${mnt:?}"/*
head -c 16000 /dev/zero > "$mnt/fill"
out=$("$bin" run --out "$mnt/ck" --quiet --set time.t_end=0.02 --set output.checkpoint_every=0.01 2>&1)
rc=$?
[ "$rc" = 3 ] && ok || bad "checkpoint on a full disk: exit $rc, not 3: $out"
case "$out" in *"$mnt/ck/checkpoint.nc.tmp: writing the checkpoint failed: No space left on device"*"the disk is full"*) ok ;; *) bad "checkpoint on a full disk: message: $out" ;; esac
case "$out" in *"NetCDF: NetCDF"*) bad "checkpoint on a full disk: NetCDF named twice: $out" ;; *) ok ;; esac
echo "diskfull_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
