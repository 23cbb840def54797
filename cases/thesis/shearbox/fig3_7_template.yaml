# Thesis Fig. 3.7/3.8 row: bi-disperse, B = 0.9, C = 20, D = 0, P0 = 0.1 (the
# template is B 0.9, C 20, D 0, P0 0.1; each row changes one). Large grains
# start below the small ones (50 % each). The thesis ran these in 2D with
# periodic x; an x-uniform state stays x-uniform (tests/test_shearbox.c
# checks the 2D run equals the column to round-off), so a column is run.
name: fig3_7_template
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.9], [-0.9, 0]]}
flux: {pressure: total}
params: {C: 20, D: 0, P0: 0.1}
grid: {nz: 50}
initial: {layers: [{top: 0.5, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 30, output_dt: 0.1}
solver: {method: erk, rtol: 1.0e-8, atol: 1.0e-11}
