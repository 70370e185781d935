"""blistercli: blistering of thermo-sensitive (PNIPAm) hydrogels.

The layers, from the physics up (docs/model.md maps each to the paper):

- :mod:`blistercli.physics`    gel, skin, master curve, delamination, one blister, criteria
- :mod:`blistercli.lattice`    N x N lattices of interacting blisters (compiled integrators)
- :mod:`blistercli.ensemble`   seeded replicates, resumable runs, the results files
- :mod:`blistercli.parameters` the shared config sections (skin, gel, lattice) and their objects
- :mod:`blistercli.io`         config schema, atomic writes, HDF5 stamps, the cache folder
- :mod:`blistercli.commands`   the ``blister`` command line
- :mod:`blistercli.pvtable`, :mod:`blistercli.phasediagram`, :mod:`blistercli.paper`,
  :mod:`blistercli.plots`      what the commands write
"""
import logging

__version__ = "0.7.0"

logger = logging.getLogger("blistercli")
logger.addHandler(logging.NullHandler())
