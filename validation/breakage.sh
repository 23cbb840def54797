#!/usr/bin/env bash
# Breakage (thesis chapter 5): the quad-disperse column with and without its
# three scheduled events (Fig. 5.3: both runs' heat maps and their
# difference), the ten-class 'wearing into dust' run (Figs. 5.5/5.6: heat
# maps and the size distribution at start and end), the triangle toy model
# (Fig. 5.2: CDF after 3, 10 and 100 steps) and the load-triggered case
# (cases/crushing/load_triggered.yaml). Reports the volume each event moved,
# the column's total volume before and after, and CDF values at a few sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/breakage
rm -rf "$out"
mkdir -p "$out"

# a number from summary.json: json_num FILE KEY (the first "KEY": value)
json_num() { grep -o "\"$2\": [-0-9.eE+]*" "$1" | head -1 | sed 's/.*: //'; }
# the total volume (the last CDF value) at the first and the last output of a sizes.csv
total_volume() { awk -F, -v which="$2" 'NR > 1 { if (t0 == "") t0 = $1; if ($1 == t0) first = $5; last = $5 }
  END { printf "%.17g", which == "first" ? first : last }' "$1"; }
# one row per event time: t, the parents broken, the volume moved then (sum over parents)
events_table() { awk -F, 'NR > 1 { if (!($1 in v)) order[n++] = $1; v[$1] += $5; p[$1] = p[$1] (p[$1] ? " " : "") $3; c[$1] = $4 }
  END { for (i = 0; i < n; i++) printf "| %.6g | %s | %s | %.6g |\n", order[i], p[order[i]], c[order[i]], v[order[i]] }' "$1"; }
# the CDF at the first and the last output, at the sizes given: cdf_at FILE SIZE...
cdf_at() { local f=$1; shift
  for d in "$@"; do
    awk -F, -v d="$d" 'NR > 1 { if (t0 == "") t0 = $1; if ($3 + 0 == d + 0) { if ($1 == t0) a = $5; b = $5 } }
      END { printf "| %s | %.6f | %.6f |\n", d, a, b }' "$f"
  done; }
# max over t and z of |a - b| per species of two column.csv files (same species order)
maxdiff_species() { paste -d, "$1" "$2" | awk -F, 'NR == 1 { h = NF / 2; for (k = 3; k <= h; k++) name[k] = $k; next }
  { for (k = 3; k <= h; k++) { x = $k - $(k + h); if (x < 0) x = -x; if (x > m[k]) m[k] = x } }
  END { for (k = 3; k <= h; k++) printf "| %s | %.4g |\n", name[k], m[k] }'; }

start=$(date +%s.%N)

# Fig. 5.3: the quad-disperse column with and without its events
quad=cases/thesis/quad_breakage.yaml
# the same scene without its breakage block (the block runs to the next top-level key)
awk '/^breakage:/ { skip = 1; next } skip && /^[^ #]/ { skip = 0 } !skip' "$quad" > "$out/quad_no_breakage.yaml"
"$seg" run "$quad" --quiet --out "$out/quad/with"
"$seg" run "$out/quad_no_breakage.yaml" --quiet --out "$out/quad/without"
"$seg" plot "$out/quad/without" --out "$out/quad/without/plots" 2> /dev/null
"$seg" plot "$out/quad/with" --out "$out/quad/with/plots" 2> /dev/null
"$seg" plot "$out/quad/with" --diff "$out/quad/without" --common-range --out "$out/quad/diff" 2> /dev/null
# the same with each species' own symmetric range: the coarse classes' pattern, 2-3 times smaller than the dust's
"$seg" plot "$out/quad/with" --diff "$out/quad/without" --out "$out/quad/diff_own" 2> /dev/null

# Figs. 5.5/5.6: ten classes wearing into dust; the fractions stay near 0.1, so each map gets its own range
ten=cases/thesis/ten_breakage.yaml
"$seg" run "$ten" --quiet --out "$out/ten"
"$seg" plot "$out/ten" --out "$out/ten/plots" 2> /dev/null

# Fig. 5.2: the triangle toy model with the D10 filter (without it, 100 steps would need more than 1e8 shapes)
"$seg" tribreak --triangles 10 --p 0.8 --steps 3,10,100 --seed 1 --d10-filter --out "$out/triangles" 2> /dev/null
"$seg" tribreak --triangles 10 --p 0.8 --steps 3,10 --seed 1 --out "$out/triangles_no_filter" 2> /dev/null

# load-triggered crushing, found by rootfinding
load=cases/crushing/load_triggered.yaml
"$seg" run "$load" --quiet --out "$out/load"
"$seg" plot "$out/load" --out "$out/load/plots" 2> /dev/null

wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

{
  echo "# Breakage (thesis chapter 5)"
  echo
  echo "All runs and pictures: ${wall} s on $(nproc) cores."
  echo
  echo "## Fig. 5.3: quad-disperse column, events at t = 0.05, 0.1, 0.2 ($quad)"
  echo
  echo "1 %, 5 % and 10 % of each of d1.4, d1.0, d0.6 go to d0.4; heun, t in [0, 4]."
  echo
  echo "| t of the event | parents | cells | volume moved (column mean) |"
  echo "|---|---|---|---|"
  events_table "$out/quad/with/events.csv"
  echo
  echo "Total moved (summary.json): $(json_num "$out/quad/with/summary.json" volume_moved) in $(json_num "$out/quad/with/summary.json" events) events."
  echo "Total volume of the column at the first and the last output: $(total_volume "$out/quad/with/sizes.csv" first) and $(total_volume "$out/quad/with/sizes.csv" last);"
  echo "max over t and z of |sum phi - 1|: $(json_num "$out/quad/with/summary.json" max_abs_sum_phi_minus_1) (with), $(json_num "$out/quad/without/summary.json" max_abs_sum_phi_minus_1) (without)."
  echo
  echo "| species | max over t, z of abs(with - without) |"
  echo "|---|---|"
  maxdiff_species "$out/quad/with/column.csv" "$out/quad/without/column.csv"
  echo
  echo "Pictures: [without](quad/without/plots/all_species.png), [with](quad/with/plots/all_species.png), [difference](quad/diff/all_species_diff.png) ([each with its own range](quad/diff_own/all_species_diff.png)), [size CDF](quad/with/plots/sizes_cdf.png), [terminal profiles](quad/with/plots/terminal_profiles.png)."
  echo
  echo "## Figs. 5.5/5.6: ten classes wearing into dust ($ten)"
  echo
  echo "5 % of each of the ten classes 10-19 goes to the size-1 dust every 0.04 from t = 0.04 to 0.16; heun, t in [0, 0.2]."
  echo
  echo "| t of the event | parents | cells | volume moved (column mean) |"
  echo "|---|---|---|---|"
  events_table "$out/ten/events.csv" | sed 's/| s2 s3 s4 s5 s6 s7 s8 s9 s10 s11 |/| s2-s11 |/'
  echo
  echo "Total moved: $(json_num "$out/ten/summary.json" volume_moved) (expected 1 - 0.95^4 = $(awk 'BEGIN { printf "%.8f", 1 - 0.95^4 }')). Total volume at the first and last output: $(total_volume "$out/ten/sizes.csv" first) and $(total_volume "$out/ten/sizes.csv" last)."
  echo
  echo "Depth-integrated volume of grains of size <= d (sizes.csv), at t = 0 and t = 0.2:"
  echo
  echo "| d | CDF at t = 0 | CDF at t = 0.2 |"
  echo "|---|---|---|"
  cdf_at "$out/ten/sizes.csv" 1 10 12 15 18 19
  echo
  echo "Dust (s1) at the base and the top at t = 0.2: $(tail -n 20 "$out/ten/column.csv" | awk -F, 'NR == 1 { b = $3 } { t = $3 } END { printf "%.4f and %.4f", b, t }')."
  echo
  echo "Pictures: [heat maps, each with its own colour range](ten/plots/all_species.png), [size CDF](ten/plots/sizes_cdf.png), [terminal profiles](ten/plots/terminal_profiles.png)."
  echo
  echo "## Fig. 5.2: triangle toy model (10 triangles, p = 0.8, seed 1)"
  echo
  echo "Area passing each size (cdf.csv):"
  echo
  echo "| filter | step | size 1/27 | size 1/9 | size 1/3 | size 1 | classes |"
  echo "|---|---|---|---|---|---|---|"
  for f in triangles triangles_no_filter; do
    label=$([ $f = triangles ] && echo "D10" || echo "none")
    awk -F, -v label="$label" 'NR > 1 { n[$1]++; if (!($1 in seen)) { seen[$1] = 1; order[m++] = $1 }
        for (k = 0; k <= 3; k++) if (($2 - 3^-k) ^ 2 < 1e-20) c[$1, k] = $3 }
      END { for (i = 0; i < m; i++) { s = order[i]; printf "| %s | %s |", label, s
              for (k = 3; k >= 0; k--) printf " %s |", ((s, k) in c) ? sprintf("%.4f", c[s, k]) : "-"; printf " %d |\n", n[s] } }' \
      "$out/$f/cdf.csv"
  done
  echo
  echo "With the filter, classes finer than the 10 % area quantile stop breaking, so steps 10 and 100 hold the same four classes;"
  echo "without it the 10th step already has 11 classes down to size 3^-10 and step 100 is out of reach."
  echo "Pictures: [D10 filter](triangles/cdf.png), [no filter](triangles_no_filter/cdf.png)."
  echo
  echo "## Load-triggered crushing ($load)"
  echo
  echo "| t | species | cells | volume moved (column mean) |"
  echo "|---|---|---|---|"
  awk -F, 'NR > 1 { printf "| %.10g | %s | %s | %.6g |\n", $1, $3, $4, $5 }' "$out/load/events.csv"
  echo
  echo "Events: $(json_num "$out/load/summary.json" events); method imex; total volume at the first and last output:"
  echo "$(total_volume "$out/load/sizes.csv" first) and $(total_volume "$out/load/sizes.csv" last)."
  echo "Pictures: [heat maps](load/plots/all_species.png), [terminal profiles](load/plots/terminal_profiles.png), [size CDF](load/plots/sizes_cdf.png)."
} > "$out/RESULT.md"
cat "$out/RESULT.md"
