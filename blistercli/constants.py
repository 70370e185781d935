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

# Single-blister parameters calibrated (`blister phase-diagram --calibrate`, criterion
# gamma = min P_g/P before the critical volume) so that no blister inflates at 2.23 rho0
# for 310-330 K, blisters inflate at 0.54-1.58 rho0 at 320 and 330 K, and at rho0 the
# blister stays small at 310 K (V* = 0.25, uninflated) and inflates to V* = 0.90 at 320 K
# (Fig. 5a). Worst margin: a factor e^0.275 = 1.32. Of the 16 model variants tried
# (chi model x elastic prefactor x T_ref x delamination) with R0 >= 5 H, only this one
# meets every observation; see docs/model.md.
CALIBRATED = {
    "chi_model": "paper",              # chi = chi0 + chi1 T (Sec. 2.1)
    "elastic_prefactor": "paper",      # P_e = 3 rho R T (...), eq. 1 as printed
    "T_ref_K": 293.0,                  # swollen state at 293 K (Sec. 2.1)
    "G0_J_per_m2": float("inf"),       # no delamination: P_c = 3 rho k_B T f, f constant (Sec. 3.3)
    "R0_m": 1.88e-3,                   # defect radius [m] ("around a millimeter")
    "skin_modulus_factor": 540.0,      # skin E = 540 x 3 rho R T: a collapsed, glassy layer
    "gel_volume_m3": 2.15e-8,          # V_g, the gel feeding one defect [m^3]
}
