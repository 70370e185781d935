"""Figures (matplotlib, the optional extra ``plot``). They take data objects read by
the store, never paths, and compute nothing a workflow did not store beyond
evaluating the model's own curves."""
