"""Stale files are reported and not reused; a failed write leaves earlier results intact."""
import errno

import h5py
import numpy as np
import pytest
import yaml

from blistercli import __version__, io, pvtable
from clihelp import run


def test_table_from_another_version_is_detected_and_rebuilt(tmp_path):
    out = tmp_path / "t.h5"
    run("pv-table", "--out", out, cwd=tmp_path, check=True)
    with h5py.File(out, "r+") as f:
        f.attrs["package_version"] = "0.0.1"
    proc = run("pv-table", "--out", out, cwd=tmp_path, check=True)
    assert "version 0.0.1" in proc.stderr and "rebuilt" in proc.stderr
    with h5py.File(out) as f:
        assert f.attrs["package_version"] == __version__


def test_parts_from_another_version_are_recomputed(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"replicates": 2, "lattice": {"sites": 4}, "alpha": [1.0]}))
    out = tmp_path / "o"
    run("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    part = sorted((out / "parts").glob("*.npz"))[0]
    with np.load(part) as z:
        data = {k: z[k] for k in z.files}
    data["package_version"] = np.asarray("0.0.1")
    with open(part, "wb") as fh:
        np.savez(fh, **data)
    proc = run("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "another version or config" in proc.stderr and "1 of 2 replicates to run" in proc.stderr


def test_disk_full_while_writing_leaves_the_previous_table_intact(tmp_path, monkeypatch):
    out = tmp_path / "t.h5"
    inputs = pvtable.resolve_table_inputs({})
    pvtable.write_table(out, inputs)
    before = out.read_bytes()

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(io, "add_dataset", full)
    other = pvtable.resolve_table_inputs({"cases": [{"R0_m": 1e-3, "H_m": 2e-5, "E_Pa": 1e6}]})
    with pytest.raises(OSError):
        pvtable.write_table(out, other)
    assert out.read_bytes() == before
    assert not list(tmp_path.glob(".t.h5.*"))          # the temporary file is gone too
