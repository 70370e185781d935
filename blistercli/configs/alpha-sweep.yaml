# Fig. 8c-d: blister density against alpha = q_G l / (kappa P_c) (eq. 8).
name: alpha-sweep
seed: 2024
replicates: 20
n_jobs: 2
lattice: {sites: 20, spacing_m: 500.0e-6, diagonal: paper, defect_spread: 0.1}
alpha: [0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0]
integrator: {stop_injected_per_site_Vc: 20.0}
