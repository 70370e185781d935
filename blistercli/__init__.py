"""blistercli: blistering of thermo-sensitive (PNIPAm) hydrogels.

The layers, from the physics up (docs/model.md maps each to the paper; the README's
"Where things live" says what may import what):

- :mod:`blistercli.physics`      gel, skin, master curve, delamination, one blister, criteria
- :mod:`blistercli.lattice`      N x N lattices of interacting blisters (compiled kernels)
- :mod:`blistercli.calibration`  the search and the uncertainty of a fit (plain numerics)
- :mod:`blistercli.config`       the schema, the shared sections, the resolved specs
- :mod:`blistercli.store`        every file the tool writes or reads, one owner per format
- :mod:`blistercli.workflows`    ensemble, pvtable, phasediagram, calibrate, paper
- :mod:`blistercli.viz`          the figures, from the store's data objects
- :mod:`blistercli.commands`     the ``blister`` command line
"""
import logging

__version__ = "0.13.0"

logger = logging.getLogger("blistercli")
logger.addHandler(logging.NullHandler())
