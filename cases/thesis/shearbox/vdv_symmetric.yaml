# van der Vaart et al. (2015) oscillatory shear, symmetric flux (thesis
# Fig. 3.1b/d): S_r = B/C = 0.016, Pe = S_r/D_r = 20.9 (D_r = D/C), no
# pressure term. phi of the small grains; large grains start below the
# small ones. C = 1 scales time as in the paper's non-dimensional problem.
name: vdv_symmetric
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.016], [-0.016, 0]]}
flux: {pressure: off}
params: {C: 1, D: 7.6555023923444976e-4}
grid: {nz: 100}
initial: {layers: [{top: 0.5, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 150, output_dt: 0.5}
solver: {method: erk, rtol: 1.0e-8, atol: 1.0e-11}
