# Fig. 7: two neighbouring blisters (radii in R0), strong (small alpha) and weak (large alpha) interaction.
radii: [1.0, 1.04]
alpha: [0.02, 20.0]
