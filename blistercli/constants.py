"""Physical constants and the paper's reference values (SI units)."""

GAS_CONSTANT = 8.314462618          # R [J/(mol K)]; k_B T -> R T when rho is in mol/m^3
WATER_MOLAR_VOLUME = 1.8e-5         # v [m^3/mol] (NOTES note 5)
RHO0 = 103.02                       # reference crosslink density rho0 [mol/m^3] (Sec. 2.1)
SKIN_THICKNESS = 20e-6              # h [m] (Sec. 3.1)
G0_PAPER = 0.05                     # critical energy release rate [J/m^2 = Pa m] (Sec. 3.1)
DEFECT_RADIUS = 1e-3                # R0 [m], "around a millimeter" (Sec. 3.1)
T_PREPARATION = 293.0               # swollen reference temperature [K] (Sec. 2.1; the text also says 298)

# Documented validity ranges of the inputs (checked by the CLI and the config loader).
T_RANGE_K = (273.15, 373.15)        # liquid water
RHO_REL_RANGE = (0.01, 100.0)       # rho / rho0

# Parameters calibrated (`blister phase-diagram --calibrate`) on the lattice's
# criterion (phase.lattice_inflation_ratio: does quasi-static filling take the
# largest of 400 defects through its peak?) so that no blister appears at
# 2.23 rho0 for 310-330 K (even for the 99.9 % largest defect), blisters appear
# at 0.54 and 1.0 rho0 at 320 and 330 K and at 1.58 rho0 at 330 K, and none at
# rho0 and 310 K (Fig. 5a). Only the skin modulus factor is fitted; R0 is the
# paper's 1 mm and V_g = 1.5 V_c is a stated choice. Worst margin: a factor
# e^0.126 = 1.13. The single blister meets the same observations (worst factor
# e^0.037). (1.58 rho0, 320 K) is not met (phase.UNMET_OBSERVATIONS); see docs/model.md.
CALIBRATED = {
    "chi_model": "paper",              # chi = chi0 + chi1 T (Sec. 2.1)
    "elastic_prefactor": "paper",      # P_e = 3 rho R T (...), eq. 1 as printed
    "T_ref_K": 293.0,                  # swollen state at 293 K (Sec. 2.1)
    "G0_J_per_m2": float("inf"),       # no delamination: P_c = 3 rho k_B T f, f constant (Sec. 3.3)
    "R0_m": 1.0e-3,                    # defect radius [m] ("around a millimeter", Sec. 3.1)
    "skin_modulus_factor": 277.0,      # skin E = 277 x 3 rho R T: a collapsed, glassy layer
    "gel_volume_m3": 4.2e-9,           # V_g = 1.5 V_c: the gel feeding one defect [m^3]
    "reference_swelling": "rho0",      # one as-prepared swelling J_s for every rho
}
