"""N x N lattices of interacting blisters (eqs. 7-11): the network, the integrators and
the skip rule.

- :mod:`.network`    the lattice, its weighted Laplacian K and K's symbolic analysis
- :mod:`.integrate`  site pressures, the feed, implicit time integration
- :mod:`.kernels`    compiled right-hand side, factorisation, Newton and time loops, by concept
- :mod:`.skiprule`   replicates whose answer is known without integrating
"""
from blistercli.lattice.integrate import (BDF_NEWTON_TOL, METHODS, NEWTON_TOL, Feed, Result, SiteModel,  # noqa: F401
                        draw_radii, integrate, warm_up)
from blistercli.lattice.network import (LINEAR_SOLVERS, Lattice, LatticeAnalysis, factor_workspace, iterative_analysis,  # noqa: F401
                      linear_solver_for, neighbour_matrix, pair_matrix,
                      supernode_analysis, symbolic_analysis)
