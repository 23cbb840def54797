#!/usr/bin/env bash
# docs/examples/read_outputs.py against a real run: the numbers it prints from
# column.csv (pandas) and run.nc (xarray, .sel(species=...)) must agree with
# column.csv read by awk, and the picture must be written. Skips (exit 77)
# when Debian's python modules are missing (scripts/install-deps installs them).
set -uo pipefail
SEGCRUSH=$1
SRC=$2
PY=/usr/bin/python3
if ! "$PY" -c 'import pandas, xarray, netCDF4, matplotlib' 2> /dev/null; then
  echo "SKIP: $PY lacks pandas/xarray/netCDF4/matplotlib (run scripts/install-deps)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$SEGCRUSH" run "$SRC/cases/thesis/parity_tri.yaml" --quiet --out "$work/tri" \
  --set output.format=both --set time.t_end=0.5 --set time.output_dt=0.1 || { echo "FAIL: run"; exit 1; }
out=$("$PY" "$SRC/docs/examples/read_outputs.py" "$work/tri" S 2>&1) || { echo "FAIL: example: $out"; exit 1; }
echo "$out"
# independent: the last output's first and last rows of column.csv, column S (the 5th)
want=$(awk -F, 'NR > 1 { t = $1; if (t != last) { base = $5 } ; top = $5; last = t } END { printf "base %.6f, top %.6f", base, top }' "$work/tri/column.csv")
csv_line=$(grep '^column.csv:' <<< "$out")
nc_line=$(grep '^run.nc:' <<< "$out")
[[ "$csv_line" == *"$want"* ]] || { echo "FAIL: pandas read '$csv_line', awk '$want'"; exit 1; }
[[ "$nc_line" == *"$want (d = 1)"* ]] || { echo "FAIL: xarray read '$nc_line', awk '$want'"; exit 1; }
[ -s "$work/tri/profile_S.png" ] || { echo "FAIL: no picture"; exit 1; }
echo "PASS"
