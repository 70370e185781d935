"""Stale, damaged or misplaced files are reported and not reused; a failed write leaves
earlier results intact; a config with a repeated key is refused."""
import errno
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest

from blistercli import __version__
from blistercli.config import pvtable as pvtable_config
from blistercli.store import ensemble as ensemble_store
from blistercli.errors import InputError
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
    src, dst = out / "parts" / "alpha3.00_r00000.npz", out / "parts" / "alpha3.00_r00001.npz"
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
        pvtable.write_table(out, other, force=True)         # a replacement asked for
    assert out.read_bytes() == before
    assert not list(tmp_path.glob(".t.h5.*"))          # the temporary file is gone too


# ---------------------------------------------------------------------------- caches

@pytest.fixture
def own_cache(tmp_path, monkeypatch):
    """A cache folder of this test's own, with the in-memory copies forgotten."""
    monkeypatch.setenv("BLISTERCLI_CACHE_DIR", str(tmp_path / "cache"))
    _forget_memory(monkeypatch)
    return tmp_path / "cache"


def _forget_memory(monkeypatch):
    """Drop the in-process copies of the master curve and the lattice analyses, so the
    next command reads the (damaged) cache files."""
    from blistercli.lattice import network
    from blistercli.store import curves
    monkeypatch.setattr(curves, "_MEMORY", {})
    monkeypatch.setattr(network, "_ANALYSES", {})


def _damage_npz(path, how):
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    if how == "truncated":
        raw = path.read_bytes()
        path.write_bytes(raw[: len(raw) // 3])
        return
    if how == "other arrays":                  # the right stamp, arrays under other names
        data = {(f"x_{k}" if k not in ("package", "package_version", "format_version", "kind", "input_hash")
                 else k): v for k, v in data.items()}
    elif how == "quarter length":              # the right stamp, a consistent but shorter table
        data = {k: (v[::4] if v.ndim == 1 and v.size > 100 else v) for k, v in data.items()}
    with open(path, "wb") as fh:
        np.savez(fh, **data)


@pytest.mark.parametrize("how", ["truncated", "other arrays", "quarter length"])
def test_a_damaged_master_curve_cache_is_reported_rebuilt_and_changes_nothing(tmp_path, own_cache, monkeypatch,
                                                                              clean_run, how):
    cfg, _, summary = clean_run
    out = tmp_path / "o"
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)       # fills this cache
    (cache,) = own_cache.glob("master-*.npz")
    _damage_npz(cache, how)
    _forget_memory(monkeypatch)
    proc = invoke("ensemble", cfg, "--out", tmp_path / "again", cwd=tmp_path)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr
    line, = [l for l in proc.stderr.splitlines() if cache.name in l]
    assert "rebuilt" in line
    assert ensemble_store.read_summary(tmp_path / "again") == summary
    for command in (["pv-table", "--out", tmp_path / "t.h5"], ["phase-diagram", "--out", tmp_path / "p.h5",
                                                               "--rho-points", "5", "--T-points", "4"]):
        _damage_npz(cache, how)
        _forget_memory(monkeypatch)
        assert invoke(*command, cwd=tmp_path).returncode == 0


@pytest.mark.parametrize("how", ["truncated", "another size", "other arrays"])
def test_a_damaged_lattice_analysis_cache_never_hangs_or_crashes(tmp_path, own_cache, monkeypatch, how):
    """A 10 x 10 analysis copied over the 6 x 6 one's name hung the kernels; now its stamp
    (the lattice it analyses) gives it away."""
    import yaml
    base = {"replicates": 2, "alpha": [1.0], "read": {"water_fraction": 0.05}}
    for n in (6, 10):
        (tmp_path / f"n{n}.yaml").write_text(yaml.safe_dump(dict(base, lattice={"sites": n, "spacing_m": 2e-3})))
        invoke("ensemble", tmp_path / f"n{n}.yaml", "--out", tmp_path / f"clean{n}", "-q", cwd=tmp_path, check=True)
    small = own_cache / "lattice-6-1.npz"
    if how == "another size":
        shutil.copyfile(own_cache / "lattice-10-1.npz", small)
    else:
        _damage_npz(small, how)
    _forget_memory(monkeypatch)
    proc = invoke("ensemble", tmp_path / "n6.yaml", "--out", tmp_path / "again", cwd=tmp_path, check=True)
    line, = [l for l in proc.stderr.splitlines() if small.name in l]
    assert {"truncated": "damaged", "another size": "other inputs", "other arrays": "unexpected arrays"}[how] in line
    assert "rebuilt" in line
    assert ensemble_store.read_summary(tmp_path / "again") == ensemble_store.read_summary(tmp_path / "clean6")


# ---------------------------------------------------------------------------- the user's files

@pytest.mark.parametrize("command, name", [(["pv-table"], "notes.txt"), (["pv-table"], "other.h5"),
                                           (["phase-diagram", "--rho-points", "5", "--T-points", "4"], "my.yaml"),
                                           (["phase-diagram", "--rho-points", "5", "--T-points", "4"], "t.h5")])
def test_an_output_path_holding_a_file_the_tool_did_not_write_is_refused(tmp_path, command, name):
    """A text file, a foreign HDF5 file, or the tool's file of another kind: refused in one
    line, left as it was; --force replaces it."""
    target = tmp_path / name
    if name == "other.h5":
        with h5py.File(target, "w") as f:
            f["x"] = [1.0]
    elif name == "t.h5":
        invoke("pv-table", "--out", target, "-q", cwd=tmp_path, check=True)      # a pv-table, not a diagram
    else:
        target.write_text("my notes\n")
    before = target.read_bytes()
    proc = invoke(*command, "--out", target, cwd=tmp_path)
    assert_one_line_error(proc, "--out", str(target), "--force")
    assert target.read_bytes() == before
    invoke(*command, "--out", target, "--force", "-q", cwd=tmp_path, check=True)
    assert target.read_bytes() != before


def test_an_ensemble_folder_with_the_users_files_is_refused(tmp_path):
    import yaml
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(SMALL))
    for mine in ("summary.csv", "config.yaml"):            # a config of the user's own, too
        out = tmp_path / mine.replace(".", "-")
        out.mkdir()
        (out / mine).write_text("my own file\n")
        proc = invoke("ensemble", tmp_path / "c.yaml", "--out", out, cwd=tmp_path)
        assert_one_line_error(proc, "--out", mine, "did not write")
        # --force writes beside a user's files, never over them (issue 35)
        proc = invoke("ensemble", tmp_path / "c.yaml", "--out", out, "--force", cwd=tmp_path)
        assert_one_line_error(proc, "--out", mine, "--force does not replace")
        assert (out / mine).read_text() == "my own file\n" and not (out / "results.h5").exists()
    out = tmp_path / "notes"
    out.mkdir()
    for name in ("notes.txt", "a.md", "b.md", "c.md"):
        (out / name).write_text("mine\n")
    assert_one_line_error(invoke("ensemble", tmp_path / "c.yaml", "--out", out, cwd=tmp_path),
                          "a.md, b.md, c.md and 1 more")
    invoke("ensemble", tmp_path / "c.yaml", "--out", out, "--force", "-q", cwd=tmp_path, check=True)
    assert (out / "results.h5").exists() and (out / "notes.txt").read_text() == "mine\n"


