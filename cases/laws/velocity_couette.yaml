# Linear Couette shear u = U z (velocity profile: couette) with shear-rate B:
# du/dz = U = 0.4 at every height, so B = (B0 + sqrt 0.4) B_base = 0.832 x 0.5
# at every face. A 2D box: the patch is carried in x at u(z).
name: velocity_couette
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total, shear_rate_B: {B0: 0.2}}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20, nx: 10, lx: 5}
initial: {phi: [0.5, 0.5], patches: [{x: [1, 2], z: [0.2, 0.5], phi: [0.9, 0.1]}]}
velocity: {profile: couette, U: 0.4}
time: {t_end: 4, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/velocity_couette}
