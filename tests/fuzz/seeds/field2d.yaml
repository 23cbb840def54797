#set params.D=0.1
#set solver.dt=1e-4
name: fuzz_field
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 3, nx: 2, lx: 2}
initial: {field: field2d.csv}
time: {t_end: 0.05, output_dt: 0.01}
solver: {method: heun, dt: 0.0002}
output: {field: true}
