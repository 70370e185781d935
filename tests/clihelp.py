"""Run the installed ``blister`` console script as a user would."""
import os
import subprocess
import sys
from pathlib import Path

BLISTER = str(Path(sys.executable).with_name("blister"))


def run(*args, cwd=None, check=False, env=None):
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
