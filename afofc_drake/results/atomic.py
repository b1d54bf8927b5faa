"""Writing results so that a failure never leaves a half-written file or folder."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from afofc_drake.validation import InputError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path, text: str) -> None:
    """Write to a temporary file beside ``path``, then rename over it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a result is as readable as any file
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class AtomicFolder:
    """Context manager: fill a temporary sibling folder, rename it to ``path`` on success.

    On an exception the temporary folder is removed and an existing ``path`` is left as it was.
    """

    def __init__(self, path):
        self.path = Path(path)

    def __enter__(self) -> Path:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=self.path.parent))
        return self.tmp

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return False
        os.chmod(self.tmp, 0o777 & ~_umask())  # mkdtemp makes 0700
        old = None
        if self.path.exists():
            old = self.path.with_name(f".{self.path.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(self.path, old)
        os.replace(self.tmp, self.path)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return False


def require_writable(folder) -> Path:
    """Check, before any run, that ``folder`` can be made and written: InputError naming it otherwise.

    Creates the parent folder (as the atomic writers would) and a probe file beside the result folder."""

    path = Path(folder)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.probe.", dir=path.parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        raise InputError(f"--out {str(path)!r} cannot be written: {err.strerror or err}") from err
    if path.exists() and not path.is_dir():
        raise InputError(f"--out {str(path)!r} exists and is not a folder")
    return path
