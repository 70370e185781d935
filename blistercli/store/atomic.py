"""Atomic writes: every output is written to a temporary name in its destination
folder and renamed over the target (``os.replace`` is atomic on POSIX), so an
interrupted or failed write never leaves a partial file and never damages the
previous one (as pooch's ``stream_download``)."""
import contextlib
import os
import tempfile
from pathlib import Path

from blistercli.errors import InputError


def check_writable(path, field="--out"):
    """Fail early, before any computation, if ``path`` cannot be written."""
    path = Path(path)
    too_long = [part for part in path.parts if len(part.encode()) > 255]
    if too_long:
        raise InputError(field, f"a name in {str(path)[:60]}... is {len(too_long[0].encode())} bytes long",
                         "give names of at most 255 bytes (the file system's limit)")
    try:
        if path.exists() and path.is_dir():
            raise InputError(field, f"{path} is a directory", "give a file path")
    except OSError as exc:
        raise InputError(field, f"cannot use {path}: {exc.strerror}", "choose another location") from None
    parent = path.parent if str(path.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(field, f"cannot create folder {parent}: {exc.strerror}",
                         "choose a writable location") from None
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(field, f"folder {parent} is not writable", "choose a writable location")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it over ``path`` on success."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        # mkstemp makes the file 0600; the output gets the mode open() would give it
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def remove_stale_temporaries(folder):
    """Remove the temporary files :func:`atomic_path` leaves in ``folder`` when its process
    is killed (kill -9, a worker that dies). Only under the folder's lock, where no other
    writer can be midway; returns how many were removed."""
    folder = Path(folder)
    if not folder.is_dir():
        return 0
    stale = [p for p in folder.iterdir() if p.name.startswith(".") and p.name.endswith(".tmp") and p.is_file()]
    for p in stale:
        with contextlib.suppress(FileNotFoundError):
            p.unlink()
    return len(stale)


def _umask():
    """The process's umask (read by setting it, then putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_text_atomic(path, text):
    with atomic_path(path) as tmp:
        tmp.write_text(text)


@contextlib.contextmanager
def folder_lock(folder, what="blister run"):
    """An exclusive lock on ``folder`` for this process (released when it exits); a
    second run into the same folder is refused at once."""
    import fcntl
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / ".lock"
    for _ in range(10):
        fh = open(path, "a")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.close()
            raise InputError("--out", f"another {what} is writing to {folder}",
                             "wait for it to finish, or choose another name/--out") from None
        # a run that ends removes its lock file: the one locked here must still be the
        # file at that name, or this run locked a removed one and opens the name again
        try:
            if os.stat(path).st_ino == os.fstat(fh.fileno()).st_ino:
                break
        except FileNotFoundError:
            pass
        fcntl.flock(fh, fcntl.LOCK_UN)
        fh.close()
    else:
        raise InputError("--out", f"the lock of {folder} keeps changing", "try again")
    try:
        yield folder
    finally:
        # removed while still held (see above); a killed run's file stays, harmless: the
        # flock goes with the process
        with contextlib.suppress(OSError):
            os.unlink(folder / ".lock")
        fcntl.flock(fh, fcntl.LOCK_UN)
        fh.close()
