"""N x N lattices of interacting blisters (eqs. 7-11): the network, the integrators
(compiled in :mod:`.kernel`, one file: numba's on-disk cache does not track
jitted callees in other files) and the skip rule.

- :mod:`.network`    the lattice, its weighted Laplacian K and K's symbolic analysis
- :mod:`.integrate`  site pressures, the feed, implicit time integration
- :mod:`.kernel`     compiled right-hand side, factorisation, Newton and time loops
- :mod:`.skiprule`   replicates whose answer is known without integrating
"""
from blistercli.lattice.integrate import (BDF_NEWTON_TOL, METHODS, NEWTON_TOL, Feed, Result, SiteModel,  # noqa: F401
                        draw_radii, integrate, warm_up)
from blistercli.lattice.network import (LINEAR_SOLVERS, Lattice, factor_workspace, iterative_analysis,  # noqa: F401
                      lattice_operator, linear_solver_for, neighbour_matrix, pair_matrix,
                      supernode_analysis, symbolic_analysis)
