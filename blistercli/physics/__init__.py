"""The physics of the paper, one concept per module of plain functions (SI units
unless a name says otherwise; docs/glossary.md). Nothing here reads a config:
commands resolve their configs into the objects these functions take.

- :mod:`.gel`                Flory-Rehner pressure and swelling (eq. 1, Fig. 2); :class:`Gel`
- :mod:`.membrane`           neo-Hookean constitutive law and peel energy release rate (eqs. 3-4)
- :mod:`.fixed_neck`         the skin's equilibrium shape at fixed neck, by collocation (eq. 2)
- :mod:`.master`             the dimensionless master P-V curve and its cache
- :mod:`.delamination`       neck growth once G reaches G0 (eq. 4, Fig. 4)
- :mod:`.skin`               the dimensional skin of a case: modulus, critical point; :class:`SkinParams`
- :mod:`.single_blister`     one blister fed by V_g: equilibria, beta, the boundary (eqs. 5-6, Figs. 5-6)
- :mod:`.lattice_criterion`  whether a lattice sharing one gel grows a blister (quasi-static)
- :mod:`.scaling`            the paper's scaling prediction of the density (eqs. 10-11)
"""