@pytest.mark.parametrize("name", ["../../escaped", "/abs/path", "..", ".hidden", "a\\\\b"])
def test_a_run_name_that_is_a_path_is_refused(tmp_path, name):
    import yaml
    (tmp_path / "work").mkdir()
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(dict(SMALL, name=name)))
    proc = invoke("ensemble", tmp_path / "c.yaml", cwd=tmp_path / "work")
    assert_one_line_error(proc, "name", "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml", "work"]
    assert list((tmp_path / "work").iterdir()) == []


@pytest.mark.parametrize("damage", ["summary truncated", "dataset deleted", "summary deleted"])
def test_up_to_date_means_checked(clean_run, tmp_path, damage):
    """A re-run with nothing to compute verifies the outputs; damaged ones are written again
    from the parts, equal to a clean run's."""
    cfg, folder, summary = clean_run
    out = tmp_path / "o"
    shutil.copytree(folder, out)
    if damage == "summary truncated":
        text = (out / "summary.csv").read_text()
        (out / "summary.csv").write_text(text[: len(text) // 2])
    elif damage == "summary deleted":
        (out / "summary.csv").unlink()
    else:
        with h5py.File(out / "results.h5", "r+") as f:
            del f["cases/alpha3.00/history"]
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "0 of 6 replicates to run" in proc.stderr and "up to date" not in proc.stderr
    assert ensemble_store.read_summary(out) == summary
    assert ensemble_store.EnsembleFolder(out).up_to_date(
        yaml_load(out / "config.yaml"), ["alpha1.00", "alpha3.00"], 3) is None
    again = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "up to date" in again.stderr


def yaml_load(path):
    import yaml
    return yaml.safe_load(path.read_text())


def test_the_documented_integer_limits_are_integers():
    from blistercli.config import ensemble as config
    assert config.resolve(dict(SMALL, seed=2**63 - 1)).seed == 2**63 - 1
    with pytest.raises(InputError, match=r"9223372036854775808 is out of range.*9223372036854775807"):
        config.resolve(dict(SMALL, seed=2**63))


def test_a_name_longer_than_the_file_system_takes_is_a_clear_error(tmp_path):
    import yaml
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(SMALL))
    proc = invoke("ensemble", tmp_path / "c.yaml", "--out", tmp_path / ("x" * 300), cwd=tmp_path)
    assert_one_line_error(proc, "--out", "255 bytes")
    proc = invoke("pv-table", "--out", tmp_path / ("y" * 300 + ".h5"), cwd=tmp_path)
    assert_one_line_error(proc, "--out", "255 bytes")


# ---------------------------------------------------------------------------- readers

@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """A P-V table and a phase diagram to damage."""
    d = tmp_path_factory.mktemp("outputs")
    invoke("pv-table", "--out", d / "t.h5", "--R0-m", "1e-3", "-q", cwd=d, check=True)
    invoke("phase-diagram", "--out", d / "p.h5", "--rho-points", "5", "--T-points", "4", "-q", cwd=d, check=True)
    return d


@pytest.mark.parametrize("source, damage, words", [
    ("t.h5", lambda f: f["master"].__delitem__("p"), ["P-V table", "p"]),
    ("t.h5", lambda f: f["master"].attrs.__delitem__("p_max"), ["P-V table", "p_max"]),
    ("p.h5", lambda f: f["grid"].__delitem__("beta"), ["phase diagram", "beta"]),
    ("run", lambda f: f["cases/alpha1.00"].__delitem__("history"), ["ensemble", "history"]),
])
def test_plot_of_a_damaged_output_names_the_file_and_what_is_missing(outputs, clean_run, tmp_path, source,
                                                                     damage, words):
    if source == "run":
        target = tmp_path / "run"
        shutil.copytree(clean_run[1], target)
        h5 = target / "results.h5"
    else:
        target = h5 = tmp_path / source
        shutil.copyfile(outputs / source, target)
    with h5py.File(h5, "r+") as f:
        damage(f)
    assert_one_line_error(invoke("plot", target, cwd=tmp_path), "RUN", str(h5 if source != "run" else target),
                          "damaged", *words)


@pytest.mark.parametrize("what, words", [
    ("empty folder", ["not an ensemble folder"]), ("half-written run", ["unfinished", "again"]),
    ("text file", ["not a readable HDF5 file"]), ("calibration folder", ["unfinished calibration", "again"]),
    ("foreign hdf5", ["not written by blistercli"])])
def test_plot_of_what_is_not_a_finished_output_says_what_it_is(clean_run, tmp_path, what, words):
    target = tmp_path / "x"
    if what == "empty folder":
        target.mkdir()
    elif what == "half-written run":
        shutil.copytree(clean_run[1], target)
        (target / "results.h5").unlink()
    elif what == "text file":
        target.write_text("not hdf5\n")
    elif what == "calibration folder":
        target.mkdir()
        (target / "evaluations").mkdir()
        (target / "calibration.json").write_text("{}")
    else:
        with h5py.File(target, "w") as f:
            f["x"] = [1.0]
    proc = invoke("plot", target, cwd=tmp_path)
    assert_one_line_error(proc, "RUN", *words)
    assert "could not write" not in proc.stderr


def _silent_server():
    """A loopback port that accepts connections and never answers (closed with the test)."""
    import socket
    import threading
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(4)
    held = []

    def accept():
        for _ in range(4):
            try:
                held.append(srv.accept()[0])
            except OSError:
                return
    threading.Thread(target=accept, daemon=True).start()
    return srv, held


def _http_server():
    import threading
    from http.server import BaseHTTPRequestHandler, HTTPServer

    class Quiet(BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass
    srv = HTTPServer(("127.0.0.1", 0), Quiet)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    return srv


@pytest.mark.parametrize("kind", ["silent", "http"])
def test_a_scheduler_that_does_not_answer_as_dask_is_refused_in_bounded_time(tmp_path, monkeypatch, kind):
    """It hung (killed at 60 s) with Client(timeout="5s") set: the hang was in the handshake."""
    import time

    import yaml
    pytest.importorskip("dask.distributed")
    from blistercli.workflows.ensemble import runner
    monkeypatch.setattr(runner, "SCHEDULER_TIMEOUT_S", 1.0)
    if kind == "silent":
        srv, held = _silent_server()
        port, close = srv.getsockname()[1], lambda: [c.close() for c in held] + [srv.close()]
    else:
        srv = _http_server()
        port, close = srv.server_address[1], lambda: (srv.shutdown(), srv.server_close())
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(SMALL))
    try:
        started = time.perf_counter()
        proc = invoke("ensemble", tmp_path / "c.yaml", "--out", tmp_path / "o", "--backend", "dask",
                      "--scheduler", f"tcp://127.0.0.1:{port}", cwd=tmp_path)
        took = time.perf_counter() - started
    finally:
        close()
    assert_one_line_error(proc, "--scheduler", "Dask scheduler")
    assert took < 10.0


# ---------------------------------------------------------------------------- calibrations

def _observations(d, fit, density=0.01):
    import yaml
    (d / "base.yaml").write_text(yaml.safe_dump({"seed": 3, "replicates": 1, "n_jobs": 1,
                                                 "lattice": {"sites": 4, "spacing_m": 2e-3}}))
    (d / "obs.yaml").write_text(yaml.safe_dump({
        "base": "base.yaml", "fit": fit,
        "observations": [{"rho_rel": 0.54, "T_K": 330.0, "density_per_mm2": density, "std_per_mm2": 0.01}]}))
    return d / "obs.yaml"


@pytest.fixture(scope="module")
def small_fit(tmp_path_factory, default_curve):
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    d = tmp_path_factory.mktemp("fit")
    obs = _observations(d, {"site.l_over_lc": [0.001, 1000.0]})          # the key's documented range
    result = cal.calibrate(obs, d / "out", mapper=serial_map, curve=default_curve, max_evaluations=4)
    return d, obs, result


def test_bounds_at_a_keys_documented_range_are_accepted_and_kept(small_fit):
    _, _, result = small_fit
    x = np.array([t.x[0] for t in result.trace])
    assert result.evaluations >= 4 and np.all((x >= 0.001) & (x <= 1000.0))


@pytest.mark.parametrize("damage", ["another x", "truncated"])
def test_a_stored_evaluation_is_checked_against_its_x_and_reported(small_fit, tmp_path, default_curve, damage):
    """An evaluation holding another parameter value than its name says moved a fit before
    (the stored x was never compared); now it is reported and recomputed."""
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    d, obs, result = small_fit
    out = tmp_path / "out"
    shutil.copytree(d / "out", out)
    files = sorted((out / "evaluations").glob("*.npz"))
    if damage == "another x":
        shutil.copyfile(files[0], files[1])
    else:
        files[1].write_bytes(files[1].read_bytes()[:100])
    import logging
    records = []
    handler = logging.Handler()
    handler.emit = records.append
    logging.getLogger("blistercli").addHandler(handler)
    try:
        again = cal.calibrate(obs, out, mapper=serial_map, curve=default_curve, max_evaluations=4)
    finally:
        logging.getLogger("blistercli").removeHandler(handler)
    said = [r.getMessage() for r in records if files[1].name in r.getMessage()]
    assert len(said) == 1 and ("holds x" if damage == "another x" else "damaged") in said[0]
    assert again.fit == result.fit and again.objective == pytest.approx(result.objective)


def test_a_folder_holding_another_calibration_is_refused(small_fit, tmp_path):
    d, _, _ = small_fit
    out = tmp_path / "out"
    shutil.copytree(d / "out", out)
    report = (out / "report.md").read_text()
    (tmp_path / "other").mkdir()
    other = _observations(tmp_path / "other", {"site.l_over_lc": [0.01, 10.0]}, density=0.02)
    proc = invoke("calibrate", other, "--out", out, cwd=tmp_path)
    assert_one_line_error(proc, "--out", "another calibration", "--force")
    assert (out / "report.md").read_text() == report


def test_a_calibration_folder_with_the_users_files_is_refused(tmp_path):
    obs = _observations(tmp_path, {"site.l_over_lc": [0.01, 10.0]})
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.md").write_text("my report\n")
    assert_one_line_error(invoke("calibrate", obs, "--out", out, cwd=tmp_path), "--out", "--force")
    assert (out / "report.md").read_text() == "my report\n"


@pytest.mark.parametrize("command, dataset", [(["pv-table"], "cases/case_000/P_Pa"),
                                              (["phase-diagram", "--rho-points", "5", "--T-points", "4"],
                                               "grid/gamma")])
def test_a_table_with_the_right_stamp_but_a_dataset_gone_is_rebuilt(tmp_path, command, dataset):
    args = ["--rho-rel", "1"] if command == ["pv-table"] else []
    out = tmp_path / "x.h5"
    invoke(*command, *args, "--out", out, "-q", cwd=tmp_path, check=True)
    with h5py.File(out, "r+") as f:
        del f[dataset]
    proc = invoke(*command, *args, "--out", out, cwd=tmp_path, check=True)
    assert "up to date" not in proc.stderr and "damaged" in proc.stderr
    with h5py.File(out) as f:
        assert dataset in f


def test_a_part_with_the_right_stamp_but_short_arrays_is_recomputed(clean_run, tmp_path):
    cfg, out, summary, parts = _copy(clean_run, tmp_path)
    with np.load(parts[1]) as z:
        data = {k: z[k] for k in z.files}
    data["v"] = data["v"][:5]                          # a cut-short array under a good stamp
    with open(parts[1], "wb") as fh:
        np.savez(fh, **data)
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "damaged" in proc.stderr and "1 of 6 replicates to run" in proc.stderr
    assert ensemble_store.read_summary(out) == summary


def test_plot_into_a_place_that_cannot_be_written_is_a_clear_error(clean_run, tmp_path):
    """Where the figures would go is taken (a file named figures): exit 2 before drawing,
    however privileged the user (a read-only folder is not, for root)."""
    target = tmp_path / "run"
    shutil.copytree(clean_run[1], target)
    (target / "figures").write_text("in the way\n")
    assert_one_line_error(invoke("plot", target, cwd=tmp_path), "--out")


def test_plot_of_a_calibration_draws_its_profiles(small_fit, tmp_path):
    """A calibration folder (or its calibration.h5) is blistercli's: plotted, not refused:
    its profiles, and each observation beside the model."""
    import matplotlib.image
    d, _, _ = small_fit
    out = tmp_path / "cal"
    shutil.copytree(d / "out", out)
    for target in (out, out / "calibration.h5"):
        figures = invoke("plot", target, cwd=tmp_path, check=True).stdout.split()
        assert [Path(f).name for f in figures] == ["profiles.png", "observations.png"]
        for figure in figures:
            img = matplotlib.image.imread(figure)
            assert min(img.shape[:2]) >= 300 and np.std(img[..., :3]) > 0.02


def test_outputs_get_the_mode_the_umask_gives_and_no_lock_stays(tmp_path):
    """Written through a temporary file, outputs were left 0600 whatever the umask, so
    labmates could not read them; and a finished run left its .lock behind."""
    import os
    import stat

    import yaml
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(SMALL))
    old = os.umask(0o022)
    try:
        invoke("ensemble", tmp_path / "c.yaml", "--out", tmp_path / "o", "-q", cwd=tmp_path, check=True)
    finally:
        os.umask(old)
    for name in ("config.yaml", "results.h5", "summary.csv"):
        assert stat.S_IMODE((tmp_path / "o" / name).stat().st_mode) == 0o644, name
    assert not (tmp_path / "o" / ".lock").exists()


