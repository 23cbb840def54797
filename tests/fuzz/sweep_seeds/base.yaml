name: base
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 8}
initial: {phi: [0.5, 0.5]}
time: {t_end: 1, output_dt: 0.1}
solver: {method: erk}
