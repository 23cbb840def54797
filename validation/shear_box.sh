#!/usr/bin/env bash
# Shear box (thesis chapter 3): Fig. 3.6 (a)-(h) with and without
# shear-rate B, the Fig. 3.7 parameter rows with the Fig. 3.8 segregation
# distance over time, and van der Vaart et al. (2015) with the symmetric and
# the asymmetric flux. Heat maps of every run, the distance pictures, and
# RESULT.md with wall times, the final segregation distance, conservation
# and the per-term RHS time shares.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
out=validation/out/shear_box
rm -rf "$out"
mkdir -p "$out"
cases=cases/thesis/shearbox
# a number from summary.json
field() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1" | head -1; }
last_distance() { tail -1 "$1/segregation.csv" | cut -d, -f2; }
drift() { sed -n 's/.*"mass_drift_relative": {\(.*\)}.*/\1/p' "$1/summary.json" | tr -d '"' ; }
shares() { sed -n 's/.*"share": {\(.*\)}}.*/\1/p' "$1/summary.json" | tr -d '"'; }
start=$(date +%s.%N)
{
  echo "# Shear box (thesis chapter 3)"
  echo
  echo "Cases and the choices behind them: [cases/thesis/shearbox/README.md](../../../cases/thesis/shearbox/README.md)."
  echo "Segregation distance: half the L1 distance of the recorded column from the fully segregated state"
  echo "with the same volumes (docs/verification.md); 1 for large wholly below small at 50/50, 0 when fully segregated."
  echo
  echo "## Fig. 3.6: bi-disperse 2D, t in [0, 40]"
  echo
  echo "| case | velocity | shear-rate B | wall s | steps | final distance | max abs(sum phi - 1) | relative mass drift | RHS time shares | picture |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for c in a a_srb b b_srb c d e f g h; do
    d="$out/fig3_6/$c"
    "$seg" run "$cases/$c.yaml" --quiet --out "$d" --plot > /dev/null 2>&1
    "$seg" plot "$d" --common-range --out "$d/plots_common" 2> /dev/null  # plots/: own ranges (the modulation is a few per cent of 0-1)
    vel=$(sed -n 's/^velocity: {profile: \([a-z]*\).*/\1/p' "$cases/$c.yaml")
    srb=$(grep -q shear_rate_B "$cases/$c.yaml" && echo "B0 0.3" || echo "-")
    echo "| $c | $vel | $srb | $(field "$d/summary.json" wall_seconds) | $(field "$d/summary.json" steps) | $(last_distance "$d") | $(field "$d/summary.json" max_abs_sum_phi_minus_1) | $(drift "$d") | $(shares "$d") | [0-1](fig3_6/$c/plots_common/all_species.png), [own range](fig3_6/$c/plots/all_species.png) |"
  done
  "$seg" distance "$out/fig3_6_distance.png" "$out"/fig3_6/* 2> /dev/null
  echo
  echo "Distance over time of all ten: [fig3_6_distance.png](fig3_6_distance.png)."
  echo
  echo "The initial state is x-uniform (phi = 0.5 everywhere) and x-transport keeps an x-uniform state x-uniform"
  echo "(tests/test_shearbox.c: to round-off, every velocity type), so without shear-rate B the velocity profile"
  echo "cannot change the column: a, b, c, d and g give the same numbers. The thesis' small differences between"
  echo "them came from its x-boundary, which copied the downstream column into both boundary fluxes (model.md"
  echo "section 9.3). With shear-rate B the profile enters through du/dz: the plug (du/dz = 0) segregates less"
  echo "(B = B0 B_base), the table's reversals (f) and the cyclic plate (h) modulate the distance in time."
  echo
  echo "## Fig. 3.7/3.8: parameter rows around B 0.9, C 20, D 0, P0 0.1"
  echo
  echo "| case | wall s | distance at t = 5 | at t = 30 | picture |"
  echo "|---|---|---|---|---|"
  for f in "$cases"/fig3_7_*.yaml; do
    c=$(basename "$f" .yaml)
    d="$out/fig3_7/$c"
    "$seg" run "$f" --quiet --out "$d" --plot > /dev/null 2>&1
    echo "| $c | $(field "$d/summary.json" wall_seconds) | $(awk -F, '$1 + 0 >= 5 - 1e-9 && !done { print $2; done = 1 }' "$d/segregation.csv") | $(last_distance "$d") | [png](fig3_7/$c/plots/all_species.png) |"
  done
  "$seg" distance "$out/fig3_8_B.png" "$out"/fig3_7/fig3_7_{B0.3,B0.6,template} 2> /dev/null
  "$seg" distance "$out/fig3_8_C.png" "$out"/fig3_7/fig3_7_{C10,template,C40} 2> /dev/null
  "$seg" distance "$out/fig3_8_D.png" "$out"/fig3_7/fig3_7_{template,D0.01,D0.05} 2> /dev/null
  "$seg" distance "$out/fig3_8_P0.png" "$out"/fig3_7/fig3_7_{P0_0,template,P0_0.5} 2> /dev/null
  echo
  echo "Fig. 3.8, one picture per row: [B](fig3_8_B.png), [C](fig3_8_C.png), [D](fig3_8_D.png), [P0](fig3_8_P0.png)."
  echo
  echo "## van der Vaart et al. (2015), thesis Fig. 3.1"
  echo
  echo "| case | wall s | distance at t = 25 | at t = 50 | at t = 150 | picture |"
  echo "|---|---|---|---|---|---|"
  for c in vdv_symmetric vdv_asymmetric; do
    d="$out/vdv/$c"
    "$seg" run "$cases/$c.yaml" --quiet --out "$d" --plot > /dev/null 2>&1
    at() { awk -F, -v t="$1" '$1 + 0 >= t - 1e-9 && !done { print $2; done = 1 }' "$d/segregation.csv"; }
    echo "| $c | $(field "$d/summary.json" wall_seconds) | $(at 25) | $(at 50) | $(last_distance "$d") | [png]($d/plots/phi_small.png) |" | sed "s#($out/#(#"
  done
  "$seg" distance "$out/vdv_distance.png" "$out"/vdv/* 2> /dev/null
  echo
  echo "Distance over time, both fluxes: [vdv_distance.png](vdv_distance.png)."
  echo
  echo "Whole script: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s."
} > "$out/RESULT.md"
cat "$out/RESULT.md"
