# A shear-rate factor of one's own: B = F(gamma_dot) B_base with F = B0 + a
# gamma_dot, linear in the shear rate instead of eq. 3.8's square root. Under
# Couette shear U 0.5, F = 0.1 + 0.8 x 0.5 = 0.5 at every face, so B = 0.25.
name: shear_rate_expression
constants: {B0: 0.1, a: 0.8}
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total, shear_rate_B: {expression: "B0 + a*gamma_dot"}}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.5, 0.5]}
velocity: {profile: couette, U: 0.5}
time: {t_end: 4, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/shear_rate_expression}
