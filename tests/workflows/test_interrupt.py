"""Interruptions and concurrent runs lose nothing (SIGKILL, SIGINT, a second run)."""
import csv
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from helpers import BLISTER, ensemble_run, invoke

CFG = {"name": "k", "seed": 3, "replicates": 6, "lattice": {"sites": 10},
       "alpha": [0.5, 2.0], "read": {"water_fraction": 0.3}}


def _summary(folder):
    with open(folder / "summary.csv") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    cfg, out, _ = ensemble_run(tmp_path_factory.mktemp("ref"), CFG)
    return cfg, _summary(out)


def _default_sigint():
    # a non-interactive shell may start CI with SIGINT ignored; a user's terminal does not
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(cfg, out, cwd):
    return subprocess.Popen([BLISTER, "ensemble", str(cfg), "--out", str(out), "--n-jobs", "1", "-q"],
                            cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint)


@pytest.mark.slow
def test_sigkill_at_random_points_then_resume(tmp_path, reference):
    cfg, ref = reference
    out = tmp_path / "out"
    rng = np.random.default_rng(11)
    kills = 0
    for _ in range(3):
        before = len(list((out / "parts").glob("*.npz")))
        proc = _start(cfg, out, tmp_path)
        # kill while the run is working: once it has written a part of this round (a fixed
        # sleep let a fast machine finish first), then a random moment later
        deadline = time.monotonic() + 60
        while (proc.poll() is None and time.monotonic() < deadline
               and len(list((out / "parts").glob("*.npz"))) <= before):
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.2))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait()
        # whatever was left opens cleanly: parts are whole, results.h5 absent or complete
        for part in (out / "parts").glob("*.npz"):
            np.load(part).close()
        if (out / "results.h5").exists():
            h5py.File(out / "results.h5", "r").close()
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    assert _summary(out) == ref
    assert kills >= 1


@pytest.mark.slow
def test_sigint_keeps_finished_work_and_says_how_to_resume(tmp_path, reference):
    cfg, ref = reference
    out = tmp_path / "out"
    proc = _start(cfg, out, tmp_path)
    # interrupt only once the run is working (a busy machine can take seconds to start it)
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline and not list((out / "parts").glob("*.npz")):
        time.sleep(0.05)
    if proc.poll() is not None:
        pytest.skip("the run finished before the interrupt")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "interrupted" in err and "resume" in err and "Traceback" not in err
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    assert _summary(out) == ref


@pytest.mark.slow
def test_second_run_into_the_same_folder_is_refused_or_agrees(tmp_path, reference):
    cfg, ref = reference
    out = tmp_path / "out"
    first = _start(cfg, out, tmp_path)
    time.sleep(0.7)
    second = _start(cfg, out, tmp_path)
    _, err2 = second.communicate(timeout=120)
    first.communicate(timeout=120)
    assert first.returncode == 0
    if second.returncode != 0:
        assert second.returncode == 2 and "another blister ensemble" in err2
    assert _summary(out) == ref
