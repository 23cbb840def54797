# Thesis sections 4.4-4.5, Tables 4.1/4.2: Broad spectrum distribution,
# sizes [reversed(linspace(1.1, 3.4, 9)), 1]: largest first, as the thesis numbers
# them (s1 = its phi_1, the largest; s10 = phi_10, the dust, size 1);
# D = 0.1, P0 = 0.1, phi = 0.1 each,
# t in [0, 2.4], heun at dt = 0.001. The thesis' pressure form, which evolves
# s1..s9 and takes the dust as 1 - sum, so the order matters (model.md
# sections 3 and 7); --set flux.pressure=total for the order-independent one.
name: ten_broad_D0.1_P0.1
species:
  sizes: [3.4, 3.1125, 2.825, 2.5375, 2.25, 1.9625, 1.675, 1.3875, 1.1, 1]
  law: {alpha: 0.2, s0: 4}
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.1, P0: 0.1}
grid: {nz: 20}
initial:
  phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
time: {t_end: 2.4, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/thesis/ten_broad_D0.1_P0.1}
