#!/usr/bin/env bash
# The thesis' 25-run batch (cases/thesis/batch.yaml): `segcrush sweep -j 2`
# and `-j 1` against 25 sequential `segcrush run` processes of the same
# member scenes, with the eigen and the field local speed. Not a test: wall
# times on a shared machine are noisy, so every figure is the minimum of
# REPEATS runs (default 2) and is printed with the load average it met.
#   [SPEEDS="eigen field"] bench/sweep_batch.sh [path/to/segcrush] [REPEATS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
seg=$(realpath "${1:-$here/build/segcrush}")
repeats=${2:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
batch=$here/cases/thesis/batch.yaml
now() { date +%s.%N; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
echo "# bench/sweep_batch.sh: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); min of $repeats"
for speed in ${SPEEDS:-eigen field}; do
  # the member scenes, resolved once (validation only: --set time.t_end would change them)
  "$seg" sweep "$batch" --out "$work/ref_$speed" --set solver.local_speed=$speed --quiet -j 2
  declare -A best=()
  for r in $(seq "$repeats"); do
    for mode in loop j1 j2; do
      rm -rf "$work/$mode"
      l=$(load)
      t0=$(now)
      case $mode in
        loop) for s in "$work/ref_$speed"/members/*/scene.resolved.yaml; do
                "$seg" run "$s" --out "$work/loop/$(basename "$(dirname "$s")")" --quiet
              done ;;
        j1) "$seg" sweep "$batch" --out "$work/j1" --set solver.local_speed=$speed --quiet -j 1 ;;
        j2) "$seg" sweep "$batch" --out "$work/j2" --set solver.local_speed=$speed --quiet -j 2 ;;
      esac
      w=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }')
      echo "$speed $mode run $r: $w s (load before: $l)"
      if [ -z "${best[$mode]:-}" ] || awk -v a="$w" -v b="${best[$mode]}" 'BEGIN { exit !(a < b) }'; then
        best[$mode]=$w
      fi
    done
  done
  # the same answers, bit for bit
  for m in "$work/ref_$speed"/members/*; do
    b=$(basename "$m")
    cmp -s "$m/column.csv" "$work/loop/$b/column.csv" && cmp -s "$m/column.csv" "$work/j1/members/$b/column.csv" &&
      cmp -s "$m/column.csv" "$work/j2/members/$b/column.csv" || { echo "DIFFERENT: $speed $b"; exit 1; }
  done
  awk -v s=$speed -v l="${best[loop]}" -v a="${best[j1]}" -v b="${best[j2]}" 'BEGIN {
    printf "%s: 25 x segcrush run %.2f s; sweep -j 1 %.2f s (%.2fx); sweep -j 2 %.2f s (%.2fx)\n", s, l, a, l / a, b, l / b }'
  unset best
done
