# What the paper's experiments observed (Sec. 2.1), and only that: PNIPAm cylinders
# (1 cm x 5 cm) at four crosslink densities (rho0 = 103.02 mol/m^3) dipped into baths at
# three temperatures, blisters counted "when the shrinking of the gel stalls" (time 4 of
# Fig. 1a). The densities themselves are in Fig. 1b, which the text does not quote; the
# text gives which conditions blistered and how the density trends.
base: ../calibration.yaml
fit:
  skin.modulus_factor: [10, 2000]   # where blisters appear (the statements)
  site.l_over_lc: [0.01, 3]          # how strongly blisters compete, so how many (the trends)
observations:
  # "For high crosslink density (rho = 2.23 rho0), the surface blistering was fully hindered."
  - {rho_rel: 2.23, T_K: 310, blisters: false, note: "Sec. 2.1, fully hindered at 2.23 rho0"}
  - {rho_rel: 2.23, T_K: 320, blisters: false, note: "Sec. 2.1, fully hindered at 2.23 rho0"}
  - {rho_rel: 2.23, T_K: 330, blisters: false, note: "Sec. 2.1, fully hindered at 2.23 rho0"}
  # 320 and 330 K: "decreasing the crosslink density or increasing the bath temperature led
  # to a higher blister density"; 2.23 rho0 is the only condition said to have none
  - {rho_rel: 0.54, T_K: 320, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  - {rho_rel: 1.0, T_K: 320, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  - {rho_rel: 1.58, T_K: 320, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  - {rho_rel: 0.54, T_K: 330, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  - {rho_rel: 1.0, T_K: 330, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  - {rho_rel: 1.58, T_K: 330, blisters: true, note: "Sec. 2.1, Fig. 1b-c"}
  # 310 K: "blister density scales linearly with both temperature and crosslink density",
  # with 2.23 rho0 the only zero mentioned: read strictly, blisters at 310 K too
  - {rho_rel: 0.54, T_K: 310, blisters: true, note: "Sec. 2.1, read strictly: only 2.23 rho0 is said to have none"}
  - {rho_rel: 1.0, T_K: 310, blisters: true, note: "Sec. 2.1, read strictly: only 2.23 rho0 is said to have none"}
  - {rho_rel: 1.58, T_K: 310, blisters: true, note: "Sec. 2.1, read strictly: only 2.23 rho0 is said to have none"}
trends:
  # "increasing the bath temperature led to a higher blister density"
  - {density: rises_with_T, rho_rel: [0.54, 1.0, 1.58], note: "Sec. 2.1"}
  # "decreasing the crosslink density ... led to a higher blister density"
  - {density: falls_with_rho, T_K: [310, 320, 330], note: "Sec. 2.1"}
# how much the fit may spend (the defaults; --max-evaluations and --parameter-sets override)
budget:
  max_evaluations: null   # the search's; null: 30 for one key, 40 per key (here 80); profiles on top
  parameter_sets: 8       # drawn from the intervals: a prediction runs each as a sub-run
