"""Stale, damaged or misplaced files are reported and not reused; a failed write leaves
earlier results intact; a config with a repeated key is refused."""
import errno
import shutil

import h5py
import numpy as np
import pytest

from blistercli import __version__
from blistercli.config import pvtable as pvtable_config
from blistercli.store import ensemble as ensemble_store
from blistercli.store import hdf5
from blistercli.workflows import pvtable
from helpers import assert_one_line_error, ensemble_run, invoke

SMALL = {"replicates": 3, "lattice": {"sites": 4}, "alpha": [1.0, 3.0],
         "read": {"water_fraction": 0.05}}


def test_table_from_another_version_is_detected_and_rebuilt(tmp_path):
    out = tmp_path / "t.h5"
    invoke("pv-table", "--out", out, cwd=tmp_path, check=True)
    with h5py.File(out, "r+") as f:
        f.attrs["package_version"] = "0.0.1"
    proc = invoke("pv-table", "--out", out, cwd=tmp_path, check=True)
    assert "version 0.0.1" in proc.stderr and "rebuilt" in proc.stderr
    with h5py.File(out) as f:
        assert f.attrs["package_version"] == __version__


@pytest.fixture(scope="module")
def clean_run(tmp_path_factory):
    return ensemble_run(tmp_path_factory.mktemp("clean"), SMALL)


def _copy(clean_run, tmp_path):
    cfg, folder, summary = clean_run
    out = tmp_path / "o"
    shutil.copytree(folder, out)
    (out / "results.h5").unlink()
    return cfg, out, summary, sorted((out / "parts").glob("*.npz"))


def test_parts_from_another_version_are_recomputed(clean_run, tmp_path):
    cfg, out, summary, parts = _copy(clean_run, tmp_path)
    with np.load(parts[0]) as z:
        data = {k: z[k] for k in z.files}
    data["package_version"] = np.asarray("0.0.1")
    with open(parts[0], "wb") as fh:
        np.savez(fh, **data)
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "another version or config" in proc.stderr and "1 of 6 replicates to run" in proc.stderr
    assert ensemble_store.read_summary(out) == summary


@pytest.mark.parametrize("damage", ["truncated", "other bytes", "empty"])
def test_a_damaged_part_is_reported_in_one_line_and_recomputed(clean_run, tmp_path, damage):
    """An interrupted copy, or a shared file system under Dask, can leave a part cut short or
    overwritten: the resume says so once and recomputes it; the summary is a clean run's."""
    cfg, out, summary, parts = _copy(clean_run, tmp_path)
    raw = parts[2].read_bytes()
    parts[2].write_bytes({"truncated": raw[: len(raw) // 2], "other bytes": b"\x00garbage" * 50,
                          "empty": b""}[damage])
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    lines = [line for line in proc.stderr.splitlines() if parts[2].name in line]
    assert len(lines) == 1 and "damaged" in lines[0] and "Traceback" not in proc.stderr
    assert "1 of 6 replicates to run" in proc.stderr
    assert ensemble_store.read_summary(out) == summary


def test_a_part_under_another_replicates_name_is_not_reused(clean_run, tmp_path):
    """Parts record their case, replicate and spawn key: one copied over another's name
    (here replicate 0 of the second case over replicate 1) is recomputed, not counted."""
    cfg, out, summary, parts = _copy(clean_run, tmp_path)
    src, dst = out / "parts" / "alpha_001_r00000.npz", out / "parts" / "alpha_001_r00001.npz"
    shutil.copyfile(src, dst)
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    line, = [line for line in proc.stderr.splitlines() if "another replicate" in line]
    assert dst.name in line
    assert ensemble_store.read_summary(out) == summary


@pytest.mark.parametrize("text, key, lines", [
    ("seed: 1\nalpha: [1]\nseed: 2\n", "seed", "lines 1 and 3"),
    ("alpha: [1]\nlattice:\n  sites: 4\n  sites: 5\n", "sites", "lines 3 and 4"),
    ("alpha: [1]\nlattice: {sites: 4, sites: 5}\n", "sites", "lines 2 and 2"),
])
def test_a_repeated_key_is_refused_naming_it_and_its_lines(tmp_path, text, key, lines):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(text)
    proc = invoke("ensemble", cfg, "--out", tmp_path / "o", cwd=tmp_path)
    assert_one_line_error(proc, f"'{key}' appears twice", lines)


def test_disk_full_while_writing_leaves_the_previous_table_intact(tmp_path, monkeypatch):
    out = tmp_path / "t.h5"
    inputs = pvtable_config.resolve({})
    pvtable.write_table(out, inputs)
    before = out.read_bytes()

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(hdf5, "add_dataset", full)
    other = pvtable_config.resolve({"cases": [{"skin": {"R0_m": 1e-3, "H_m": 2e-5, "E_Pa": 1e6}}]})
    with pytest.raises(OSError):
        pvtable.write_table(out, other)
    assert out.read_bytes() == before
    assert not list(tmp_path.glob(".t.h5.*"))          # the temporary file is gone too
