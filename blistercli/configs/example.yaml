# Every key of an ensemble config, with its default. Dimensional keys carry
# their unit in the name. Unknown keys are rejected with the nearest valid name.
name: example            # outputs go to runs/<name>/ unless --out is given
seed: 12345              # replicate k of case c uses SeedSequence(seed, spawn_key=(c, k))
replicates: 20           # seeds per case
n_jobs: 1                # joblib workers (-1: all cores); --n-jobs overrides
specimen:                # the gel cylinder (Sec. 2.1); it sets the gel each site draws on
  diameter_m: 0.01
  length_m: 0.05
lattice:
  sites: 20              # N, for an N x N periodic patch of the surface (2-400)
  spacing_m: 2.08e-3     # defect spacing l [m], a property of the gel's surface (paper, Sec. 4: 2.5e-3)
  diagonal: paper        # paper: all 8 neighbours at l; geometric: diagonals at sqrt(2) l
  defect_spread: 0.1     # std of R/R0 (Normal, redrawn below 0.05; 0-0.3)
cases:                   # rho-T cases: Darcy influx from the gel (eq. 9) ...
  - {rho_rel: 1.0, T_K: 320}     # rho_rel = rho / rho0, rho0 = 103.02 mol/m^3
alpha: [0.5, 1.0, 2.0]   # ... and/or prescribed-influx cases (eq. 8)
alpha_reference:         # the skin state that sets P_c and g0 for the alpha cases
  rho_rel: 1.0
  T_K: 320.0
skin:                    # defaults: the calibration of docs/model.md
  R0_m: 1.0e-3           # mean defect radius [m]
  H_m: 20.0e-6           # skin thickness [m]
  G0_J_per_m2: .inf      # adhesion energy [J/m^2]; .inf: never delaminates (paper: 0.05)
  modulus_factor: null   # skin E = modulus_factor x 3 rho R T of the case (x the law's factor);
                         # null: the calibration of the modulus law (docs/paper-comparison.md)
  E_Pa: null             # skin modulus [Pa]; overrides modulus_factor and modulus_law when given
  modulus_law: constant  # constant: E = modulus_factor 3 rho R T (the paper's); collapse: that
                         # x (phi_eq(T)/phi_eq(310 K))^collapse_exponent (docs/model.md)
  collapse_exponent: 2.25  # nu of the collapse law (9/4: semidilute scaling)
  material: gent           # the strain energy: gent (locks at I1 - 3 = J_m; the default) or neo-hookean (the paper's)
  extensibility: 97.2      # Gent's J_m (gent only; rubber, Gent 1996); a pressure maximum needs J_m > 70.7
gel:
  chi_model: paper       # paper (chi0 + chi1 T, Sec. 2.1) or cai-suo (chi(T, phi), Cai & Suo 2011)
  elastic_prefactor: paper   # paper: 3 rho R T (eq. 1 as printed); flory: rho R T
  T_ref_K: 293.0         # swollen reference state (J_s)
  reference_swelling: rho0   # J_s: rho0's for every rho (rho0), or each rho's own (per-rho)
site:                    # what one defect draws on
  gel_volume_m3: null    # swollen gel V_g feeding one site [m^3]; null: the specimen's
                         # volume per unit surface x spacing^2
  l_over_lc: null        # l / l_c of eq. 9; null: the calibration of the modulus law
                         # (eq. 9's own l_c = V_c^(1/3) gives spacing / V_c^(1/3))
integrator:
  method: auto           # auto: bdf at rtol <= 1e-4, tr-bdf2 above; or tr-bdf2 (2nd order, L-stable),
                         # backward-euler (the paper's), bdf (orders 1-5; rtol <= 1e-4)
  rtol: null             # local error tolerance of the adaptive step; null: 1e-4 (auto, bdf), 1e-3 (others)
  linear_solver: auto    # auto: iterative from 10000 sites (N >= 100), direct below; or direct
                         # (factorised), iterative (MINRES: memory and cost O(sites))
read:                    # when a count is read (docs/model.md, "Reading the count")
  stall_fraction: 0.01   # rho-T: when the gel's influx falls below this x its peak (the gel stalls)
  late_stall_fraction: 1.0e-4   # rho-T: the drive is over; the run then settles
  at: end                # rho-T: which count the density columns give: end (settled) or stall
  settle_tolerance: 0.001  # rho-T: settled: over a doubling of time, count unchanged, volumes moved < this x the water
  settle_max_tau: 100000.0  # rho-T: settling stops at this time [tau = l V_c/(kappa P_c)]
  water_fraction: 1.0    # alpha: read and stop once this x the water each site's gel holds is injected
