#!/usr/bin/env bash
# The sweep cases: cases/thesis/shearbox/fig3_7.yaml (the Fig. 3.7 rows) and
# cases/thesis/batch.yaml (the thesis' 25 ten-species runs, species largest
# first) run as sweeps with -j 2 and their pictures; every Fig. 3.7 member
# is compared byte for byte with `segcrush run` of its own case file
# (fig3_7_<row>.yaml), and every batch member with the case file
# ten_<dist>_D<D>_P<P0>.yaml run with the member's species (largest first).
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/sweeps
rm -rf "$out"
mkdir -p "$out"
t0=$(date +%s.%N)
"$seg" sweep cases/thesis/shearbox/fig3_7.yaml --out "$out/fig3_7" -j 2 --plot --quiet
t1=$(date +%s.%N)
"$seg" sweep cases/thesis/batch.yaml --out "$out/batch" -j 2 --plot --quiet
t2=$(date +%s.%N)
same37=0 n37=0
for m in "$out"/fig3_7/members/*; do
  row=$(basename "$m")
  case=cases/thesis/shearbox/fig3_7_$row.yaml
  [ "$row" = template ] && case=cases/thesis/shearbox/fig3_7_template.yaml
  n37=$((n37 + 1))
  "$seg" run "$case" --out "$out/single/$row" --quiet && cmp -s "$m/column.csv" "$out/single/$row/column.csv" && same37=$((same37 + 1))
done
sameb=0 nb=0
for m in "$out"/batch/members/*; do
  name=$(basename "$m")
  sizes=$(sed -n 's/^  sizes: //p' "$m/scene.resolved.yaml")
  nb=$((nb + 1))
  "$seg" run "cases/thesis/ten_$name.yaml" --set "species.sizes=$sizes" --out "$out/single/$name" --quiet &&
    cmp -s "$m/column.csv" "$out/single/$name/column.csv" && sameb=$((sameb + 1))
done
{
  echo "# Sweep cases"
  echo
  echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg) (2 shared cores; wall times are noisy)"
  echo
  echo "| sweep | members | -j 2 wall | members identical to their case files |"
  echo "|---|---|---|---|"
  awk -v a="$t0" -v b="$t1" -v n=$n37 -v s=$same37 'BEGIN { printf "| fig3_7.yaml | %d | %.1f s | %d of %d |\n", n, b - a, s, n }'
  awk -v a="$t1" -v b="$t2" -v n=$nb -v s=$sameb 'BEGIN { printf "| batch.yaml | %d | %.1f s | %d of %d |\n", n, b - a, s, n }'
  echo
  echo "Pictures: fig3_7/plots/ and batch/plots/ (segregation_distance.png, small_multiples_*.png)."
} > "$out/RESULT.md"
cat "$out/RESULT.md"
