"""Physical constants, the paper's reference values and the input ranges (SI units)."""

GAS_CONSTANT = 8.314462618          # R [J/(mol K)]; k_B T -> R T when rho is in mol/m^3
WATER_MOLAR_VOLUME = 1.8e-5         # v [m^3/mol], the molar volume of water (eq. 1)
RHO0 = 103.02                       # reference crosslink density rho0 [mol/m^3] (Sec. 2.1)
SKIN_THICKNESS = 20e-6              # h [m] (Sec. 3.1)
DEFECT_RADIUS = 1e-3                # R0 [m], "around a millimeter" (Sec. 3.1)
# the collapse law's reference state: the skin's polymer fraction at the experiments' lowest
# temperature (Sec. 2.1: 310 K), so modulus_factor is E / 3 rho R T there under either law
T_COLLAPSE_REFERENCE = 310.0
T_PREPARATION = 293.0               # swollen reference temperature [K] (Sec. 2.1; the text also says 298)

# Documented validity ranges of the inputs (checked by the config loader).
T_RANGE_K = (273.15, 373.15)        # liquid water
RHO_REL_RANGE = (0.01, 100.0)       # rho / rho0

# the formats every figure-drawing command writes
FIGURE_FORMATS = ("png", "pdf", "svg")
