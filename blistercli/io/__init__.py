"""Files: config schema and YAML loading, atomic writes, self-describing HDF5, the
user cache folder, and the configs shipped with the package."""
