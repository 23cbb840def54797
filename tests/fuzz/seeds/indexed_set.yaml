#set breakage.events[1].strength.sigma_ref=50
#set initial.layers[0].top=0.4
#set species.sizes[2]=1.25
#set initial.layers[0].phi[1]=0.1
name: indexed_set
species: {sizes: [2.0, 1.6, 1.3, 1.0], names: [coarse, medium, fine, dust]}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 20}
initial:
  layers: [{top: 0.5, phi: [0.7, 0.1, 0.1, 0.1]}, {top: 1, phi: [0.1, 0.2, 0.3, 0.4]}]
time: {t_end: 0.1, output_dt: 0.02}
solver: {method: imex}
breakage:
  fragments: {to: dust}
  events:
    - {when: load, species: [coarse], strength: {sigma_ref: 5.36}, fraction: 0.05}
    - {when: load, species: [medium], strength: {sigma_ref: 7, weibull_m: 4}, fraction: 0.1}
