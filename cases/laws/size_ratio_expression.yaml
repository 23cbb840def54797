# A size-ratio law as an expression in s (species.law.expression), here the
# thesis' cubic law with its constants named: Bf(1.5) = 0.2 (1.5 - 4)^2 (1.5 - 1)
# = 0.625, the B of cases/thesis/parity_bi.yaml, which this run repeats.
name: law_expression
constants: {alpha: 0.2, s0: 4}
species:
  sizes: [1.5, 1.0]
  names: [large, small]
  law: {expression: "alpha*(s - s0)^2*(s - 1)"}
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.5, 0.5]}
time: {t_end: 5, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/laws/size_ratio_expression}
