"""Which figures of a folder are current: ``.stamps.json`` records, per figure file,
the stamp of the inputs it was drawn from (:mod:`.stamps`), so a figure is redrawn only
when they changed (or it is missing)."""
import json
from pathlib import Path

from blistercli.store.atomic import write_text_atomic
from blistercli.store.stamps import mismatch, stamp


class FigureStamps:
    """The figure stamps of ``folder``."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / ".stamps.json"
        try:
            loaded = json.loads(self.path.read_text())
            self.stamps = loaded if isinstance(loaded, dict) else {}
        except (OSError, ValueError):
            self.stamps = {}

    def current(self, names, inputs):
        """Whether every figure of ``names`` exists and was drawn from ``inputs``."""
        return all((self.folder / n).exists() and isinstance(self.stamps.get(n), dict)
                   and mismatch(self.stamps[n], "figure", inputs) is None for n in names)

    def record(self, names, inputs):
        for n in names:
            self.stamps[n] = stamp("figure", inputs)
        write_text_atomic(self.path, json.dumps(self.stamps, indent=1, sort_keys=True))


def file_key(path):
    """What identifies a data file's content for a figure drawn from it (its mtime)."""
    return Path(path).stat().st_mtime_ns
