"""docs/tutorial.md, executed: every file it shows is written and every command it shows
runs, in order, in one folder, so the tutorial cannot rot."""
import re
import shlex
from pathlib import Path

import pytest

from helpers import invoke

TUTORIAL = Path(__file__).parents[2] / "docs" / "tutorial.md"
BLOCK = re.compile(r"```(yaml file=(?P<file>\S+)|console)\n(?P<body>.*?)```", re.S)


def _steps():
    for m in BLOCK.finditer(TUTORIAL.read_text()):
        if m.group("file"):
            yield "file", m.group("file"), m.group("body")
        else:
            for line in m.group("body").splitlines():
                if line.startswith("$ "):
                    yield "command", shlex.split(line[2:]), None


@pytest.mark.workflow
def test_the_tutorial_runs_as_written(tmp_path):
    steps = list(_steps())
    assert sum(kind == "command" for kind, *_ in steps) >= 5
    for kind, what, body in steps:
        if kind == "file":
            (tmp_path / what).write_text(body)
            continue
        assert what[0] == "blister", what
        invoke("-q", *what[1:], cwd=tmp_path, check=True)
    # what the tutorial says its commands leave behind
    assert (tmp_path / "runs/my-fit/report.md").read_text().count("95 % interval") >= 1
    from blistercli.store.ensemble import read_summary
    rows = read_summary(tmp_path / "runs/my-conditions")
    assert [r["case"] for r in rows][:2] == ["rho0.80_T315K", "rho0.80_T325K"]
    assert all(r["prediction_q16_per_mm2"] <= r["prediction_q84_per_mm2"] for r in rows)
    assert sorted(p.name for p in (tmp_path / "runs/my-conditions/figures").glob("*.pdf")) == \
        ["ensemble-rho-T.pdf", "ensemble-surface.pdf"]
    assert (tmp_path / "runs/my-phase/phase-fig6a.png").exists()
