"""Running the command line as a user would: in this process (``invoke``, the default:
no interpreter start-up per call) or through the installed console script (``run``,
for the few tests that need a real process: signals, the entry point itself)."""
import contextlib
import io
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

BLISTER = str(Path(sys.executable).with_name("blister"))


@dataclass
class Outcome:
    returncode: int
    stdout: str
    stderr: str


@contextlib.contextmanager
def _cwd(path):
    old = os.getcwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


def invoke(*args, cwd=None, check=False):
    """``blister ARGS`` through blistercli.commands.main.main, in this process."""
    from blistercli.commands.main import main
    out, err = io.StringIO(), io.StringIO()
    with _cwd(cwd or os.getcwd()), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    result = Outcome(code, out.getvalue(), err.getvalue())
    if check and code != 0:
        raise AssertionError(f"blister {' '.join(map(str, args))} failed:\n{result.stderr}")
    return result


def run(*args, cwd=None, check=False, env=None):
    """``blister ARGS`` through the installed console script, in a new process."""
    proc = subprocess.run([BLISTER, *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, env=env or dict(os.environ), timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"blister {' '.join(map(str, args))} failed:\n{proc.stderr}")
    return proc


def assert_one_line_error(proc, *words):
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    for w in words:
        assert w in lines[0], lines[0]


def run_case(spec, setup, curve, seed_seq, allow_skip=True):
    """One replicate of ``setup`` with the lattice, integrator and read points of ``spec``."""
    from blistercli.workflows.ensemble.replicate import run_replicate
    return run_replicate(setup, spec.lattice, spec.integrator, spec.read, curve, seed_seq, allow_skip)


def ensemble_run(folder, cfg):
    """Write ``cfg`` to ``folder``/c.yaml and run it into ``folder``/out; returns (config
    path, output folder, summary rows)."""
    import yaml

    from blistercli.store import ensemble as ensemble_store
    path = folder / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    invoke("ensemble", path, "--out", folder / "out", "-q", cwd=folder, check=True)
    return path, folder / "out", ensemble_store.read_summary(folder / "out")


def neo_hookean(raw, law="collapse"):
    """``raw`` on the paper's neo-Hookean skin under its calibration, read when the gel
    stalls (0.9's model, one config away from the physical default): the model the
    regression tests of its results pin. Keys ``raw`` names itself are kept."""
    raw = dict(raw)
    raw["skin"] = {"material": "neo-hookean", "modulus_law": law, **(raw.get("skin") or {})}
    raw["read"] = {"at": "stall", **(raw.get("read") or {})}
    return raw
