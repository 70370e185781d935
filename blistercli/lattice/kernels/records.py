"""The records the compiled kernels take, as named tuples (numba types them natively;
inside a kernel they unpack as plain tuples). Built by lattice.network and
lattice.integrate; every array is one value per site unless said otherwise."""
from collections import namedtuple

# the site model: v_c/r^3 and 1/(r p_c) per site, the delamination onset v_d, and the
# master curve's uniform log-table (first node, step, Hermite coefficients, slope past it)
Site = namedtuple("Site", "v_scale p_scale v_d s0 h coef k_hi")
# the feed: alpha (< 0: Darcy), l/l_c, V_c/V_s, and eq. 1 at the case's T in SI units
# (J_s, c rho R T, R T / v_w, chi0, chi1 of chi = chi0 + chi1 phi, P_c)
FeedTerms = namedtuple("FeedTerms", "alpha l_over_lc vc_over_vs J_s elastic osmotic chi0 chi1 P_c")
# K as CSC and as padded rows (each row's columns and weights)
Net = namedtuple("Net", "indptr indices data row_cols row_weights")
# the supernodes of L: first columns, their rows (pointers, indices), the update
# positions and their offsets, and the updates' accumulator
Supernodes = namedtuple("Supernodes", "start Rp Ri Wpos Woff acc")
# the Newton matrix's workspace: K's rows and columns, its lower-triangle entries and their
# places in L, K's largest column sum, L's pattern and values (iterative: MINRES's vectors),
# the pivots, the row scaling, the ordering, w = A^-1 1, a work vector (iterative: the
# preconditioner), the supernodes, and memory = [factorised c (0: none), Newton's last
# eta, 1 if w is solved for, MINRES iterations so far]
Workspace = namedtuple("Workspace", "Krow Kcol Klow Kpos kmax Lp Li Lx pivots scale perm w work sn memory")
# the history the loops record, a row per recorded step
HistoryBuffer = namedtuple("HistoryBuffer", "t V_star n_inflated injected influx")
# the earlier read point: its fraction of the peak influx, the state kept there, and
# info = [kept, t, steps, V*, number inflated, steps below each fraction (2)]
ReadState = namedtuple("ReadState", "fraction v neck info")
