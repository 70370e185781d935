# Fig. 9a: blister density against crosslink density at three bath temperatures,
# Darcy influx from the gel (eq. 9), on the calibrated defaults (skin, gel and
# V_g from the specimen; calibration in docs/model.md).
name: rho-T
seed: 2025
replicates: 20
n_jobs: 2
lattice: {sites: 20}
cases:
  - {rho_rel: 0.5, T_K: 310}
  - {rho_rel: 0.75, T_K: 310}
  - {rho_rel: 1.0, T_K: 310}
  - {rho_rel: 1.25, T_K: 310}
  - {rho_rel: 1.5, T_K: 310}
  - {rho_rel: 1.75, T_K: 310}
  - {rho_rel: 2.0, T_K: 310}
  - {rho_rel: 2.3, T_K: 310}
  - {rho_rel: 0.5, T_K: 320}
  - {rho_rel: 0.75, T_K: 320}
  - {rho_rel: 1.0, T_K: 320}
  - {rho_rel: 1.25, T_K: 320}
  - {rho_rel: 1.5, T_K: 320}
  - {rho_rel: 1.75, T_K: 320}
  - {rho_rel: 2.0, T_K: 320}
  - {rho_rel: 2.3, T_K: 320}
  - {rho_rel: 0.5, T_K: 330}
  - {rho_rel: 0.75, T_K: 330}
  - {rho_rel: 1.0, T_K: 330}
  - {rho_rel: 1.25, T_K: 330}
  - {rho_rel: 1.5, T_K: 330}
  - {rho_rel: 1.75, T_K: 330}
  - {rho_rel: 2.0, T_K: 330}
  - {rho_rel: 2.3, T_K: 330}
