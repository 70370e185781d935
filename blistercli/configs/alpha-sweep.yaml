# Fig. 8c-d: blister density against alpha = q_G l / (kappa P_c) (eq. 8), on the default
# lattice; each case injects the water each site's gel holds (read.water_fraction).
name: alpha-sweep
seed: 2024
replicates: 20
n_jobs: 2
alpha: [0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]
