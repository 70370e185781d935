# The paper's single-blister *model* results (Sec. 3.2, Fig. 5a), kept apart from the
# experiments: at 310 K the blister stays flat (V* ~ 0.07), at 320 K it inflates
# (V* ~ 0.93). The text does not say at which crosslink density; rho0 is assumed.
base: ../calibration.yaml
fit:
  skin.modulus_factor: [10, 2000]
observations:
  - {rho_rel: 1.0, T_K: 310, blisters: false, note: "Sec. 3.2, Fig. 5a (model): uninflated at 310 K"}
  - {rho_rel: 1.0, T_K: 320, blisters: true, note: "Sec. 3.2, Fig. 5a (model): inflated at 320 K"}
