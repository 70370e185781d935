# Fig. 8c-d: blister density against alpha (eq. 8).
name: paper-fig8
seed: 8
replicates: 10
n_jobs: 2
lattice: {sites: 20}
alpha: [0.1, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0]
