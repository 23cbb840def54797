# A velocity profile of one's own (velocity profile: expression): u = U z^2
# (1 + sin(2 pi t)), U 0.3, whose shear rate 2 U z (1 + sin(2 pi t)) is the
# expression's own derivative in z.
name: velocity_expression
constants: {U: 0.3}
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20, nx: 10, lx: 5}
initial: {phi: [0.5, 0.5], patches: [{x: [1, 2], z: [0.2, 0.9], phi: [0.9, 0.1]}]}
velocity: {profile: expression, u: "U*z^2*(1 + sin(2*pi*t))"}
time: {t_end: 4, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/velocity_expression}
