# Fig. 3d: P-V at fixed neck radii (in units of R0).
neck_ratios: [0.8, 1.0, 1.25, 1.5]