def test_a_killed_writers_temporary_files_are_removed_on_resume(clean_run, tmp_path, small_fit):
    """Issue 34: kill -9 can leave a 0-byte .NAME.XXXX.tmp in parts/ or a calibration's
    evaluations/; the next run, holding the lock, removes them (and nothing else)."""
    cfg, out, summary, parts = _copy(clean_run, tmp_path)
    stale = [out / "parts" / f".{parts[0].name}.abc123.tmp", out / ".results.h5.x1.tmp"]
    for p in stale:
        p.write_bytes(b"")
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    assert not any(p.exists() for p in stale) and ensemble_store.read_summary(out) == summary
    d, obs, _ = small_fit
    shutil.copytree(d / "out", tmp_path / "fit")
    left = tmp_path / "fit" / "evaluations" / ".e.npz.zz9.tmp"
    left.write_bytes(b"")
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    cal.calibrate(obs, tmp_path / "fit", mapper=serial_map, max_evaluations=4)
    assert not left.exists()


def test_the_search_budget_is_the_users_to_set(tmp_path):
    """Issue 35: --max-evaluations reaches the search, and the report says it stopped there."""
    obs = _observations(tmp_path, {"site.l_over_lc": [0.01, 10.0]})
    invoke("calibrate", obs, "--out", tmp_path / "f", "--max-evaluations", "4", "--n-jobs", "1", "-q",
           cwd=tmp_path, check=True)
    assert "stopped at the budget of 4 evaluations" in (tmp_path / "f" / "report.md").read_text()
    assert_one_line_error(invoke("calibrate", obs, "--out", tmp_path / "g", "--max-evaluations", "2", cwd=tmp_path),
                          "--max-evaluations")


