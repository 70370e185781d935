# The base of the shipped observation files: the defaults, 6 seeded replicates per
# observed condition (blister calibrate replaces the cases with the observed ones).
name: calibration
seed: 2027
replicates: 6
n_jobs: 2
