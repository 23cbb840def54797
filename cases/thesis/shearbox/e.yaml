# Thesis Fig. 3.6 ((c) with shear-rate B, B0 = 0.3): bi-disperse 2D shear box, B_base = 0.5, t in [0, 40].
# C, D, P0, nz, nx and lx as in the thesis' appendix code (C 2, D 0.2,
# P0 0.5, nz 20, nx 10, lx 5); uniform phi = 0.5. The recorded column is the
# central one (mean of columns 4 and 5).
name: fig3_6e
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total, shear_rate_B: {B0: 0.3}}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20, nx: 10, lx: 5}
initial: {phi: [0.5, 0.5]}
velocity: {profile: table, file: init_only.csv}
time: {t_end: 40, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
