# The README's default run: a small alpha sweep (Fig. 8d) on a 20 x 20 lattice.
name: default
seed: 12345
replicates: 8
n_jobs: 2
lattice: {sites: 20, spacing_m: 500.0e-6, diagonal: paper, defect_spread: 0.1}
alpha: [0.25, 0.5, 1.0, 2.0, 3.0]
