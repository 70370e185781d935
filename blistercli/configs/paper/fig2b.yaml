# Fig. 2b: gel pressure against reduced volume at several temperatures, both chi models.
temperatures_K: [300, 305, 310, 320]
rho_rel: 1.0
T_ref_K: 293.0
