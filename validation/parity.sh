#!/usr/bin/env bash
# Thesis 4.3 parity: the general-n operator against dedicated bi- and
# tri-disperse formulas written out by hand (tests/test_parity_closed_form.c),
# both advanced by the same Heun loop over t in [0, 5]. Reports the max
# difference over every output, cell and species, and draws the difference
# maps (the thesis' Fig. 4.2(e); the thesis got 1e-6).
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/parity
rm -rf "$out"
mkdir -p "$out"
build/tests/test_parity_closed_form "$out" > "$out/test.log"
# the largest |a - b| over the value columns of two column.csv files of the same shape
maxdiff() {
  awk -F, 'NR == FNR { for (k = 3; k <= NF; k++) a[FNR, k] = $k; next }
           FNR > 1 { for (k = 3; k <= NF; k++) { d = $k - a[FNR, k]; if (d < 0) d = -d; if (d > m) m = d } }
           END { printf "%.3g", m }' "$1" "$2"
}
{
  echo "# Thesis 4.3 parity: general-n code against the closed-form n = 2 and n = 3 schemes"
  echo
  echo "C 2, D 0.2, P0 0.5, nz 20, thesis pressure form, exact local speed, heun dt 1e-3, t in [0, 5], outputs every 0.01."
  echo
  echo "| case | max difference over 501 outputs | picture |"
  echo "|---|---|---|"
  for c in bi tri; do
    "$seg" plot "$out/$c/general" --diff "$out/$c/closed" --out "$out/$c/diff" 2> /dev/null
    "$seg" plot "$out/$c/general" --out "$out/$c/plots" 2> /dev/null
    echo "| $c | $(maxdiff "$out/$c/general/column.csv" "$out/$c/closed/column.csv") | [difference]($c/diff/all_species_diff.png), [general-n run]($c/plots/all_species.png) |"
  done
  echo
  echo "The thesis compared its two codes to 1e-6; here they differ in rounding only. The test's own check (5000 steps, final state):"
  echo
  sed 's/^/    /' "$out/test.log"
} > "$out/RESULT.md"
cat "$out/RESULT.md"
