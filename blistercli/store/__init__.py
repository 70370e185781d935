"""Files on disk, one owner per format: atomic writes, stamps, the user cache, and
one module per kind of file (ensemble folders, P-V tables, phase diagrams,
calibrations). Nothing else reads or writes these files."""
