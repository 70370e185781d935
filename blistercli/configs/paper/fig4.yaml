# Fig. 4a-b: delamination for several g0 = G0/(mu H); 0.0091 is G0 = 0.05 Pa m, mu = rho0 R 320 K, H = 20 um.
g0: [0.003, 0.0091, 0.05, 0.3]