def test_the_number_of_parameter_sets_is_the_users_to_set(tmp_path):
    """--parameter-sets sets how many sets a prediction draws (its help names the default)."""
    import h5py

    from blistercli.config.observations import PARAMETER_SETS
    obs = _observations(tmp_path, {"site.l_over_lc": [0.01, 10.0]})
    invoke("calibrate", obs, "--out", tmp_path / "f", "--max-evaluations", "4", "--parameter-sets", "3",
           "--n-jobs", "1", "-q", cwd=tmp_path, check=True)
    with h5py.File(tmp_path / "f" / "calibration.h5") as f:
        assert f["samples"].shape[0] == 3
    assert f"budget.parameter_sets, whose default is {PARAMETER_SETS})" in invoke("calibrate", "--help").stdout.replace("\n", " ").replace("  ", " ")


def test_the_observations_files_budget_sets_both_budgets_and_the_warning_names_its_key(tmp_path):
    """Issue 35: budget.max_evaluations and budget.parameter_sets in the file reach the
    search and the samples; the terminal's warning says which key to raise; a bad value is
    refused in one line naming the key."""
    import h5py
    import yaml
    obs = _observations(tmp_path, {"site.l_over_lc": [0.01, 10.0]})
    raw = yaml.safe_load(obs.read_text())
    obs.write_text(yaml.safe_dump(dict(raw, budget={"max_evaluations": 5, "parameter_sets": 3})))
    out = invoke("calibrate", obs, "--out", tmp_path / "f", "--n-jobs", "1", cwd=tmp_path, check=True)
    report = (tmp_path / "f" / "report.md").read_text()
    assert "stopped at the budget of 5 evaluations" in report
    with h5py.File(tmp_path / "f" / "calibration.h5") as f:        # a budget it passed says by how much
        import re
        made = re.search(r"it made (\d+): the design takes at least 2", report)
        assert made and 5 < int(made.group(1)) < len(f["objective"])      # the profiles came on top
    assert "raise budget.max_evaluations" in out.stderr
    with h5py.File(tmp_path / "f" / "calibration.h5") as f:
        assert f["samples"].shape[0] == 3
    obs.write_text(yaml.safe_dump(dict(raw, budget={"max_evaluations": 2})))
    assert_one_line_error(invoke("calibrate", obs, "--out", tmp_path / "g", cwd=tmp_path), "budget.max_evaluations")
    obs.write_text(yaml.safe_dump(dict(raw, budget={"evaluations": 20})))
    assert_one_line_error(invoke("calibrate", obs, "--out", tmp_path / "g", cwd=tmp_path), "budget.evaluations")


def test_the_calibrate_progress_bar_only_moves_on_and_ends_full(tmp_path, default_curve, monkeypatch):
    """Issue 35: the bar over the search and the profiles never falls back when its label
    changes, and ends at 100 %."""
    import tqdm

    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    seen = []

    class Recording(tqdm.tqdm):
        def refresh(self, *a, **k):
            seen.append((self.n / self.total, self.desc))
            return super().refresh(*a, **k)

        def update(self, n=1):
            super().update(n)
            seen.append((self.n / self.total, self.desc))
    monkeypatch.setattr(tqdm, "tqdm", Recording)
    obs = _observations(tmp_path, {"site.l_over_lc": [0.01, 10.0]})
    cal.calibrate(obs, tmp_path / "f", mapper=serial_map, curve=default_curve, max_evaluations=4, progress=True)
    fractions = [f for f, _ in seen]
    assert {d for _, d in seen} >= {"calibrate: search", "calibrate: profiles"}
    assert all(b >= a for a, b in zip(fractions, fractions[1:])), seen
    assert fractions[-1] == 1.0
