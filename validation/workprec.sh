#!/usr/bin/env bash
# Accuracy against wall time, per method: workprec for a non-stiff case (the
# default 10-species scene) and a stiff one (cases/stiff/bi_P100_nz100.yaml,
# P0 = 100). Writes validation/out/workprec/{nonstiff,stiff}/ and RESULT.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/workprec
rm -rf "$out"
mkdir -p "$out"
"$seg" workprec cases/default.yaml --out "$out/nonstiff" --quiet --set solver.local_speed=field \
  --tols 1e-3,1e-4,1e-5,1e-6,1e-7 --ref-rtol 1e-10 --heun-dts 4 --repeats 3
# heun needs 8e5 steps at its limit here and erk 3e5: one step size, one repeat
"$seg" workprec cases/stiff/bi_P100_nz100.yaml --out "$out/stiff" --quiet \
  --tols 1e-3,1e-4,1e-5,1e-6,1e-7 --ref-rtol 1e-10 --heun-dts 1 --repeats 1
{
  echo "# Work-precision"
  echo
  echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); wall times are medians of 3 runs (stiff case: 1 run)"
  for k in nonstiff stiff; do
    echo
    echo "## $k ($(sed -n 's/.*"scene": "\(.*\)".*/\1/p' "$out/$k/workprec.json"))"
    echo
    echo "reference: $(tr -d '\n' < "$out/$k/workprec.json" | sed 's/.*"reference_check": \({[^}]*}\).*/\1/')"
    echo
    echo "| method | setting | err_max | err_rms | wall_s | rhs_evals | steps | newton_iters | near reference |"
    echo "|---|---|---|---|---|---|---|---|---|"
    tail -n +2 "$out/$k/workprec.csv" | awk -F, '{ printf "| %s | %s | %.3g | %.3g | %.4f | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9 ? "*" : "" }'
    echo
    echo "![$k]($k/workprec.png)"
  done
} > "$out/RESULT.md"
cat "$out/RESULT.md"
