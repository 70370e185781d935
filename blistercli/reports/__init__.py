"""Reports rendered from result records alone (as viz/ draws figures from data objects):
the calibration's report.md and ``blister paper``'s comparison table. No module here
imports a workflow (tests/test_layers.py)."""
