# Shear decaying exponentially from the moving plate, u = U exp(-(1 - z)/ell)
# (velocity profile: exponential), U 0.5, ell 0.25: u(1) = 0.5, u(0.5) =
# 0.5 e^-2 = 0.0677, du/dz(1) = U/ell = 2.
name: velocity_exponential
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20, nx: 10, lx: 5}
initial: {phi: [0.5, 0.5], patches: [{x: [1, 2], z: [0.2, 0.9], phi: [0.9, 0.1]}]}
velocity: {profile: exponential, U: 0.5, ell: 0.25}
time: {t_end: 4, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/velocity_exponential}
