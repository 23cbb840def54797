#!/usr/bin/env bash
# Order (in)dependence (thesis section 4.5): the 10-species broad-spectrum
# case run with its species listed largest-first (as the thesis numbers them,
# and as cases/thesis/ lists them) and smallest-first, in the thesis' pressure
# form and in the total form. Reports the max difference of
# each pair (species matched by name) and draws the difference maps.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/order_dependence
rm -rf "$out"
mkdir -p "$out"
scene=cases/thesis/ten_broad_D0.1_P0.1.yaml
# the same species smallest first (s1 is the largest in both)
ascending=(--set 'species.sizes=[1, 1.1, 1.3875, 1.675, 1.9625, 2.25, 2.5375, 2.825, 3.1125, 3.4]'
           --set 'species.names=[s10, s9, s8, s7, s6, s5, s4, s3, s2, s1]')
# the largest max |a - b| over matching columns of two column.csv files
maxdiff() {
  awk -F, 'NR == FNR { if (FNR == 1) for (k = 1; k <= NF; k++) col[$k] = k; else for (k = 1; k <= NF; k++) a[FNR, k] = $k; next }
           FNR == 1 { for (k = 3; k <= NF; k++) map[k] = col[$k]; next }
           { for (k = 3; k <= NF; k++) { d = $k - a[FNR, map[k]]; if (d < 0) d = -d; if (d > m) m = d } }
           END { printf "%.3g", m }' "$1" "$2"
}
{
  echo "# Order (in)dependence: $scene"
  echo
  echo "Species listed largest-first (as in the thesis) and smallest-first; max over t, z and species of the difference."
  echo
  echo "| pressure form | max difference | picture |"
  echo "|---|---|---|"
  for form in thesis total; do
    "$seg" run "$scene" --quiet --out "$out/$form/as_listed" --set flux.pressure=$form
    "$seg" run "$scene" --quiet --out "$out/$form/ascending" --set flux.pressure=$form "${ascending[@]}"
    "$seg" plot "$out/$form/as_listed" --diff "$out/$form/ascending" --out "$out/$form/diff" 2> /dev/null
    echo "| $form | $(maxdiff "$out/$form/as_listed/column.csv" "$out/$form/ascending/column.csv") | [$form/diff/all_species_diff.png]($form/diff/all_species_diff.png) |"
  done
  echo
  echo "The thesis form solves for species 1..n-1 and drops the cross terms of the stress partition's chain rule, so the"
  echo "dropped (last) species changes with the order and so does the result; the total form keeps them (model.md section 3)."
} > "$out/RESULT.md"
cat "$out/RESULT.md"
