"""`make bench`: measured run time against error, written to docs/benchmarks.md.

The harness (harness.py) times and describes the machine; each section is its own
module. Sections can be chosen: ``python benchmarks/run.py master lattice``.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import bench_calibrate  # noqa: E402
import bench_coverage  # noqa: E402
import bench_lattice  # noqa: E402
import bench_master  # noqa: E402
import bench_phase  # noqa: E402
import bench_recovery  # noqa: E402
import bench_replicates  # noqa: E402
import bench_scaling  # noqa: E402
import bench_size  # noqa: E402
import bench_startup  # noqa: E402
from harness import DOCS, machine_lines  # noqa: E402

SECTIONS = {"master": bench_master.bench_master, "lattice": bench_lattice.bench_lattice,
            "size": bench_size.bench_size, "replicates": bench_replicates.bench_replicates,
            "default": bench_replicates.bench_default, "phase": bench_phase.bench_phase,
            "scaling": bench_scaling.bench_scaling, "pipelines": bench_scaling.bench_pipelines,
            "startup": bench_startup.bench_startup, "compile": bench_startup.bench_compile,
            "calibrate": bench_calibrate.bench_calibrate, "coverage": bench_coverage.bench_coverage,
            "recovery": bench_recovery.bench_recovery}


def main(argv):
    update = "--update" in argv
    chosen = [a for a in argv if a != "--update"] or list(SECTIONS)
    unknown = [c for c in chosen if c not in SECTIONS]
    if unknown:
        sys.exit(f"unknown section(s) {', '.join(unknown)}; choose from {', '.join(SECTIONS)}")
    if update:
        return _update(chosen)
    lines = ["# Benchmarks", "",
             "Written by `make bench` (benchmarks/run.py); every number below was measured in "
             "that one run on the machine listed at the end, unless a section says when it was "
             "measured again.", ""]
    for name in chosen:
        print(f"benchmark: {name}", file=sys.stderr)
        SECTIONS[name](lines)
    lines += machine_lines()
    DOCS.mkdir(exist_ok=True)
    (DOCS / "benchmarks.md").write_text("\n".join(lines))
    print("\n".join(lines))


def _update(chosen):
    """Measure the ``chosen`` sections again and put them in place of theirs in
    docs/benchmarks.md, each saying when (``python benchmarks/run.py --update calibrate``)."""
    import time
    path = DOCS / "benchmarks.md"
    text = path.read_text()
    for name in chosen:
        print(f"benchmark: {name}", file=sys.stderr)
        lines = []
        SECTIONS[name](lines)
        title = next(line for line in lines if line.startswith("## "))
        lines.insert(lines.index(title) + 1, f"\n(Measured again on {time.strftime('%Y-%m-%d %H:%M %Z')}, "
                     "on the machine below, apart from the rest of this file.)")
        block = "\n".join(lines).rstrip() + "\n\n"
        start = text.find(title + "\n")
        if start < 0:                                   # a new section: before the machine's
            start = end = text.index("## Machine")
        else:
            nxt = text.find("\n## ", start + len(title))
            end = len(text) if nxt < 0 else nxt + 1
        text = text[:start] + block + text[end:]
    path.write_text(text)


if __name__ == "__main__":
    main(sys.argv[1:])
