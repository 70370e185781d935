# The README's default run: a small alpha sweep (Fig. 8d) on the default lattice, a 20 x 20
# patch of defects at the default spacing, each fed by the specimen's gel under it.
name: default
seed: 12345
replicates: 8
n_jobs: 2
alpha: [0.25, 0.5, 1.0, 2.0, 3.0]
