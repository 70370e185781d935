# Every key of a phase-diagram config (`blister phase-diagram --config FILE`), with its
# default. The shared sections (skin, gel, site, lattice, specimen) are those of every
# command (docs/glossary.md); unknown keys are rejected with the nearest valid name.
grid:
  rho_rel_min: 0.5         # lowest rho/rho0 of the map
  rho_rel_max: 2.3         # highest rho/rho0
  rho_points: 60           # grid points in rho (2-2000)
  T_min_K: 305.0           # lowest bath temperature [K]
  T_max_K: 335.0           # highest [K]
  T_points: 61             # grid points in T (2-2000)
  boundary_T_K: [310.0, 320.0, 330.0]   # where rho_c of each criterion is solved for; also the
                           # temperatures of Figs. 5a and 6b (--plot); Fig. 6a's lattice line is
                           # solved across the map, T_min_K to T_max_K
conditions: []             # your conditions, marked on Fig. 6a: [{rho_rel: 1.2, T_K: 315}, ...]
skin:                      # defaults: the calibration of the modulus law (docs/model.md)
  R0_m: 1.0e-3             # mean defect radius [m]
  H_m: 20.0e-6             # skin thickness [m]
  G0_J_per_m2: .inf        # adhesion energy [J/m^2]; .inf: never delaminates (paper: 0.05)
  modulus_factor: null     # E = modulus_factor x 3 rho R T (x the law's factor); null: the law's calibration
  E_Pa: null               # a fixed skin modulus [Pa]; overrides modulus_factor and modulus_law
  modulus_law: constant    # constant (the paper's) or collapse (stiffens as the gel collapses)
  collapse_exponent: 2.25  # nu of the collapse law (9/4: semidilute scaling)
  material: gent           # the strain energy: gent (locks at I1 - 3 = J_m; the default) or neo-hookean (the paper's)
  extensibility: 97.2      # Gent's J_m (gent only; rubber, Gent 1996); a pressure maximum needs J_m > 70.7
gel:
  chi_model: paper         # paper (chi0 + chi1 T) or cai-suo (chi(T, phi))
  elastic_prefactor: paper # paper: 3 rho R T (eq. 1 as printed); flory: rho R T
  T_ref_K: 293.0           # swollen reference state (J_s) [K]
  reference_swelling: rho0 # J_s: rho0's for every rho (rho0), or each rho's own (per-rho)
site:
  gel_volume_m3: null      # swollen gel V_g feeding one defect [m^3]; null: the specimen's
                           # volume per unit surface x spacing^2
  l_over_lc: null          # l / l_c of eq. 9 (used by the lattice criterion's flow); null: the law's calibration
lattice:                   # the lattice criterion's largest defect: N^2 radii drawn with this spread
  sites: 20                # N, for an N x N periodic patch (2-400)
  spacing_m: 2.08e-3       # defect spacing l [m], a property of the gel's surface
  diagonal: paper          # paper: all 8 neighbours at l; geometric: diagonals at sqrt(2) l
  defect_spread: 0.1       # std of R/R0 (0-0.3)
specimen:                  # it sets the gel each defect draws on
  diameter_m: 0.01
  length_m: 0.05
