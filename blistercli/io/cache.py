"""The user's cache folder: ``$BLISTERCLI_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/blistercli``, else ``~/.cache/blistercli``. It holds what any
command may reuse and nothing else can lose (the master P-V curve)."""
import os
from pathlib import Path

ENV = "BLISTERCLI_CACHE_DIR"


def cache_dir():
    if os.environ.get(ENV):
        return Path(os.environ[ENV]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "blistercli"
