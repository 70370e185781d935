"""What each command computes: P-V tables, the phase diagram, ensembles, calibration
and the paper's reproduction. Workflows take resolved specs, call the physics and
the lattice, and hand results to the store."""
