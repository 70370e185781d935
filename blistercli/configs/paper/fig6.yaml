# Figs. 5a and 6a-c: the phase diagram on the calibrated defaults.
grid:
  rho_rel_min: 0.5
  rho_rel_max: 2.3
  rho_points: 90
  T_min_K: 305
  T_max_K: 335
  T_points: 61
