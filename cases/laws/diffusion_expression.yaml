# A shear-rate-dependent diffusivity D = k gamma_dot dbar^2 (params.D as an
# expression; Savage & Lun 1988, Fan et al. 2014): under Couette shear U 0.5
# gamma_dot = 0.5 everywhere, so for sizes [2, 1] D runs from 0.1 in pure
# fines (dbar 1) to 0.4 in pure coarse grains (dbar 2), with k 0.2.
name: diffusion_expression
constants: {k: 0.2}
species: {sizes: [2, 1], names: [large, small]}
flux: {pressure: total}
params: {C: 2, D: "k*gamma_dot*dbar^2", P0: 0.2}
grid: {nz: 20}
initial: {layers: [{top: 0.5, phi: [0.8, 0.2]}, {top: 1, phi: [0.2, 0.8]}]}
velocity: {profile: couette, U: 0.5}
time: {t_end: 2, output_dt: 0.1}
solver: {method: imex}
output: {dir: out/laws/diffusion_expression}
