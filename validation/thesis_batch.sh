#!/usr/bin/env bash
# The thesis' 25 ten-species runs (sections 4.4-4.5, Tables 4.1/4.2), in the
# thesis' pressure form (as published) and in the total form; reports the
# wall time of each batch and the max difference between the forms per case,
# and draws each case's heat-map panel and terminal profiles (thesis form,
# Figs. D.1-D.25 and 4.8) into validation/out/thesis_batch/<case>/.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/thesis_batch
rm -rf "$out"
mkdir -p "$out"
speed=${1:-eigen}
script_start=$(date +%s.%N)
declare -A wall
for form in thesis total; do
  start=$(date +%s.%N)
  for f in cases/thesis/ten_*_D*_P*.yaml; do  # the 25 (not ten_breakage.yaml)
    name=$(basename "$f" .yaml)
    "$seg" run "$f" --quiet --out "$out/$form/$name" --set flux.pressure=$form --set solver.local_speed=$speed
  done
  wall[$form]=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
done
# the pictures of the thesis-form runs: only the panel and the profiles are kept, not one map per species;
# every fraction stays within about 0.1 +- 0.1, so each map gets its own species' colour range (on 0-1 most
# maps would be one flat colour)
start=$(date +%s.%N)
for d in "$out"/thesis/*/; do
  name=$(basename "$d")
  "$seg" plot "$d" --out "$out/.plots" 2> /dev/null
  mkdir -p "$out/$name"
  mv "$out/.plots/all_species.png" "$out/.plots/terminal_profiles.png" "$out/$name/"
  rm -rf "$out/.plots"
done
wall[plots]=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
wall[all]=$(awk -v a="$script_start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
{
  echo "# The thesis' 25 ten-species runs"
  echo
  echo "local speed: $speed; 2400 Heun steps each, nz = 20; machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p')"
  echo
  echo "| batch | wall time (s) |"
  echo "|---|---|"
  echo "| thesis form | ${wall[thesis]} |"
  echo "| total form | ${wall[total]} |"
  echo "| pictures of the 25 thesis-form runs (all_species.png with each map's own colour range, terminal_profiles.png) | ${wall[plots]} |"
  echo "| the whole batch (50 runs and 25 pairs of pictures) | ${wall[all]} |"
  echo
  echo "The thesis: 3-5 days per batch on HPC."
  echo
  echo "| case | max over t, z, species of abs(thesis - total) | pictures (thesis form) |"
  echo "|---|---|---|"
  for d in "$out"/thesis/*/; do
    name=$(basename "$d")
    diff=$(paste -d, "$out/thesis/$name/column.csv" "$out/total/$name/column.csv" | awk -F, 'NR > 1 {
      h = NF / 2; for (k = 3; k <= h; k++) { x = $k - $(k + h); if (x < 0) x = -x; if (x > m) m = x } }
      END { printf "%.3g", m }')
    echo "| $name | $diff | [panel]($name/all_species.png), [terminal profiles]($name/terminal_profiles.png) |"
  done
} > "$out/RESULT.md"
cat "$out/RESULT.md"
