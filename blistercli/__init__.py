"""blistercli: blistering of thermo-sensitive (PNIPAm) hydrogels.

One physics concept per module of plain functions (SI units unless a name says
otherwise; see docs/glossary.md):

- :mod:`blistercli.gel`          Flory-Rehner swelling, eq. 1
- :mod:`blistercli.membrane`     neo-Hookean skin constitutive law, eq. 3-4
- :mod:`blistercli.skin`         axisymmetric skin equilibrium at fixed neck, eq. 2
- :mod:`blistercli.master`       the dimensionless master P-V curve (NOTES note 4)
- :mod:`blistercli.delamination` neck growth when G reaches G0, eq. 4
- :mod:`blistercli.pvtable`      HDF5 P-V lookup tables (``blister pv-table``)
"""
import logging

__version__ = "0.3.2"

logger = logging.getLogger("blistercli")
logger.addHandler(logging.NullHandler())
