#!/usr/bin/env bash
# Regenerates every picture of docs/gallery.md (and docs/performance.md's
# work-precision pictures) into docs/img/ from the current code: the
# validation scripts that make them, then a few direct runs. About 6-8
# minutes on 2 cores (thesis_dust.py's 75 runs are most of it). Build first.
set -euo pipefail
cd "$(dirname "$0")/.."
seg=build/segcrush
img=docs/img
tmp=validation/out/gallery
rm -rf "$tmp"
mkdir -p "$tmp" "$img"
step() { echo "gallery: $*"; }

step "validation/order_dependence.sh"; bash validation/order_dependence.sh > /dev/null
cp validation/out/order_dependence/thesis/diff/all_species_diff.png "$img/order_dependence_thesis_diff.png"
step "validation/parity.sh"; bash validation/parity.sh > /dev/null
cp validation/out/parity/tri/diff/all_species_diff.png "$img/parity_tri_diff.png"
step "validation/breakage.sh"; bash validation/breakage.sh > /dev/null
cp validation/out/breakage/quad/diff_own/all_species_diff.png "$img/quad_breakage_diff.png"
cp validation/out/breakage/ten/plots/all_species.png "$img/ten_breakage_all_species.png"
cp validation/out/breakage/ten/plots/sizes_cdf.png "$img/ten_breakage_sizes_cdf.png"
step "validation/shear_box.sh"; bash validation/shear_box.sh > /dev/null
sb=validation/out/shear_box
cp "$sb/fig3_6/h/plots/all_species.png" "$img/shearbox_h_own_range.png"
cp "$sb/fig3_6_distance.png" "$img/shearbox_fig3_6_distance.png"
cp "$sb/fig3_8_P0.png" "$img/shearbox_fig3_8_P0.png"
cp "$sb/vdv/vdv_asymmetric/plots/all_species.png" "$img/shearbox_vdv_asymmetric.png"
cp "$sb/vdv_distance.png" "$img/shearbox_vdv_distance.png"
step "validation/workprec.sh"; bash validation/workprec.sh > /dev/null
cp validation/out/workprec/nonstiff/workprec.png "$img/workprec_nonstiff.png"
cp validation/out/workprec/stiff/workprec.png "$img/workprec_stiff.png"
step "validation/thesis_dust.py"; /usr/bin/python3 validation/thesis_dust.py > /dev/null
cp validation/out/thesis_dust/dust_base.png "$img/thesis_dust_base.png"
cp validation/out/thesis_dust/dust_top_minus_base.png "$img/thesis_dust_top_minus_base.png"
cp validation/out/thesis_dust/fig4_8bc.png "$img/thesis_fig4_8bc.png"
step "direct runs"
"$seg" run cases/thesis/parity_tri.yaml --quiet --out "$tmp/tri" --set flux.pressure=total --plot
cp "$tmp/tri/plots/all_species.png" "$img/tri_all_species.png"
"$seg" run cases/thesis/ten_broad_D0.1_P0.1.yaml --quiet --out "$tmp/broad" --set flux.pressure=total --plot
cp "$tmp/broad/plots/all_species.png" "$img/broad_total_all_species.png"
"$seg" run cases/stiff/bi_P10_nz100.yaml --quiet --out "$tmp/stiff" --set time.t_end=0.1 --set time.output_dt=0.001 --plot
cp "$tmp/stiff/plots/phi_large.png" "$img/stiff_bi_large.png"
"$seg" run cases/thesis/ten_small_rich_D0.1_P0.1.yaml --quiet --out "$tmp/small_rich" --plot
cp "$tmp/small_rich/plots/terminal_profiles.png" "$img/small_rich_terminal_profiles.png"
"$seg" tribreak --triangles 10 --p 0.8 --steps 3,10 --seed 1 --out "$tmp/tribreak" 2> /dev/null
cp "$tmp/tribreak/cdf.png" "$img/tribreak_cdf.png"
cat > "$tmp/snap.yaml" <<'YAML'
name: bi_patch
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20, nx: 20, lx: 2}
initial: {phi: [0.5, 0.5], patches: [{x: [0, 1], z: [0, 1], phi: [0.8, 0.2]}]}
time: {t_end: 0.5, output_dt: 0.05}
solver: {method: heun, dt: 0.0002}
velocity: {profile: plug, U: 1}
output: {field: true}
YAML
"$seg" run "$tmp/snap.yaml" --quiet --out "$tmp/snap"
"$seg" plot "$tmp/snap" --snapshots 0.25 --out "$tmp/snap/plots" 2> /dev/null
cp "$tmp/snap/plots/snapshot_t0.25.png" "$img/snapshot_plug_patch.png"
step "done: $(ls "$img" | wc -l) pictures in $img"
